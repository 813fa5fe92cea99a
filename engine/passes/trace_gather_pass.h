#pragma once
// Puts the triangles in leaf order for traversal and copies GPU-built nodes into a texel-viewable
// buffer: shaders/trace/trace_gather.comp.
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
