#include "engine/vk/gpu_profiler.h"

#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "engine/vk/check.h"
#include "engine/vk/context.h"

namespace rt {

GpuProfiler::GpuProfiler(const Context& ctx, uint32_t maxScopes) : ctx_(ctx), capacity_(2 * maxScopes) {
    uint32_t bits = ctx.info().timestampValidBits;
    validMask_ = bits >= 64 ? ~0ull : ((1ull << bits) - 1);
    periodMs_ = static_cast<double>(ctx.info().timestampPeriodNs) * 1e-6;
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = capacity_;
    RT_VK_CHECK(vkCreateQueryPool(ctx.device(), &info, nullptr, &pool_));
}

GpuProfiler::~GpuProfiler() {
    if (pool_) vkDestroyQueryPool(ctx_.device(), pool_, nullptr);
}

void GpuProfiler::reset(VkCommandBuffer cmd) {
    vkCmdResetQueryPool(cmd, pool_, 0, capacity_);
    used_ = 0;
    scopes_.clear();
    open_.clear();
}

std::string GpuProfiler::currentPath() const {
    // Scopes store their full path, so the innermost timed one names the whole nesting.
    for (auto it = open_.rbegin(); it != open_.rend(); ++it)
        if (*it != SIZE_MAX) return scopes_[*it].name;
    return {};
}

void GpuProfiler::begin(VkCommandBuffer cmd, std::string_view name) {
    if (used_ + 2 > capacity_) {
        if (!warnedFull_)
            std::fprintf(stderr, "warning: more than %u timing scopes in one submit; the rest are not timed\n",
                         capacity_ / 2);
        warnedFull_ = true;
        open_.push_back(SIZE_MAX);
        return;
    }
    std::string parent = currentPath();
    std::string full = parent.empty() ? std::string(name) : parent + "/" + std::string(name);
    scopes_.push_back(Scope{full, static_cast<int>(open_.size()), used_, used_ + 1});
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, used_);
    used_ += 2;
    open_.push_back(scopes_.size() - 1);
}

void GpuProfiler::end(VkCommandBuffer cmd) {
    if (open_.empty()) throw std::logic_error("GpuProfiler::end without a matching begin");
    size_t index = open_.back();
    open_.pop_back();
    if (index == SIZE_MAX) return;
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, scopes_[index].endQuery);
}

void GpuProfiler::collect(StageTimes& into) {
    if (!open_.empty()) throw std::logic_error("GpuProfiler::collect with scope '" + currentPath() + "' still open");
    if (used_ == 0) return;
    std::vector<uint64_t> stamps(used_);
    RT_VK_CHECK(vkGetQueryPoolResults(ctx_.device(), pool_, 0, used_, stamps.size() * sizeof(uint64_t), stamps.data(),
                                      sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    for (const Scope& s : scopes_) {
        uint64_t ticks = (stamps[s.endQuery] - stamps[s.beginQuery]) & validMask_;
        into.add(s.name, static_cast<double>(ticks) * periodMs_, "gpu", s.depth);
    }
    scopes_.clear();
    used_ = 0;
}

}  // namespace rt
