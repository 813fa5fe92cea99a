#include "engine/passes/ray_sort_args_pass.h"

#include <stdexcept>

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt {

RaySortArgsPass::RaySortArgsPass(const Context& ctx)
    : pipeline_(ctx, PipelineDesc{"raysort/ray_sort_args", ctx.subgroupSize(), sizeof(gpu::RaySortArgsPush)}),
      maxGroupsX_(ctx.info().maxComputeWorkGroupCountX) {}

void RaySortArgsPass::record(CommandRecorder& rec, gpu::RaySortArgsPush push) const {
    if (push.groupSizeA == 0 || (push.argsB != 0 && push.groupSizeB == 0))
        throw std::logic_error("RaySortArgsPass: a dispatch of work-groups of size 0");
    push.maxGroupsX = maxGroupsX_;
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatch(1);
}

}  // namespace rt
