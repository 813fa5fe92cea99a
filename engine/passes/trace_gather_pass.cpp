#include "engine/passes/trace_gather_pass.h"

#include <stdexcept>

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/vk/command_recorder.h"

namespace rt {

TraceGatherPass::TraceGatherPass(const Context& ctx)
    : geometryLayout_(ctx, geometryTexelBindings(), "trace_gather_pass/geometry-layout"),
      pipeline_(ctx, PipelineDesc{"trace/trace_gather", gpu::kTraceGatherWorkgroupSize, sizeof(gpu::TraceGatherPush),
                                  {}, {geometryLayout_.layout()}}) {}

void TraceGatherPass::record(CommandRecorder& rec, const gpu::TraceGatherPush& push, VkDescriptorSet geometry) const {
    if (push.slotCount > 0 && (!push.primIndices || !push.texels || geometry == VK_NULL_HANDLE))
        throw std::logic_error("trace gather: the geometry texels, primIndices and texels are required");
    auto scope = rec.scope("trace/gather");
    if (push.slotCount == 0) return;
    rec.bind(pipeline_);
    rec.bindSet(geometry);
    rec.push(push);
    rec.dispatchThreads(push.slotCount);
}

}  // namespace rt
