#include "engine/passes/lbvh_boxes_pass.h"

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt {
namespace {

// See shaders/bvh/lbvh_boxes.comp: llvmpipe must not see a memory barrier in divergent code.
uint32_t divergentBarriers(const Context& ctx) {
    return ctx.info().driverName == "llvmpipe" ? 0u : 1u;
}

}  // namespace

LbvhBoxesPass::LbvhBoxesPass(const Context& ctx, uint32_t mortonBits)
    : geometryLayout_(ctx, geometryTexelBindings(), "lbvh_boxes_pass/geometry-layout"),
      pipeline_(ctx, PipelineDesc{"bvh/lbvh_boxes",
                                  gpu::kBvhWorkgroupSize,
                                  sizeof(gpu::BvhBoxesPush),
                                  {mortonBits, divergentBarriers(ctx)},
                                  {geometryLayout_.layout()}}) {}

void LbvhBoxesPass::record(CommandRecorder& rec, const gpu::BvhBoxesPush& push, VkDescriptorSet geometry) const {
    rec.bind(pipeline_);
    rec.bindSet(geometry);
    rec.push(push);
    rec.dispatchThreads(push.primCount);
}

}  // namespace rt
