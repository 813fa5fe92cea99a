#include "engine/passes/preview_shade_pass.h"

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/trace/ray_buffer.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"

namespace rt {
namespace {

std::vector<BindingDesc> inputBindings() {
    std::vector<BindingDesc> b;
    for (uint32_t i = 0; i < 5; ++i) b.push_back({i, BindingKind::UniformTexelBuffer});
    return b;
}

}  // namespace

PreviewShadeInputs::PreviewShadeInputs(const Context& ctx, const Buffer& hits, const Buffer& normals,
                                       const Buffer& triangleMaterials, const Buffer& materials,
                                       const Buffer& image)
    : set_(ctx, inputBindings(), "preview/shade-inputs") {
    views_.emplace_back(ctx, hits, VK_FORMAT_R32G32B32A32_UINT, 16, "preview/hits-view");
    views_.emplace_back(ctx, normals, VK_FORMAT_R32G32B32A32_SFLOAT, 16, "preview/normals-view");
    views_.emplace_back(ctx, triangleMaterials, VK_FORMAT_R32_UINT, 4, "preview/triangle-materials-view");
    views_.emplace_back(ctx, materials, VK_FORMAT_R32G32B32A32_SFLOAT, 16, "preview/materials-view");
    views_.emplace_back(ctx, image, VK_FORMAT_R32G32B32A32_SFLOAT, 16, "preview/image-view");
    for (uint32_t i = 0; i < views_.size(); ++i) set_.writeTexelBuffer(i, views_[i]);
}

PreviewShadePass::PreviewShadePass(const Context& ctx)
    : geometryLayout_(ctx, geometryTexelBindings(), "preview/shade/geometry-layout"),
      rayLayout_(ctx, traceRayBindings(), "preview/shade/ray-layout"),
      inputLayout_(ctx, inputBindings(), "preview/shade/input-layout"),
      pipeline_(ctx, PipelineDesc{"preview/preview_shade",
                                  gpu::kPreviewWorkgroupSize,
                                  sizeof(gpu::PreviewShadePush),
                                  {},
                                  {geometryLayout_.layout(), rayLayout_.layout(), inputLayout_.layout()}}) {}

void PreviewShadePass::record(CommandRecorder& rec, const gpu::PreviewShadePush& push,
                              VkDescriptorSet geometry, VkDescriptorSet rays,
                              const PreviewShadeInputs& inputs) const {
    auto scope = rec.scope("shade");
    rec.bind(pipeline_);
    rec.bindSet(geometry, 0);
    rec.bindSet(rays, 1);
    rec.bindSet(inputs.set(), 2);
    rec.push(push);
    rec.dispatchThreads(push.pixelCount);
}

}  // namespace rt
