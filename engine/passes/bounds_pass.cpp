#include "engine/passes/bounds_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

BoundsPass::BoundsPass(const Context& ctx)
    : pipeline_(ctx, PipelineDesc{"bvh/bounds", gpu::kBvhReduceWorkgroupSize, sizeof(gpu::BvhBoundsPush)}) {}

void BoundsPass::record(CommandRecorder& rec, const gpu::BvhBoundsPush& push) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(push.primCount);
}

}  // namespace rt
