#pragma once
// The film's sums to the final image and AOVs (shaders/pt/pt_resolve.comp): one thread per pixel.
#include "engine/passes/pt_kernel.h"
#include "shaders/shared/pt.h"

namespace rt {

class PtResolvePass {
public:
    PtResolvePass(const Context& ctx, const PtLayouts& layouts, uint32_t features)
        : kernel_(ctx, layouts, "pt/pt_resolve", sizeof(gpu::PtResolvePush), features) {}
    // Scope "resolve".
    void record(CommandRecorder& rec, const PtSets& sets, const gpu::PtResolvePush& push, uint32_t pixelCount) const {
        kernel_.record(rec, sets, &push, pixelCount, "resolve");
    }

private:
    PtKernel kernel_;
};

}  // namespace rt
