#include "engine/passes/pt_kernel.h"

#include "engine/passes/trace_kernel_pass.h"
#include "engine/shading/pt_scene_data.h"
#include "engine/trace/ray_buffer.h"
#include "engine/vk/command_recorder.h"
#include "shaders/shared/pt.h"

namespace rt {

std::vector<BindingDesc> ptFrameBindings() {
    std::vector<BindingDesc> b = {{gpu::kPtFrameBindingConstants, BindingKind::UniformBuffer},
                                  {gpu::kPtFrameBindingCounters, BindingKind::UniformBuffer}};
    for (uint32_t i = gpu::kPtFrameBindingQueueSlots0; i < gpu::kPtFrameBindingCount; ++i)
        b.push_back({i, BindingKind::UniformTexelBuffer});
    return b;
}

PtLayouts::PtLayouts(const Context& ctx)
    : traceGeometry_(ctx, traceGeometryBindings(), "pt/trace-geometry-layout"),
      rays_(ctx, traceRayBindings(), "pt/ray-layout"),
      scene_(ctx, ptSceneBindings(), "pt/scene-layout"),
      frame_(ctx, ptFrameBindings(), "pt/frame-layout") {}

PtKernel::PtKernel(const Context& ctx, const PtLayouts& layouts, const std::string& shader, uint32_t pushBytes,
                   uint32_t features)
    : pipeline_(ctx, PipelineDesc{shader, gpu::kPtWorkgroupSize, pushBytes, {features}, layouts.all()}) {}

void PtKernel::bind(CommandRecorder& rec, const PtSets& sets, const void* push) const {
    rec.bind(pipeline_);
    if (sets.rays != VK_NULL_HANDLE) rec.bindSet(sets.rays, gpu::kPtSetRays);
    rec.bindSet(sets.scene, gpu::kPtSetScene);
    rec.bindSet(sets.frame, gpu::kPtSetFrame);
    rec.pushConstants(push, pipeline_.pushConstantBytes());
}

void PtKernel::record(CommandRecorder& rec, const PtSets& sets, const void* push, uint64_t threads,
                      const char* scopeName) const {
    auto scope = rec.scope(scopeName);
    bind(rec, sets, push);
    rec.dispatchThreads(threads);
}

void PtKernel::recordIndirect(CommandRecorder& rec, const PtSets& sets, const void* push, const Buffer& args,
                              VkDeviceSize argsOffset, const char* scopeName) const {
    auto scope = rec.scope(scopeName);
    bind(rec, sets, push);
    rec.dispatchIndirect(args, argsOffset);
}

}  // namespace rt
