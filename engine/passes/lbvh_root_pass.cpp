#include "engine/passes/lbvh_root_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

LbvhRootPass::LbvhRootPass(const Context& ctx, uint32_t mortonBits)
    : pipeline_(ctx, PipelineDesc{
                         "bvh/lbvh_root", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhRootPush), {mortonBits}}) {}

void LbvhRootPass::record(CommandRecorder& rec, const gpu::BvhRootPush& push) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchGroups(1);
}

}  // namespace rt
