#pragma once
// bvh/hierarchy/nodes for --bvh karras-top-down: Karras 2012's construction, one thread per inner node,
// into the intermediate tree that bvh/layout and bvh/boxes finish (shaders/bvh/karras_nodes.comp).
#include <vulkan/vulkan.h>

#include <cstdint>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class KarrasNodesPass {
public:
    // keysFromTexels: the searches read the sorted keys through the RG32UI view of makeKeySet instead of
    // by address (faster on lavapipe); the set is bound either way.
    KarrasNodesPass(const Context& ctx, uint32_t mortonBits, bool keysFromTexels);
    bool keysFromTexels() const { return keysFromTexels_; }
    // Set 0: `keys` views the sorted keys as RG32UI texels (a placeholder when keysFromTexels is off).
    BindingSet makeKeySet(const Context& ctx, const TexelBufferView& keys) const;
    // One thread per sorted position (n >= 2); the caller owns the buffers, the barriers and the scope.
    void record(CommandRecorder& rec, const gpu::BvhKarrasNodesPush& push, VkDescriptorSet keys) const;

private:
    BindingSet keyLayout_;
    bool keysFromTexels_;
    ComputePipeline pipeline_;
};

}  // namespace rt
