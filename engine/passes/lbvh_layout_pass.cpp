#include "engine/passes/lbvh_layout_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

LbvhLayoutPass::LbvhLayoutPass(const Context& ctx)
    : pipeline_(ctx, PipelineDesc{"bvh/lbvh_layout", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhLayoutPush)}) {}

void LbvhLayoutPass::record(CommandRecorder& rec, const gpu::BvhLayoutPush& push) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(push.primCount > 1 ? push.primCount - 1 : 1);
}

}  // namespace rt
