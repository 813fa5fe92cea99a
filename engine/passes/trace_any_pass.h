#pragma once
// Any hit for shadow rays: shaders/trace/trace_any.comp (lib/traverse.glsl). The first hit found within
// (tMin, tMax) ends a ray.
#include "engine/passes/trace_kernel_pass.h"

namespace rt {

class TraceAnyPass {
public:
    explicit TraceAnyPass(const Context& ctx, const TracePassOptions& options = {})
        : kernel_(ctx, "trace/trace_any", sizeof(uint32_t), options) {}
    // launch.results: rayCount uint, an occluding triangle's id or gpu::kHitMiss. Scope "trace/any".
    void record(CommandRecorder& rec, const TraceGeometryView& geometry, const TraceLaunch& launch) const {
        kernel_.record(rec, geometry, launch, "trace/any");
    }
    const TracePassOptions& options() const { return kernel_.options(); }

private:
    TraceKernelPass kernel_;
};

}  // namespace rt
