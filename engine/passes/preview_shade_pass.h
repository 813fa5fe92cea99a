#pragma once
// Eye-light shading of primary hits, accumulated into the image: shaders/preview/preview_shade.comp.
// Every input is read through texel views (on lavapipe a buffer-reference load is a loop over the lanes
// whose passes wait on each other; a texel fetch is an independent gather): the scene's geometry texels
// (set 0), the rays' RayBuffer set (set 1) and the set of PreviewShadeInputs (set 2).
#include <vector>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/preview.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

// Texel views of the shading inputs: hits (RGBA32UI, gpu::Hit), per-vertex normals (RGBA32F), per-triangle
// material ids (R32UI), gpu::PreviewMaterial (2 RGBA32F texels each) and the image being accumulated
// (RGBA32F, read back each sample). The buffers need VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, at least one
// texel each, and must outlive this.
class PreviewShadeInputs {
public:
    PreviewShadeInputs(const Context& ctx, const Buffer& hits, const Buffer& normals,
                       const Buffer& triangleMaterials, const Buffer& materials, const Buffer& image);
    VkDescriptorSet set() const { return set_.set(); }

private:
    std::vector<TexelBufferView> views_;
    BindingSet set_;
};

class PreviewShadePass {
public:
    explicit PreviewShadePass(const Context& ctx);
    // push carries the image's address and the constants; scope "shade". `geometry` is the scene's
    // GpuSceneGeometry::texels set, `rays` a RayBuffer's set.
    void record(CommandRecorder& rec, const gpu::PreviewShadePush& push, VkDescriptorSet geometry,
                VkDescriptorSet rays, const PreviewShadeInputs& inputs) const;

private:
    BindingSet geometryLayout_, rayLayout_, inputLayout_;  // only their layouts
    ComputePipeline pipeline_;
};

}  // namespace rt
