#include "engine/passes/split_unpack_pass.h"

#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"

namespace rt {

SplitUnpackPass::SplitUnpackPass(const Context& ctx, uint32_t mortonBits)
    : pipeline_(
          ctx,
          PipelineDesc{
              "bvh/split_unpack", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhSplitUnpackPush), {mortonBits}}) {}

void SplitUnpackPass::record(CommandRecorder& rec, const gpu::BvhSplitUnpackPush& push,
                             const Buffer& args) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchIndirect(args);
}

}  // namespace rt
