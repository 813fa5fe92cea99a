#pragma once
// bvh/bounds: the scene box, reduced over the triangles (shaders/bvh/bounds.comp).
#include <cstdint>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class BoundsPass {
public:
    explicit BoundsPass(const Context& ctx);
    // Binds, pushes and dispatches one thread per triangle; the caller owns the buffers, the barriers and the
    // timing scope.
    // `geometry` is a GpuSceneGeometry::texels set (engine/bvh/gpu_scene_geometry.h).
    void record(CommandRecorder& rec, const gpu::BvhBoundsPush& push, VkDescriptorSet geometry) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    ComputePipeline pipeline_;
};

}  // namespace rt
