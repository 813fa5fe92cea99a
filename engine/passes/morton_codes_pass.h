#pragma once
// bvh/morton: Morton codes of the centre points, 30 or 63 bits (shaders/bvh/morton_codes.comp).
#include <cstdint>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

// Counting the first radix-sort pass's digits in bvh/morton (see the shader): the sort's buckets and
// chunks per work-group (RadixSort::digitBits, subgroupsPerWorkgroup); buckets = 0 fuses nothing.
struct MortonHistogramFusion {
    uint32_t buckets = 0;
    uint32_t subgroupsPerWorkgroup = 1;
};

class MortonCodesPass {
public:
    // boxPairs: the geometry is GpuSceneGeometry::fromBoxes's (read without the triangle texels).
    MortonCodesPass(const Context& ctx, uint32_t mortonBits, bool boxPairs = false,
                    const MortonHistogramFusion& fusion = {});
    bool boxPairs() const { return boxPairs_; }
    // Binds, pushes and dispatches one thread per triangle (with a fusion, one subgroup per chunk of
    // push.chunkRows rows); the caller owns the buffers, the barriers and the timing scope.
    // `geometry` is a GpuSceneGeometry::texels set (engine/bvh/gpu_scene_geometry.h).
    void record(CommandRecorder& rec, const gpu::BvhMortonPush& push, VkDescriptorSet geometry) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    bool boxPairs_;
    MortonHistogramFusion fusion_;
    uint32_t subgroupSize_;
    ComputePipeline pipeline_;
};

}  // namespace rt
