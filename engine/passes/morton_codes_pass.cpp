#include "engine/passes/morton_codes_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

MortonCodesPass::MortonCodesPass(const Context& ctx, uint32_t mortonBits)
    : pipeline_(ctx,
                PipelineDesc{
                    "bvh/morton_codes", gpu::kBvhWorkgroupSize, sizeof(gpu::BvhMortonPush), {mortonBits}}) {}

void MortonCodesPass::record(CommandRecorder& rec, const gpu::BvhMortonPush& push) const {
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(push.primCount);
}

}  // namespace rt
