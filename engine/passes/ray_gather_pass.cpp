#include "engine/passes/ray_gather_pass.h"

#include "engine/trace/ray_buffer.h"
#include "engine/vk/command_recorder.h"

namespace rt {

RayGatherPass::RayGatherPass(const Context& ctx)
    : rayLayout_(ctx, traceRayBindings(), "raysort/gather-ray-layout"),
      pipeline_(ctx, PipelineDesc{"raysort/ray_gather",
                                  gpu::kRaySortWorkgroupSize,
                                  sizeof(gpu::RaySortGatherPush),
                                  {},
                                  {rayLayout_.layout()}}) {}

void RayGatherPass::record(CommandRecorder& rec, const gpu::RaySortGatherPush& push, VkDescriptorSet rays,
                           const Buffer& args, VkDeviceSize argsOffset) const {
    rec.bind(pipeline_);
    rec.bindSet(rays);
    rec.push(push);
    rec.dispatchIndirect(args, argsOffset);
}

}  // namespace rt
