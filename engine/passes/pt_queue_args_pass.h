#pragma once
// A queue's length (a GPU counter) to the indirect dispatches that consume it (shaders/pt/pt_queue_args.comp):
// one thread, so the bounce loop never waits for the host.
#include "engine/vk/pipeline.h"
#include "shaders/shared/pt.h"

namespace rt {

class CommandRecorder;
class Context;

class PtQueueArgsPass {
public:
    explicit PtQueueArgsPass(const Context& ctx);
    // push.counters / push.args: the frame's counter and argument buffers. Scope "queue".
    void record(CommandRecorder& rec, const gpu::PtQueueArgsPush& push) const;
    uint32_t maxGroupsX() const { return maxGroupsX_; }

private:
    ComputePipeline pipeline_;
    uint32_t maxGroupsX_;
};

}  // namespace rt
