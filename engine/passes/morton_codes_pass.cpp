#include "engine/passes/morton_codes_pass.h"

#include <stdexcept>

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/prims/radix_sort.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt {

MortonCodesPass::MortonCodesPass(const Context& ctx, uint32_t mortonBits, bool boxPairs,
                                 const MortonHistogramFusion& fusion)
    : geometryLayout_(ctx, geometryTexelBindings(), "morton_codes_pass/geometry-layout"),
      counterPlaceholder_(ctx, "morton_codes_pass/counters"),
      boxPairs_(boxPairs),
      fusion_(fusion),
      subgroupSize_(ctx.subgroupSize()),
      pipeline_(ctx,
                PipelineDesc{"bvh/morton_codes",
                             fusion.buckets != 0 ? fusion.subgroupsPerWorkgroup * ctx.subgroupSize()
                                                 : gpu::kBvhWorkgroupSize,
                             sizeof(gpu::BvhMortonPush),
                             {mortonBits, boxPairs ? 1u : 0u, fusion.buckets, fusion.subgroupsPerWorkgroup,
                              fusion.buckets != 0 && fusion.perLaneCounters ? 1u : 0u},
                             {geometryLayout_.layout(), counterPlaceholder_.layout()}}) {}

void MortonCodesPass::record(CommandRecorder& rec, const gpu::BvhMortonPush& push, VkDescriptorSet geometry,
                             VkDescriptorSet counters) const {
    if (fusion_.buckets == 0) {
        rec.bind(pipeline_);
        rec.bindSet(geometry);
        rec.bindSet(counterPlaceholder_.set(), 1);
        rec.push(push);
        rec.dispatchThreads(push.primCount);
        return;
    }
    if (push.primCount == 0) return;
    if (push.chunkRows == 0) throw std::logic_error("MortonCodesPass: a fused histogram needs chunkRows");
    if (fusion_.perLaneCounters && counters == VK_NULL_HANDLE)
        throw std::logic_error("MortonCodesPass: per-lane counters need a RadixKeyTexels set");
    rec.bind(pipeline_);
    rec.bindSet(geometry);
    rec.bindSet(fusion_.perLaneCounters ? counters : counterPlaceholder_.set(), 1);
    rec.push(push);
    const uint64_t chunkKeys = uint64_t{push.chunkRows} * subgroupSize_;
    const uint64_t chunks = (push.primCount + chunkKeys - 1) / chunkKeys;
    rec.dispatchGroups((chunks + fusion_.subgroupsPerWorkgroup - 1) / fusion_.subgroupsPerWorkgroup);
}

}  // namespace rt
