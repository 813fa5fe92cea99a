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

LbvhBottomUpPass::LbvhBottomUpPass(const Context& ctx, const LbvhBottomUpConfig& config)
    : geometryLayout_(ctx, geometryTexelBindings(), "lbvh_bottom_up_pass/geometry-layout"),
      slotLayout_(ctx, slotBindings(), "lbvh_bottom_up_pass/slot-layout"),
      config_(config) {
    if (!config_.slotsThroughBinding) config_.splitSlots = 0;
    const LbvhBottomUpConfig& c = config_;
    pipeline_ = ComputePipeline(
        ctx, PipelineDesc{
                 "bvh/lbvh_bottom_up",
                 gpu::kBvhWorkgroupSize,
                 sizeof(gpu::BvhBottomUpPush),
                 {c.mortonBits, divergentBarriers(ctx), c.collapse ? 1u : 0u, c.slotsThroughBinding ? 1u : 0u,
                  c.parentLinks ? 1u : 0u, c.boxPairs ? 1u : 0u, c.splitSlots, c.keysFromTexels ? 1u : 0u,
                  c.siblingsFromTexels ? 1u : 0u, c.rowsPerSubgroup, c.visitsAsTexels ? 1u : 0u},
                 {geometryLayout_.layout(), slotLayout_.layout()}});
}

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
    if (config_.splitSlots == 0) {
        VkDeviceSize bytes = std::min<VkDeviceSize>(nodes.sizeBytes(), range);
        set.writeStorageBuffer(0, nodes, 0, bytes);
        set.writeStorageBuffer(1, nodes, 0, bytes);
        return set;
    }
    const VkDeviceSize split = VkDeviceSize(config_.splitSlots) * 32;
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
    const uint64_t rowLeaves = subgroup * config_.rowsPerSubgroup;
    rec.dispatchThreads(static_cast<uint32_t>((push.primCount + rowLeaves - 1) / rowLeaves * subgroup));
}

}  // namespace rt
