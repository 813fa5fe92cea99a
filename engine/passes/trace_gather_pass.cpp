#include "engine/passes/trace_gather_pass.h"

#include <stdexcept>

#include "engine/vk/command_recorder.h"

namespace rt {

TraceGatherPass::TraceGatherPass(const Context& ctx)
    : pipeline_(ctx, PipelineDesc{"trace/trace_gather", gpu::kTraceGatherWorkgroupSize,
                                  sizeof(gpu::TraceGatherPush)}) {}

void TraceGatherPass::record(CommandRecorder& rec, const gpu::TraceGatherPush& push) const {
    if (push.slotCount > 0 && (!push.positions || !push.triangles || !push.primIndices || !push.texels))
        throw std::logic_error("trace gather: positions, triangles, primIndices and texels are required");
    auto scope = rec.scope("trace/gather");
    if (push.slotCount == 0) return;
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(push.slotCount);
}

}  // namespace rt
