#pragma once
// Camera rays and fresh path state for a batch (shaders/pt/pt_generate.comp): one thread per path.
#include "engine/passes/pt_kernel.h"
#include "shaders/shared/pt.h"

namespace rt {

class PtGeneratePass {
public:
    PtGeneratePass(const Context& ctx, const PtLayouts& layouts, uint32_t features)
        : kernel_(ctx, layouts, "pt/pt_generate", sizeof(gpu::PtPush), features) {}
    // Scope "generate".
    void record(CommandRecorder& rec, const PtSets& sets, const gpu::PtPush& push) const {
        kernel_.record(rec, sets, &push, push.pathCount, "generate");
    }

private:
    PtKernel kernel_;
};

}  // namespace rt
