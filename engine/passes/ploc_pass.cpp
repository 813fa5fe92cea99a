#include "engine/passes/ploc_pass.h"

#include <cstddef>

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"

namespace rt {
namespace {

const char* shaderOf(PlocKernel kernel) {
    switch (kernel) {
        case PlocKernel::Init: return "bvh/ploc_init";
        case PlocKernel::Nearest: return "bvh/ploc_nearest";
        case PlocKernel::Merge: return "bvh/ploc_merge";
        case PlocKernel::Advance: return "bvh/ploc_advance";
        case PlocKernel::Finish: return "bvh/ploc_finish";
    }
    return "";
}

BindingSet layoutFor(const Context& ctx, PlocKernel kernel) {
    if (kernel == PlocKernel::Init) return BindingSet(ctx, geometryTexelBindings(), "ploc_pass/geometry-layout");
    if (kernel == PlocKernel::Nearest || kernel == PlocKernel::Merge)
        return BindingSet(ctx, plocClusterBindings(), "ploc_pass/cluster-layout");
    return BindingSet();
}

}  // namespace

std::vector<BindingDesc> plocClusterBindings() { return {{0, BindingKind::UniformTexelBuffer}}; }

PlocPass::PlocPass(const Context& ctx, PlocKernel kernel, uint32_t mortonBits)
    : kernel_(kernel), setLayout_(layoutFor(ctx, kernel)) {
    PipelineDesc desc{shaderOf(kernel), kernel == PlocKernel::Advance ? 1u : gpu::kBvhWorkgroupSize,
                      sizeof(gpu::BvhPlocPush), {mortonBits}, {}};
    if (setLayout_.layout() != VK_NULL_HANDLE) desc.setLayouts.push_back(setLayout_.layout());
    pipeline_ = ComputePipeline(ctx, desc);
}

void PlocPass::record(CommandRecorder& rec, const gpu::BvhPlocPush& push, const Buffer& state,
                      VkDescriptorSet set) const {
    rec.bind(pipeline_);
    if (set != VK_NULL_HANDLE) rec.bindSet(set);
    rec.push(push);
    switch (kernel_) {
        case PlocKernel::Init: rec.dispatchThreads(push.primCount); break;
        case PlocKernel::Advance:
        case PlocKernel::Finish: rec.dispatch(1); break;
        default: rec.dispatchIndirect(state, offsetof(gpu::BvhPlocState, args)); break;
    }
}

}  // namespace rt
