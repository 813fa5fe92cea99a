#pragma once
// bvh/morton: Morton codes of the centre points, 30 or 63 bits (shaders/bvh/morton_codes.comp).
#include <cstdint>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class MortonCodesPass {
public:
    // boxPairs: the geometry is GpuSceneGeometry::fromBoxes's (read without the triangle texels).
    MortonCodesPass(const Context& ctx, uint32_t mortonBits, bool boxPairs = false);
    bool boxPairs() const { return boxPairs_; }
    // Binds, pushes and dispatches one thread per triangle; the caller owns the buffers, the barriers and the
    // timing scope.
    // `geometry` is a GpuSceneGeometry::texels set (engine/bvh/gpu_scene_geometry.h).
    void record(CommandRecorder& rec, const gpu::BvhMortonPush& push, VkDescriptorSet geometry) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    bool boxPairs_;
    ComputePipeline pipeline_;
};

}  // namespace rt
