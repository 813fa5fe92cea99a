#pragma once
// bvh/morton: Morton codes of the centre points, 30 or 63 bits (shaders/bvh/morton_codes.comp).
#include <cstdint>

#include "engine/prims/radix_sort.h"
#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

// Counting the first radix-sort pass's digits in bvh/morton (see the shader): the sort's buckets and
// chunks per work-group (RadixSort::digitBits, subgroupsPerWorkgroup); buckets = 0 fuses nothing.
// perLaneCounters: each lane counts in its own counters in a RadixKeyTexels scratch, as the sort's texel
// passes do (RadixSort::buildsTexelPasses), instead of with shared-memory atomics.
struct MortonHistogramFusion {
    uint32_t buckets = 0;
    uint32_t subgroupsPerWorkgroup = 1;
    bool perLaneCounters = false;
};

class MortonCodesPass {
public:
    // boxPairs: the geometry is GpuSceneGeometry::fromBoxes's (read without the triangle texels).
    MortonCodesPass(const Context& ctx, uint32_t mortonBits, bool boxPairs = false,
                    const MortonHistogramFusion& fusion = {});
    bool boxPairs() const { return boxPairs_; }
    // Binds, pushes and dispatches one thread per triangle (with a fusion, one subgroup per chunk of
    // push.chunkRows rows); the caller owns the buffers, the barriers and the timing scope.
    // `geometry` is a GpuSceneGeometry::texels set (engine/bvh/gpu_scene_geometry.h); `counters`, with
    // perLaneCounters, a RadixKeyTexels set whose scratch holds the sort's lane counters for push.primCount
    // keys (RadixSort::scratchTexels).
    void record(CommandRecorder& rec, const gpu::BvhMortonPush& push, VkDescriptorSet geometry,
                VkDescriptorSet counters = VK_NULL_HANDLE) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    // The shader declares set 1 whether it counts per lane or not, so set 1 is always bound: the counters'
    // set, or this placeholder.
    RadixKeyTexelPlaceholder counterPlaceholder_;
    bool boxPairs_;
    MortonHistogramFusion fusion_;
    uint32_t subgroupSize_;
    ComputePipeline pipeline_;
};

}  // namespace rt
