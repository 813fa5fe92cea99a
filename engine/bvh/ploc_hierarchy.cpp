#include "engine/bvh/ploc_hierarchy.h"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt {

PlocHierarchy::PlocHierarchy(const Context& ctx, uint32_t mortonBits)
    : ctx_(ctx),
      scan_(ctx, PrefixScanOptions{0, 0, /* timingScope = */ false}),
      init_(ctx, PlocKernel::Init, mortonBits),
      nearest_(ctx, PlocKernel::Nearest, mortonBits),
      merge_(ctx, PlocKernel::Merge, mortonBits),
      advance_(ctx, PlocKernel::Advance, mortonBits),
      finish_(ctx, PlocKernel::Finish, mortonBits) {}

namespace {
// ceil(log2(ceil(n / 256))): the halvings that bring n clusters down to what ploc_finish takes.
uint32_t halvingsToFinish(uint32_t triangleCount) {
    uint32_t groups = (triangleCount + gpu::kBvhPlocFinishCount - 1) / gpu::kBvhPlocFinishCount;
    return std::bit_width(std::max(groups, 1u) - 1);
}
}  // namespace

uint32_t PlocHierarchy::plocIterations(uint32_t triangleCount) {
    // 12 + 3 h for h halvings' worth of clusters: 24 at 2k triangles, 39 at 100k, 48 at 1M. Each iteration
    // merges about a quarter of the clusters, so a count falls by 256x in about 20 of them.
    uint32_t h = halvingsToFinish(triangleCount);
    return h == 0 ? 0 : 12 + 3 * h;
}

uint32_t PlocHierarchy::forcedIterations(uint32_t triangleCount) {
    return halvingsToFinish(triangleCount);
}

uint64_t PlocHierarchy::requiredBytes(uint32_t triangleCount) const {
    uint64_t n = std::max(triangleCount, 2u);
    return 2 * n * 32 + 3 * n * 4 + sizeof(gpu::BvhPlocState) + scan_.scratchBytes(static_cast<uint32_t>(n));
}

void PlocHierarchy::reserve(uint32_t triangleCount) {
    if (triangleCount <= capacity_) return;
    const uint64_t n = std::max(triangleCount, 2u);
    const auto local = MemoryUsage::DeviceLocal;
    // Release the old set first, so that growing never holds two at once.
    for (int side = 0; side < 2; ++side) {
        clusterSets_[side] = BindingSet();
        clusterTexels_[side] = TexelBufferView();
        clusters_[side] = Buffer();
    }
    for (Buffer* b : {&nearestIds_, &keep_, &positions_, &state_, &scanScratch_}) *b = Buffer();
    for (int side = 0; side < 2; ++side) {
        std::string name = std::string("bvh/ploc/clusters-") + (side == 0 ? "a" : "b");
        clusters_[side] = Buffer(ctx_, n * 32, local, name, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
        clusterTexels_[side] =
            TexelBufferView(ctx_, clusters_[side], VK_FORMAT_R32G32B32A32_SFLOAT, 16, name + "-texels");
        clusterSets_[side] = BindingSet(ctx_, plocClusterBindings(), name + "-set");
        clusterSets_[side].writeTexelBuffer(0, clusterTexels_[side]);
    }
    nearestIds_ = Buffer(ctx_, n * 4, local, "bvh/ploc/nearest");
    keep_ = Buffer(ctx_, n * 4, local, "bvh/ploc/keep");
    positions_ = Buffer(ctx_, n * 4, local, "bvh/ploc/positions");
    state_ = Buffer(ctx_, sizeof(gpu::BvhPlocState), local, "bvh/ploc/state");
    scanScratch_ = Buffer(ctx_, std::max<uint64_t>(scan_.scratchBytes(static_cast<uint32_t>(n)), 16), local,
                          "bvh/ploc/scan-scratch");
    capacity_ = static_cast<uint32_t>(n);
}

uint64_t PlocHierarchy::deviceBytes() const {
    uint64_t bytes = 0;
    for (const Buffer* b : {&clusters_[0], &clusters_[1], &nearestIds_, &keep_, &positions_, &state_, &scanScratch_})
        bytes += b->sizeBytes();
    return bytes;
}

void PlocHierarchy::record(CommandRecorder& rec, VkDeviceAddress keys, VkDeviceAddress primIds,
                           uint32_t triangleCount, VkDeviceAddress nodes, VkDeviceAddress parents,
                           VkDeviceAddress header, VkDescriptorSet geometry) {
    const uint32_t n = triangleCount;
    if (n < 2) throw std::logic_error("PlocHierarchy::record needs at least 2 triangles");
    reserve(n);
    gpu::BvhPlocPush push{};
    push.keys = keys;
    push.primIds = primIds;
    push.nearest = nearestIds_.address();
    push.keep = keep_.address();
    push.positions = positions_.address();
    push.nodes = nodes;
    push.parents = parents;
    push.header = header;
    push.state = state_.address();
    push.primCount = n;
    push.maxGroupsX = ctx_.info().maxComputeWorkGroupCountX;
    const VkDeviceAddress clusterCount = state_.address() + offsetof(gpu::BvhPlocState, clusterCount);
    const VkDeviceAddress nextCount = state_.address() + offsetof(gpu::BvhPlocState, nextCount);

    rec.fill(state_, n, offsetof(gpu::BvhPlocState, clusterCount), 4);
    rec.fill(state_, n, offsetof(gpu::BvhPlocState, nextCount), 4);
    rec.fill(state_, 0, offsetof(gpu::BvhPlocState, current), 4);
    rec.barrier();
    push.clustersOut = clusters_[0].address();
    push.clustersA = clusters_[0].address();
    push.clustersB = clusters_[1].address();
    push.radius = kPlocRadius;
    init_.record(rec, push, state_, geometry);
    push.outParity = 0;
    advance_.record(rec, push, state_);
    rec.barrier();
    const uint32_t plocIters = plocIterations(n), iterations = plocIters + forcedIterations(n);
    for (uint32_t it = 0; it < iterations; ++it) {
        const int in = static_cast<int>(it % 2), out = 1 - in;
        push.radius = it < plocIters ? kPlocRadius : 0;
        push.clustersOut = clusters_[out].address();
        push.outParity = static_cast<uint32_t>(out);
        nearest_.record(rec, push, state_, clusterSets_[in].set());
        rec.barrier();
        scan_.record(rec, DeviceSpan(keep_), DeviceSpan(positions_), ElementCount::fromDevice(clusterCount, n),
                     ScanMode::Exclusive, DeviceSpan(scanScratch_), nextCount);
        merge_.record(rec, push, state_, clusterSets_[in].set());
        rec.barrier();
        advance_.record(rec, push, state_);
        rec.barrier();
    }
    push.radius = kPlocRadius;
    finish_.record(rec, push, state_);
    rec.barrier();
}

}  // namespace rt
