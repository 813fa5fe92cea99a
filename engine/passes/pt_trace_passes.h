#pragma once
// The path tracer's two trace stages (lib/traverse.glsl with the pt alpha hook, reading sets 2 and 3):
// extend = closest hit of the extension queue (shaders/pt/pt_extend.comp), shadow = any hit of the shadow
// queue plus the unoccluded contributions (shaders/pt/pt_shadow.comp). Both are sized on the GPU.
#include "engine/passes/pt_kernel.h"
#include "engine/passes/trace_kernel_pass.h"
#include "shaders/shared/pt.h"

namespace rt {

class PtExtendPass {
public:
    PtExtendPass(const Context& ctx, const PtLayouts& layouts, const TracePassOptions& options)
        : kernel_(ctx, "pt/pt_extend", sizeof(gpu::Hit), options, {layouts.scene(), layouts.frame()}) {}
    // launch.results: the frame's hits; scope "extend".
    void record(CommandRecorder& rec, const TraceGeometryView& geometry, const TraceLaunch& launch,
                const Buffer& args, VkDeviceAddress argsAddress, const PtSets& sets) const {
        VkDescriptorSet extra[] = {sets.scene, sets.frame};
        kernel_.recordIndirect(rec, geometry, launch, args, gpu::kPtArgsExtend * 4,
                               argsAddress + gpu::kPtArgsExtendOrder * 4, "extend", extra);
    }
    const TracePassOptions& options() const { return kernel_.options(); }
    uint32_t workgroupSize() const { return kernel_.workgroupSize(); }

private:
    TraceKernelPass kernel_;
};

class PtShadowPass {
public:
    PtShadowPass(const Context& ctx, const PtLayouts& layouts, const TracePassOptions& options)
        : kernel_(ctx, "pt/pt_shadow", /* resultBytes = */ 0, options, {layouts.scene(), layouts.frame()}) {}
    // launch.results: any buffer (the kernel adds to the path radiance instead); scope "shadow".
    void record(CommandRecorder& rec, const TraceGeometryView& geometry, const TraceLaunch& launch,
                const Buffer& args, VkDeviceAddress argsAddress, const PtSets& sets) const {
        VkDescriptorSet extra[] = {sets.scene, sets.frame};
        kernel_.recordIndirect(rec, geometry, launch, args, gpu::kPtArgsShadow * 4,
                               argsAddress + gpu::kPtArgsShadowOrder * 4, "shadow", extra);
    }
    uint32_t workgroupSize() const { return kernel_.workgroupSize(); }

private:
    TraceKernelPass kernel_;
};

}  // namespace rt
