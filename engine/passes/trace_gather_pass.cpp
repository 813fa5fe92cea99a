#include "engine/passes/trace_gather_pass.h"

#include <algorithm>
#include <stdexcept>

#include "engine/vk/command_recorder.h"

namespace rt {

TraceGatherPass::TraceGatherPass(const Context& ctx)
    : pipeline_(ctx, PipelineDesc{"trace/trace_gather", gpu::kTraceGatherWorkgroupSize,
                                  sizeof(gpu::TraceGatherPush)}) {}

void TraceGatherPass::record(CommandRecorder& rec, const gpu::TraceGatherPush& push) const {
    if (push.slotCount > 0 && (!push.positions || !push.triangles || !push.primIndices || !push.texels))
        throw std::logic_error("trace gather: positions, triangles, primIndices and texels are required");
    if (push.nodesIn && !push.nodesOut)
        throw std::logic_error("trace gather: nodes to copy but no destination");
    uint32_t threads = std::max(push.slotCount, push.nodesIn ? push.nodeCount : 0u);
    auto scope = rec.scope("trace/gather");
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(threads);
}

}  // namespace rt
