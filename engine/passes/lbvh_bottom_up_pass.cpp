#include "engine/passes/lbvh_bottom_up_pass.h"

#include <algorithm>
#include <stdexcept>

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
    return {{0, BindingKind::StorageBuffer},      {1, BindingKind::StorageBuffer},
            {2, BindingKind::UniformTexelBuffer}, {3, BindingKind::UniformBuffer},
            {4, BindingKind::StorageTexelBuffer}, {5, BindingKind::StorageTexelBuffer}};
}

}  // namespace

LbvhBottomUpPass::LbvhBottomUpPass(const Context& ctx, uint32_t mortonBits, bool collapse,
                                   bool slotsThroughBinding, bool parentLinks, bool boxPairs,
                                   uint32_t splitSlots, bool keysFromTexels, bool siblingsFromTexels,
                                   uint32_t rowsPerSubgroup, bool visitsAsTexels)
    : geometryLayout_(ctx, geometryTexelBindings(), "lbvh_bottom_up_pass/geometry-layout"),
      slotLayout_(ctx, slotBindings(), "lbvh_bottom_up_pass/slot-layout"),
      slotsThroughBinding_(slotsThroughBinding),
      boxPairs_(boxPairs),
      splitSlots_(slotsThroughBinding ? splitSlots : 0),
      keysFromTexels_(keysFromTexels),
      siblingsFromTexels_(siblingsFromTexels),
      rowsPerSubgroup_(rowsPerSubgroup),
      visitsAsTexels_(visitsAsTexels),
      pipeline_(ctx, PipelineDesc{"bvh/lbvh_bottom_up",
                                  gpu::kBvhWorkgroupSize,
                                  sizeof(gpu::BvhBottomUpPush),
                                  {mortonBits, divergentBarriers(ctx), collapse ? 1u : 0u,
                                   slotsThroughBinding ? 1u : 0u, parentLinks ? 1u : 0u, boxPairs ? 1u : 0u,
                                   slotsThroughBinding ? splitSlots : 0u, keysFromTexels ? 1u : 0u,
                                   siblingsFromTexels ? 1u : 0u, rowsPerSubgroup, visitsAsTexels ? 1u : 0u},
                                  {geometryLayout_.layout(), slotLayout_.layout()}}) {}

uint32_t LbvhBottomUpPass::maxSlotsPerBinding(const Context& ctx) {
    return static_cast<uint32_t>(std::min<uint64_t>(ctx.info().maxStorageBufferRange / 256 * 8, 1u << 30));
}

BindingSet LbvhBottomUpPass::makeSlotSet(const Context& ctx, const Buffer& nodes, const TexelBufferView& keys,
                                         const Buffer& header, const TexelBufferView& nodeTexels,
                                         const TexelBufferView& visitTexels) const {
    BindingSet set(ctx, slotBindings(), "bvh/hierarchy/slot-set");
    set.writeStorageTexelBuffer(4, nodeTexels);
    set.writeStorageTexelBuffer(5, visitTexels);
    set.writeTexelBuffer(2, keys);
    set.writeUniformBuffer(3, header, 0, header.sizeBytes());
    const VkDeviceSize range = ctx.info().maxStorageBufferRange;
    if (splitSlots_ == 0) {
        VkDeviceSize bytes = std::min<VkDeviceSize>(nodes.sizeBytes(), range);
        set.writeStorageBuffer(0, nodes, 0, bytes);
        set.writeStorageBuffer(1, nodes, 0, bytes);
        return set;
    }
    const VkDeviceSize split = VkDeviceSize(splitSlots_) * 32;
    if (split >= nodes.sizeBytes() || nodes.sizeBytes() - split > range)
        throw std::logic_error("LbvhBottomUpPass: the node array does not fit the split bindings");
    set.writeStorageBuffer(0, nodes, 0, split);
    set.writeStorageBuffer(1, nodes, split, nodes.sizeBytes() - split);
    return set;
}

void LbvhBottomUpPass::record(CommandRecorder& rec, const gpu::BvhBottomUpPush& push,
                              VkDescriptorSet geometry, VkDescriptorSet slots) const {
    rec.bind(pipeline_);
    rec.bindSet(geometry);
    rec.bindSet(slots, 1);
    rec.push(push);
    // One row of subgroup-size leaves per subgroup, or two.
    const uint64_t subgroup = rec.context().subgroupSize();
    const uint64_t rowLeaves = subgroup * rowsPerSubgroup_;
    rec.dispatchThreads(static_cast<uint32_t>((push.primCount + rowLeaves - 1) / rowLeaves * subgroup));
}

}  // namespace rt
