#include "engine/passes/karras_nodes_pass.h"

#include <vector>

#include "engine/vk/command_recorder.h"

namespace rt {

namespace {
std::vector<BindingDesc> keyBindings() { return {{0, BindingKind::UniformTexelBuffer}}; }
}  // namespace

KarrasNodesPass::KarrasNodesPass(const Context& ctx, uint32_t mortonBits, bool keysFromTexels)
    : keyLayout_(ctx, keyBindings(), "karras_nodes_pass/key-layout"),
      keysFromTexels_(keysFromTexels),
      pipeline_(ctx, PipelineDesc{"bvh/karras_nodes",
                                  gpu::kBvhWorkgroupSize,
                                  sizeof(gpu::BvhKarrasNodesPush),
                                  {mortonBits, keysFromTexels ? 1u : 0u},
                                  {keyLayout_.layout()}}) {}

BindingSet KarrasNodesPass::makeKeySet(const Context& ctx, const TexelBufferView& keys) const {
    BindingSet set(ctx, keyBindings(), "bvh/hierarchy/key-set");
    set.writeTexelBuffer(0, keys);
    return set;
}

void KarrasNodesPass::record(CommandRecorder& rec, const gpu::BvhKarrasNodesPush& push,
                             VkDescriptorSet keys) const {
    rec.bind(pipeline_);
    rec.bindSet(keys);
    rec.push(push);
    rec.dispatchThreads(push.primCount);
}

}  // namespace rt
