#pragma once
// Adds a batch's paths to the film (shaders/pt/pt_accumulate.comp): one thread per pixel the batch touches.
#include <algorithm>

#include "engine/passes/pt_kernel.h"
#include "shaders/shared/pt.h"

namespace rt {

class PtAccumulatePass {
public:
    PtAccumulatePass(const Context& ctx, const PtLayouts& layouts, uint32_t features)
        : kernel_(ctx, layouts, "pt/pt_accumulate", sizeof(gpu::PtPush), features) {}
    // Scope "accumulate".
    void record(CommandRecorder& rec, const PtSets& sets, const gpu::PtPush& push, uint32_t pixelCount) const {
        kernel_.record(rec, sets, &push, std::min(pixelCount, push.pathCount), "accumulate");
    }

private:
    PtKernel kernel_;
};

}  // namespace rt
