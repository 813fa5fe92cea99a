#pragma once
// bvh/layout (split list): renumbers the split list's intermediate tree into the traversal layout of
// shaders/shared/bvh_node.h, writing the parent links bvh/boxes walks (shaders/bvh/lbvh_layout.comp).
#include <cstdint>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class LbvhLayoutPass {
public:
    explicit LbvhLayoutPass(const Context& ctx);
    // Binds, pushes and dispatches one thread per inner node (one for trees of 0 or 1 triangles); the caller
    // owns the buffers, the barriers and the timing scope.
    // `geometry` is a GpuSceneGeometry::texels set (engine/bvh/gpu_scene_geometry.h).
    void record(CommandRecorder& rec, const gpu::BvhLayoutPush& push, VkDescriptorSet geometry) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    ComputePipeline pipeline_;
};

}  // namespace rt
