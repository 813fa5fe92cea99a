#pragma once
// The scene's shading data on the GPU for the path tracer (descriptor set 2 of shaders/shared/pt.h): vertex
// attributes, materials, every texture in one texel buffer, the light list with its alias table, and the
// environment map with its sampling distribution. Built once per scene; the passes only read it.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/io/exr_image.h"
#include "engine/scene/light_tables.h"
#include "engine/vk/buffer.h"
#include "engine/vk/descriptors.h"
#include "shaders/shared/pt.h"

namespace rt {

class Context;
struct GpuSceneGeometry;
namespace scene {
struct Scene;
}

// The set layout of PtSceneData::set(): kPtSceneBindingCount uniform texel buffers.
std::vector<BindingDesc> ptSceneBindings();

struct PtSceneSummary {
    uint32_t lightCount = 0;
    uint32_t emitterCount = 0;
    uint32_t punctualCount = 0;
    bool environmentIsLight = false;
    uint64_t textureTexels = 0;
    uint64_t deviceBytes = 0;
};

class PtSceneData {
public:
    // `geometry` is the scene's uploaded triangle soup (its positions and triangles are viewed, not copied);
    // `environmentMap` is the decoded --env map, or empty for a constant environment. Textures that do not
    // fit one texel buffer (maxTexelBufferElements) are halved, largest first, with a warning.
    PtSceneData(const Context& ctx, const scene::Scene& scene, const GpuSceneGeometry& geometry,
                const RgbaImage& environmentMap);
    PtSceneData(PtSceneData&&) noexcept = default;

    VkDescriptorSet set() const { return set_.set(); }
    // Writes the environment, light and scene-sphere fields of `frame` and ORs in its attribute flags.
    void fillFrame(gpu::PtFrame& frame) const;
    const PtSceneSummary& summary() const { return summary_; }
    // The gpu::kPtFeature* bits this scene uses (the frame's own, NEE and AOVs, are the renderer's).
    uint32_t features() const { return features_; }
    const std::vector<std::string>& warnings() const { return warnings_; }

private:
    void addView(uint32_t binding, Buffer buffer, VkFormat format, VkDeviceSize texelBytes, const std::string& name);
    template <class T>
    void addTexels(uint32_t binding, const std::vector<T>& values, VkFormat format, const std::string& name);

    const Context* ctx_ = nullptr;
    std::vector<Buffer> buffers_;
    std::vector<TexelBufferView> views_;
    BindingSet set_;
    PtSceneSummary summary_;
    std::vector<std::string> warnings_;
    gpu::PtFrame frameFields_{};
    uint32_t features_ = 0;
};

}  // namespace rt
