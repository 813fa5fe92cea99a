#pragma once
// bvh/bounds: the scene box, reduced over the triangles (shaders/bvh/bounds.comp).
#include <cstdint>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
struct GpuSceneGeometry;
class Context;

class BoundsPass {
public:
    explicit BoundsPass(const Context& ctx);
    // Binds, pushes and dispatches one thread per triangle; the caller owns the buffers, the barriers and the
    // timing scope.
    // Reduces geometry's scene box into the BvhBuildHeader at `header` (over its vertices when every vertex
    // is used, else over its triangles).
    void record(CommandRecorder& rec, const GpuSceneGeometry& geometry, VkDeviceAddress header) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    ComputePipeline pipelines_[2];  // over triangles, over vertices
};

}  // namespace rt
