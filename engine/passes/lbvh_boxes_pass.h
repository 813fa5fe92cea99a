#pragma once
// bvh/boxes: bottom-up node boxes with atomic visit counters, shared by both builders
// (shaders/bvh/lbvh_boxes.comp).
#include <cstdint>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class LbvhBoxesPass {
public:
    LbvhBoxesPass(const Context& ctx, uint32_t mortonBits);
    // Binds, pushes and dispatches one thread per leaf; the caller owns the buffers, the barriers and the
    // timing scope.
    // `geometry` is a GpuSceneGeometry::texels set (engine/bvh/gpu_scene_geometry.h).
    void record(CommandRecorder& rec, const gpu::BvhBoxesPush& push, VkDescriptorSet geometry) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    ComputePipeline pipeline_;
};

}  // namespace rt
