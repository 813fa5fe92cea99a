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

class LbvhBottomUpPass {
public:
    // collapse: also write keep[] and ranges[] for bvh/collapse (--max-leaf-size > 1).
    LbvhBottomUpPass(const Context& ctx, uint32_t mortonBits, bool collapse);
    // Binds, pushes and dispatches one thread per leaf (n >= 2); the caller owns the buffers, the barriers
    // and the timing scope.
    // `geometry` is a GpuSceneGeometry::texels set (engine/bvh/gpu_scene_geometry.h).
    void record(CommandRecorder& rec, const gpu::BvhBottomUpPush& push, VkDescriptorSet geometry) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    ComputePipeline pipeline_;
};

}  // namespace rt
