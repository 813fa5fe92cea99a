#include "engine/passes/bounds_pass.h"

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/vk/command_recorder.h"

namespace rt {

BoundsPass::BoundsPass(const Context& ctx)
    : geometryLayout_(ctx, geometryTexelBindings(), "bounds_pass/geometry-layout"),
      pipeline_(ctx, PipelineDesc{"bvh/bounds", gpu::kBvhReduceWorkgroupSize, sizeof(gpu::BvhBoundsPush), {},
                                  {geometryLayout_.layout()}}) {}

void BoundsPass::record(CommandRecorder& rec, const gpu::BvhBoundsPush& push, VkDescriptorSet geometry) const {
    rec.bind(pipeline_);
    rec.bindSet(geometry);
    rec.push(push);
    rec.dispatchThreads(push.primCount);
}

}  // namespace rt
