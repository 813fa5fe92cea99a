#include "engine/passes/pt_queue_args_pass.h"

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt {

PtQueueArgsPass::PtQueueArgsPass(const Context& ctx)
    : pipeline_(ctx, PipelineDesc{"pt/pt_queue_args", ctx.subgroupSize(), sizeof(gpu::PtQueueArgsPush)}),
      maxGroupsX_(ctx.info().maxComputeWorkGroupCountX) {}

void PtQueueArgsPass::record(CommandRecorder& rec, const gpu::PtQueueArgsPush& push) const {
    auto scope = rec.scope("queue");
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatch(1);
}

}  // namespace rt
