#pragma once
// One bounce's shading (shaders/pt/pt_shade.comp): emission with MIS, next-event estimation, BSDF
// sampling, Russian roulette and the appends to the next extension queue and the shadow queue. Sized on
// the GPU from the queue's length (gpu::kPtArgsShade, written by PtQueueArgsPass).
#include "engine/passes/pt_kernel.h"
#include "shaders/shared/pt.h"

namespace rt {

class PtShadePass {
public:
    PtShadePass(const Context& ctx, const PtLayouts& layouts, uint32_t features)
        : kernel_(ctx, layouts, "pt/pt_shade", sizeof(gpu::PtPush), features) {}
    // sets.rays: the queue just traced. Scope "shade".
    void record(CommandRecorder& rec, const PtSets& sets, const gpu::PtPush& push, const Buffer& args) const {
        kernel_.recordIndirect(rec, sets, &push, args, gpu::kPtArgsShade * 4, "shade");
    }
    uint32_t workgroupSize() const { return kernel_.workgroupSize(); }

private:
    PtKernel kernel_;
};

}  // namespace rt
