#include "engine/passes/ray_chunk_order_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

RayChunkOrderPass::RayChunkOrderPass(const Context& ctx) {
    for (uint32_t words = 1; words <= 2; ++words)
        for (uint32_t gather = 0; gather <= 1; ++gather)
            pipelines_[words - 1][gather] =
                ComputePipeline(ctx, PipelineDesc{"raysort/ray_chunk_order",
                                                  gpu::kRaySortWorkgroupSize,
                                                  sizeof(gpu::RaySortChunkOrderPush),
                                                  {words, gather}});
}

void RayChunkOrderPass::record(CommandRecorder& rec, const gpu::RaySortChunkOrderPush& push, KeyWidth width,
                               bool gatherChunks, const Buffer& args, VkDeviceSize argsOffset) const {
    rec.bind(pipelines_[static_cast<uint32_t>(width) - 1][gatherChunks ? 1 : 0]);
    rec.push(push);
    rec.dispatchIndirect(args, argsOffset);
}

}  // namespace rt
