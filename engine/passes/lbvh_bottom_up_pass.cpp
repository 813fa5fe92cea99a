#include "engine/passes/lbvh_bottom_up_pass.h"

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt {
namespace {

// See shaders/bvh/lbvh_bottom_up.comp: llvmpipe must not see a memory barrier in divergent code.
uint32_t divergentBarriers(const Context& ctx) {
    return ctx.info().driverName == "llvmpipe" ? 0u : 1u;
}

}  // namespace

LbvhBottomUpPass::LbvhBottomUpPass(const Context& ctx, uint32_t mortonBits, bool collapse)
    : geometryLayout_(ctx, geometryTexelBindings(), "lbvh_bottom_up_pass/geometry-layout"),
      pipeline_(ctx, PipelineDesc{"bvh/lbvh_bottom_up",
                                  gpu::kBvhWorkgroupSize,
                                  sizeof(gpu::BvhBottomUpPush),
                                  {mortonBits, divergentBarriers(ctx), collapse ? 1u : 0u},
                                  {geometryLayout_.layout()}}) {}

void LbvhBottomUpPass::record(CommandRecorder& rec, const gpu::BvhBottomUpPush& push, VkDescriptorSet geometry) const {
    rec.bind(pipeline_);
    rec.bindSet(geometry);
    rec.push(push);
    rec.dispatchThreads(push.primCount);
}

}  // namespace rt
