#include "engine/prims/run_heads.h"

#include <algorithm>
#include <stdexcept>

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/prims.h"

namespace rt {
namespace {

constexpr uint32_t kRunHeadsWorkgroupSize = 256;

}  // namespace

RunHeads::RunHeads(const Context& ctx) {
    uint32_t workgroup = std::max(kRunHeadsWorkgroupSize, ctx.subgroupSize());
    keys32_ =
        ComputePipeline(ctx, PipelineDesc{"prims/run_heads", workgroup, sizeof(gpu::RunHeadsPush), {1}});
    keys64_ =
        ComputePipeline(ctx, PipelineDesc{"prims/run_heads", workgroup, sizeof(gpu::RunHeadsPush), {2}});
}

void RunHeads::record(CommandRecorder& rec, DeviceSpan keys, KeyWidth width, DeviceSpan flags,
                      ElementCount count) const {
    requireCount(count, "RunHeads");
    VkDeviceSize n = count.capacity();
    requireSpan(keys, n * 4 * static_cast<uint32_t>(width), "RunHeads", "the keys");
    requireSpan(flags, n * 4, "RunHeads", "the flags");
    if (width == KeyWidth::Bits64 && keys.address % 8 != 0)
        throw std::logic_error("RunHeads: 64-bit keys must start at an 8-byte aligned address");
    auto scope = rec.scope("run_heads");
    gpu::RunHeadsPush push{keys.address, flags.address, count.device, count.host, count.max};
    const ComputePipeline& pipeline = width == KeyWidth::Bits64 ? keys64_ : keys32_;
    rec.bind(pipeline);
    rec.push(push);
    rec.dispatchThreads(n);
    rec.barrier();
}

}  // namespace rt
