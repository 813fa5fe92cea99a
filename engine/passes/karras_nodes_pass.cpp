#include "engine/passes/karras_nodes_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

KarrasNodesPass::KarrasNodesPass(const Context& ctx, uint32_t mortonBits)
    : pipeline_(
          ctx,
          PipelineDesc{
              "bvh/karras_nodes", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhKarrasNodesPush), {mortonBits}}) {}

void KarrasNodesPass::record(CommandRecorder& rec, const gpu::BvhKarrasNodesPush& push) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(push.primCount);
}

}  // namespace rt
