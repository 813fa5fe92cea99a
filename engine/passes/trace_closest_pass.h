#pragma once
// Closest hit for a batch of rays: shaders/trace/trace_closest.comp (lib/traverse.glsl).
#include "engine/passes/trace_kernel_pass.h"

namespace rt {

class TraceClosestPass {
public:
    explicit TraceClosestPass(const Context& ctx, const TracePassOptions& options = {})
        : kernel_(ctx, "trace/trace_closest", sizeof(gpu::Hit), options) {}
    // launch.results: rayCount gpu::Hit. Scope "trace/closest".
    void record(CommandRecorder& rec, const TraceGeometryView& geometry, const TraceLaunch& launch) const {
        kernel_.record(rec, geometry, launch, "trace/closest");
    }
    const TracePassOptions& options() const { return kernel_.options(); }

private:
    TraceKernelPass kernel_;
};

}  // namespace rt
