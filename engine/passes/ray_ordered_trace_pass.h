#pragma once
// The path tracer's trace stages (shaders/pt/pt_extend.comp, pt_shadow.comp) built to trace a queue in the
// ray sorter's order: with kRaySortSpecTraceOrder = 1 the kernels read a gpu::RaySortTraceOrder at
// TracePush::groupOrder (a permutation of the queue and packets, shaders/lib/raysort_order.glsl) and are
// dispatched from the sorter's indirect arguments. Results land at the queue entries as in queue order, so
// shade reads them unchanged. Same options, sets and timing scopes as PtExtendPass and PtShadowPass.
#include <vulkan/vulkan.h>

#include "engine/passes/pt_kernel.h"
#include "engine/passes/trace_kernel_pass.h"

namespace rt {

class RayOrderedTracePass {
public:
    enum class Stage { Extend, Shadow };
    // `options`: those of the renderer's own pass for the stage (its kernelSpecConstants end with the
    // scene's feature mask, id 6).
    RayOrderedTracePass(const Context& ctx, const PtLayouts& layouts, Stage stage,
                        const TracePassOptions& options);
    // One scope ("extend" or "shadow") and one dispatch from args + argsOffset in the order at `order`.
    void record(CommandRecorder& rec, const TraceGeometryView& geometry, const TraceLaunch& launch,
                const Buffer& args, VkDeviceSize argsOffset, VkDeviceAddress order, const PtSets& sets) const;
    uint32_t workgroupSize() const { return kernel_.workgroupSize(); }

private:
    Stage stage_;
    TraceKernelPass kernel_;
};

}  // namespace rt
