#include "engine/passes/split_nodes_pass.h"

#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"

namespace rt {

SplitNodesPass::SplitNodesPass(const Context& ctx, uint32_t mortonBits)
    : pipeline_(
          ctx,
          PipelineDesc{
              "bvh/split_nodes", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhSplitNodesPush), {mortonBits}}) {}

void SplitNodesPass::record(CommandRecorder& rec, const gpu::BvhSplitNodesPush& push,
                            const Buffer& args) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchIndirect(args);
}

}  // namespace rt
