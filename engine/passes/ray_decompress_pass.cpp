#include "engine/passes/ray_decompress_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

RayDecompressPass::RayDecompressPass(const Context& ctx) {
    for (uint32_t restore = 0; restore <= 1; ++restore)
        pipelines_[restore] = ComputePipeline(ctx, PipelineDesc{"raysort/ray_decompress",
                                                                gpu::kRaySortWorkgroupSize,
                                                                sizeof(gpu::RaySortDecompressPush),
                                                                {restore}});
}

void RayDecompressPass::record(CommandRecorder& rec, const gpu::RaySortDecompressPush& push, bool restore,
                               const Buffer& args, VkDeviceSize argsOffset) const {
    rec.bind(pipelines_[restore ? 1 : 0]);
    rec.push(push);
    rec.dispatchIndirect(args, argsOffset);
}

}  // namespace rt
