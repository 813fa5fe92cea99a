#include "engine/passes/lbvh_root_pass.h"

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/vk/command_recorder.h"

namespace rt {

LbvhRootPass::LbvhRootPass(const Context& ctx, uint32_t mortonBits)
    : geometryLayout_(ctx, geometryTexelBindings(), "lbvh_root_pass/geometry-layout"),
      pipeline_(ctx, PipelineDesc{
                         "bvh/lbvh_root", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhRootPush), {mortonBits},
                         {geometryLayout_.layout()}}) {}

void LbvhRootPass::record(CommandRecorder& rec, const gpu::BvhRootPush& push, VkDescriptorSet geometry) const {
    rec.bind(pipeline_);
    rec.bindSet(geometry);
    rec.push(push);
    rec.dispatchGroups(1);
}

}  // namespace rt
