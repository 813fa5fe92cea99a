#pragma once
// bvh/hierarchy (--bvh karras), first pass: the root's split position, and the trees of 0 or 1 triangles
// whole (shaders/bvh/lbvh_root.comp).
#include <cstdint>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class LbvhRootPass {
public:
    LbvhRootPass(const Context& ctx, uint32_t mortonBits);
    // Binds, pushes and dispatches one invocation; the caller owns the buffers, the barriers and the
    // timing scope.
    // `geometry` is a GpuSceneGeometry::texels set (engine/bvh/gpu_scene_geometry.h).
    void record(CommandRecorder& rec, const gpu::BvhRootPush& push, VkDescriptorSet geometry) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    ComputePipeline pipeline_;
};

}  // namespace rt
