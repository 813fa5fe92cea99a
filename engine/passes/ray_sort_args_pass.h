#pragma once
// raysort/args: one invocation turns a count on the GPU into the indirect dispatches (and the trace stage's
// interleaved work-group order) of the sorter's passes that consume it (shaders/raysort/ray_sort_args.comp).
#include "engine/vk/pipeline.h"
#include "shaders/shared/raysort.h"

namespace rt {

class CommandRecorder;
class Context;

class RaySortArgsPass {
public:
    explicit RaySortArgsPass(const Context& ctx);
    // push.maxGroupsX is filled in here. The caller owns the scope and the barriers.
    void record(CommandRecorder& rec, gpu::RaySortArgsPush push) const;

private:
    ComputePipeline pipeline_;
    uint32_t maxGroupsX_;
};

}  // namespace rt
