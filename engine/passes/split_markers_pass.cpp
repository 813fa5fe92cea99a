#include "engine/passes/split_markers_pass.h"

#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"

namespace rt {

SplitMarkersPass::SplitMarkersPass(const Context& ctx, uint32_t mortonBits)
    : pipeline_(
          ctx,
          PipelineDesc{
              "bvh/split_markers", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhSplitMarkersPush), {mortonBits}}) {}

void SplitMarkersPass::record(CommandRecorder& rec, const gpu::BvhSplitMarkersPush& push) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(push.primCount > 1 ? push.primCount - 1 : 0);
}

}  // namespace rt
