#pragma once
// Puts the triangles in leaf order for traversal: shaders/trace/trace_gather.comp. GPU-built nodes are
// not copied: traversal views the builder's node buffer (engine/trace/trace_geometry.h).
#include "engine/vk/pipeline.h"
#include "shaders/shared/trace.h"

namespace rt {

class CommandRecorder;
class Context;

class TraceGatherPass {
public:
    explicit TraceGatherPass(const Context& ctx);
    // See gpu::TraceGatherPush for the buffers; the caller sizes them. Scope "trace/gather".
    void record(CommandRecorder& rec, const gpu::TraceGatherPush& push) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
