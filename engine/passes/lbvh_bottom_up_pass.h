#pragma once
// bvh/hierarchy (--bvh karras), second pass: Apetrei 2014's bottom-up radix tree, written straight into
// the traversal layout with its boxes (shaders/bvh/lbvh_bottom_up.comp).
#include <cstdint>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

// What a LbvhBottomUpPass is built for; each field is a specialization constant of the shader.
struct LbvhBottomUpConfig {
    uint32_t mortonBits = 30;
    // Also write keep[] and ranges[] for bvh/collapse (--max-leaf-size > 1).
    bool collapse = false;
    // Write and read the child slots through a storage-buffer binding of the whole node array (one 32-byte
    // access per slot; see the shader) instead of its device address.
    bool slotsThroughBinding = true;
    // Write parents[] (BuildOptions::parentLinks; collapse needs them too).
    bool parentLinks = false;
    // The geometry is GpuSceneGeometry::fromBoxes's (read without the triangle texels).
    bool boxPairs = false;
    // With slotsThroughBinding, 0 for one binding of the whole array, else binding 0 holds slots
    // [0, splitSlots) and binding 1 the rest (node arrays above one binding's range).
    uint32_t splitSlots = 0;
    // Read the sorted keys through makeSlotSet's texel view instead of push.keys.
    bool keysFromTexels = false;
    // Read the sibling's child slot in the climb through makeSlotSet's storage texel view of the nodes (two
    // imageLoad) instead of the slot binding or address.
    bool siblingsFromTexels = false;
    // Rows of leaves per subgroup, 1 or 2.
    uint32_t rowsPerSubgroup = 1;
    // Exchange the visit words through makeSlotSet's R32UI storage texel view of them (imageAtomicExchange,
    // the far ends beside them) instead of 64-bit atomics on push.visitWords.
    bool visitsAsTexels = false;
    bool operator==(const LbvhBottomUpConfig&) const = default;
};

class LbvhBottomUpPass {
public:
    LbvhBottomUpPass(const Context& ctx, const LbvhBottomUpConfig& config);
    const LbvhBottomUpConfig& config() const { return config_; }
    // The most 32-byte slots one binding may hold: maxStorageBufferRange, in whole 256-byte steps so that
    // a second binding's offset is aligned on any device.
    static uint32_t maxSlotsPerBinding(const Context& ctx);
    // The set for record(): storage-buffer bindings of `nodes`, the array push.nodes points at (with no
    // split, binding 0 covers its first maxStorageBufferRange bytes and binding 1 repeats it, unused);
    // binding 2, an RG32UI view of the sorted keys push.keys points at (any valid view when the pass reads
    // them by address); binding 3, the build header push.header points at as a uniform buffer (it needs
    // VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT), read for rootSplit: lavapipe loads a uniform buffer at a
    // constant offset once, where a storage or buffer-reference load is a loop over the lanes.
    // Binding 4, an RGBA32UI storage texel view of `nodes` (any valid one without siblingsFromTexels).
    // Binding 5, an R32UI storage texel view of the visit words push.visitWords points at (any valid one
    // without visitsAsTexels).
    BindingSet makeSlotSet(const Context& ctx, const Buffer& nodes, const TexelBufferView& keys,
                           const Buffer& header, const TexelBufferView& nodeTexels,
                           const TexelBufferView& visitTexels) const;
    // Binds, pushes and dispatches one thread per leaf, or per two (rowsPerSubgroup 2), n >= 2; the caller
    // owns the buffers, the barriers and the timing scope. `geometry` is a GpuSceneGeometry::texels set
    // (engine/bvh/gpu_scene_geometry.h).
    void record(CommandRecorder& rec, const gpu::BvhBottomUpPush& push, VkDescriptorSet geometry,
                VkDescriptorSet slots) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    BindingSet slotLayout_;      // likewise, for makeSlotSet's sets
    LbvhBottomUpConfig config_;
    ComputePipeline pipeline_;
};

}  // namespace rt
