#include "engine/passes/bounds_pass.h"

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/vk/command_recorder.h"

namespace rt {

BoundsPass::BoundsPass(const Context& ctx)
    : geometryLayout_(ctx, geometryTexelBindings(), "bounds_pass/geometry-layout") {
    for (uint32_t overVertices = 0; overVertices <= 1; ++overVertices)
        pipelines_[overVertices] =
            ComputePipeline(ctx, PipelineDesc{"bvh/bounds", gpu::kBvhReduceWorkgroupSize, sizeof(gpu::BvhBoundsPush),
                                              {overVertices}, {geometryLayout_.layout()}});
}

void BoundsPass::record(CommandRecorder& rec, const GpuSceneGeometry& geometry, VkDeviceAddress header) const {
    const bool overVertices = geometry.everyVertexUsed;
    gpu::BvhBoundsPush push{header, overVertices ? geometry.vertexCount : geometry.triangleCount, 0};
    rec.bind(pipelines_[overVertices ? 1 : 0]);
    rec.bindSet(geometry.texels.set());
    rec.push(push);
    rec.dispatchThreads((uint64_t{push.count} + gpu::kBvhBoundsItemsPerInvocation - 1) /
                        gpu::kBvhBoundsItemsPerInvocation);
}

}  // namespace rt
