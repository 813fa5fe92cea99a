#include "engine/passes/karras_hierarchy_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

KarrasHierarchyPass::KarrasHierarchyPass(const Context& ctx, uint32_t mortonBits)
    : pipeline_(
          ctx,
          PipelineDesc{
              "bvh/karras_hierarchy", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhKarrasPush), {mortonBits}}) {}

void KarrasHierarchyPass::record(CommandRecorder& rec, const gpu::BvhKarrasPush& push) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(push.primCount > 1 ? push.primCount - 1 : 0);
}

}  // namespace rt
