#include "engine/passes/split_args_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

SplitArgsPass::SplitArgsPass(const Context& ctx)
    : pipeline_(ctx, PipelineDesc{"bvh/split_args", 1, sizeof(gpu::BvhSplitArgsPush)}) {}

void SplitArgsPass::record(CommandRecorder& rec, const gpu::BvhSplitArgsPush& push) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatch(1);
}

}  // namespace rt
