#include "engine/passes/ray_chunks_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

RayChunksPass::RayChunksPass(const Context& ctx) {
    for (uint32_t words = 1; words <= 2; ++words)
        pipelines_[words - 1] = ComputePipeline(
            ctx,
            PipelineDesc{
                "raysort/ray_chunks", gpu::kRaySortWorkgroupSize, sizeof(gpu::RaySortChunksPush), {words}});
}

void RayChunksPass::record(CommandRecorder& rec, const gpu::RaySortChunksPush& push, KeyWidth width,
                           const Buffer& args, VkDeviceSize argsOffset) const {
    rec.bind(pipelines_[static_cast<uint32_t>(width) - 1]);
    rec.push(push);
    rec.dispatchIndirect(args, argsOffset);
}

}  // namespace rt
