#include "engine/passes/lbvh_bottom_up_pass.h"

#include <algorithm>

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt {
namespace {

// See shaders/bvh/lbvh_bottom_up.comp: llvmpipe must not see a memory barrier in divergent code.
uint32_t divergentBarriers(const Context& ctx) {
    return ctx.info().driverName == "llvmpipe" ? 0u : 1u;
}

std::vector<BindingDesc> slotBindings() {
    return {{0, BindingKind::StorageBuffer}};
}

}  // namespace

LbvhBottomUpPass::LbvhBottomUpPass(const Context& ctx, uint32_t mortonBits, bool collapse,
                                   bool slotsThroughBinding, bool parentLinks, bool boxPairs)
    : geometryLayout_(ctx, geometryTexelBindings(), "lbvh_bottom_up_pass/geometry-layout"),
      slotLayout_(ctx, slotBindings(), "lbvh_bottom_up_pass/slot-layout"),
      slotsThroughBinding_(slotsThroughBinding),
      boxPairs_(boxPairs),
      pipeline_(ctx, PipelineDesc{"bvh/lbvh_bottom_up",
                                  gpu::kBvhWorkgroupSize,
                                  sizeof(gpu::BvhBottomUpPush),
                                  {mortonBits, divergentBarriers(ctx), collapse ? 1u : 0u,
                                   slotsThroughBinding ? 1u : 0u, parentLinks ? 1u : 0u, boxPairs ? 1u : 0u},
                                  {geometryLayout_.layout(), slotLayout_.layout()}}) {}

bool LbvhBottomUpPass::fitsOneBinding(const Context& ctx, VkDeviceSize nodeBytes) {
    return nodeBytes <= ctx.info().maxStorageBufferRange;
}

BindingSet LbvhBottomUpPass::makeSlotSet(const Context& ctx, const Buffer& nodes) const {
    BindingSet set(ctx, slotBindings(), "bvh/hierarchy/slot-set");
    set.writeStorageBuffer(0, nodes, 0, std::min<VkDeviceSize>(nodes.sizeBytes(), ctx.info().maxStorageBufferRange));
    return set;
}

void LbvhBottomUpPass::record(CommandRecorder& rec, const gpu::BvhBottomUpPush& push,
                              VkDescriptorSet geometry, VkDescriptorSet slots) const {
    rec.bind(pipeline_);
    rec.bindSet(geometry);
    rec.bindSet(slots, 1);
    rec.push(push);
    rec.dispatchThreads(push.primCount);
}

}  // namespace rt
