#include "engine/passes/lbvh_layout_pass.h"

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/vk/command_recorder.h"

namespace rt {

LbvhLayoutPass::LbvhLayoutPass(const Context& ctx)
    : geometryLayout_(ctx, geometryTexelBindings(), "lbvh_layout_pass/geometry-layout"),
      pipeline_(ctx, PipelineDesc{"bvh/lbvh_layout", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhLayoutPush), {},
                                  {geometryLayout_.layout()}}) {}

void LbvhLayoutPass::record(CommandRecorder& rec, const gpu::BvhLayoutPush& push, VkDescriptorSet geometry) const {
    rec.bind(pipeline_);
    rec.bindSet(geometry);
    rec.push(push);
    rec.dispatchThreads(push.primCount > 1 ? push.primCount - 1 : 1);
}

}  // namespace rt
