#include "engine/passes/lbvh_collapse_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

LbvhCollapsePass::LbvhCollapsePass(const Context& ctx)
    : pipeline_(ctx,
                PipelineDesc{"bvh/lbvh_collapse", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhCollapsePush)}) {}

void LbvhCollapsePass::record(CommandRecorder& rec, const gpu::BvhCollapsePush& push) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(push.primCount > 1 ? push.primCount - 1 : 1);
}

}  // namespace rt
