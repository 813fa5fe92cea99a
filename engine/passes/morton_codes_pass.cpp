#include "engine/passes/morton_codes_pass.h"

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/vk/command_recorder.h"

namespace rt {

MortonCodesPass::MortonCodesPass(const Context& ctx, uint32_t mortonBits, bool boxPairs)
    : geometryLayout_(ctx, geometryTexelBindings(), "morton_codes_pass/geometry-layout"),
      boxPairs_(boxPairs),
      pipeline_(ctx, PipelineDesc{"bvh/morton_codes",
                                  gpu::kBvhWorkgroupSize,
                                  sizeof(gpu::BvhMortonPush),
                                  {mortonBits, boxPairs ? 1u : 0u},
                                  {geometryLayout_.layout()}}) {}

void MortonCodesPass::record(CommandRecorder& rec, const gpu::BvhMortonPush& push, VkDescriptorSet geometry) const {
    rec.bind(pipeline_);
    rec.bindSet(geometry);
    rec.push(push);
    rec.dispatchThreads(push.primCount);
}

}  // namespace rt
