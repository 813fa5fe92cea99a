#include "engine/shading/pt_scene_data.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/scene/scene.h"
#include "engine/vk/context.h"

namespace rt {
namespace {

constexpr VkBufferUsageFlags kTexels = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;

uint32_t asBits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}
float fromBits(uint32_t u) {
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

void packSlot(std::vector<glm::vec4>& out, int32_t texture, const scene::TextureTransform& uv) {
    const uint32_t index = texture == scene::kNoTexture ? gpu::kPtNoTexture : static_cast<uint32_t>(texture);
    out.emplace_back(uv.row0(), fromBits(index));
    out.emplace_back(uv.row1(), fromBits(uv.texCoord));
}

std::vector<glm::vec4> packMaterials(const std::vector<scene::Material>& materials) {
    std::vector<glm::vec4> texels;
    texels.reserve(std::max<size_t>(materials.size(), 1) * gpu::kPtMaterialTexels);
    for (const scene::Material& m : materials) {
        uint32_t flags = 0;
        if (m.alphaMode == scene::AlphaMode::Mask) flags |= gpu::kPtMaterialAlphaMask;
        if (m.alphaMode == scene::AlphaMode::Blend) flags |= gpu::kPtMaterialAlphaBlend;
        if (m.doubleSided) flags |= gpu::kPtMaterialDoubleSided;
        if (m.unlit) flags |= gpu::kPtMaterialUnlit;
        if (m.thinWalled) flags |= gpu::kPtMaterialThinWalled;
        if (scene::isEmissive(m)) flags |= gpu::kPtMaterialEmissive;
        texels.push_back(m.baseColorFactor);
        texels.emplace_back(m.emissive, m.alphaCutoff);
        texels.emplace_back(m.metallic, m.roughness, m.normalScale, m.ior);
        texels.emplace_back(m.specularColorFactor, m.specularFactor);
        texels.emplace_back(m.transmission, fromBits(flags), 0.0f, 0.0f);
        packSlot(texels, m.baseColorTexture, m.baseColorUv);
        packSlot(texels, m.metallicRoughnessTexture, m.metallicRoughnessUv);
        packSlot(texels, m.emissiveTexture, m.emissiveUv);
        packSlot(texels, m.normalTexture, m.normalUv);
        packSlot(texels, m.specularTexture, m.specularUv);
        packSlot(texels, m.specularColorTexture, m.specularColorUv);
        packSlot(texels, m.transmissionTexture, m.transmissionUv);
    }
    if (texels.empty()) texels.resize(gpu::kPtMaterialTexels, glm::vec4(0.0f));
    return texels;
}

// A texture at half its size (2x2 box filter, odd edges repeated), for scenes whose textures exceed one
// texel buffer.
void halve(scene::Texture& t) {
    const uint32_t w = std::max(1u, t.width / 2), h = std::max(1u, t.height / 2);
    std::vector<uint8_t> out(size_t{w} * h * 4);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c) {
                uint32_t sum = 0;
                for (uint32_t dy = 0; dy < 2; ++dy)
                    for (uint32_t dx = 0; dx < 2; ++dx) {
                        const uint32_t sx = std::min(2 * x + dx, t.width - 1), sy = std::min(2 * y + dy, t.height - 1);
                        sum += t.rgba8[(size_t{sy} * t.width + sx) * 4 + c];
                    }
                out[(size_t{y} * w + x) * 4 + c] = static_cast<uint8_t>((sum + 2) / 4);
            }
    t.width = w;
    t.height = h;
    t.rgba8 = std::move(out);
}

}  // namespace

std::vector<BindingDesc> ptSceneBindings() {
    std::vector<BindingDesc> b;
    for (uint32_t i = 0; i < gpu::kPtSceneBindingCount; ++i) b.push_back({i, BindingKind::UniformTexelBuffer});
    return b;
}

void PtSceneData::addView(uint32_t binding, Buffer buffer, VkFormat format, VkDeviceSize texelBytes,
                          const std::string& name) {
    views_.emplace_back(*ctx_, buffer, format, texelBytes, name + "-view");
    set_.writeTexelBuffer(binding, views_.back());
    summary_.deviceBytes += buffer.sizeBytes();
    buffers_.push_back(std::move(buffer));
}

template <class T>
void PtSceneData::addTexels(uint32_t binding, const std::vector<T>& values, VkFormat format, const std::string& name) {
    const size_t count = std::max<size_t>(values.size(), 1);
    if (count > ctx_->info().maxTexelBufferElements)
        throw std::runtime_error(name + " needs " + std::to_string(count) + " texels, more than " + ctx_->info().name +
                                 "'s maxTexelBufferElements (" + std::to_string(ctx_->info().maxTexelBufferElements) +
                                 ")");
    Buffer buffer(*ctx_, count * sizeof(T), MemoryUsage::DeviceLocal, name, kTexels);
    if (!values.empty()) buffer.upload(values);
    addView(binding, std::move(buffer), format, sizeof(T), name);
}

PtSceneData::PtSceneData(const Context& ctx, const scene::Scene& scene, const GpuSceneGeometry& geometry,
                         const RgbaImage& environmentMap)
    : ctx_(&ctx), set_(ctx, ptSceneBindings(), "pt/scene-set") {
    buffers_.reserve(gpu::kPtSceneBindingCount);
    views_.reserve(gpu::kPtSceneBindingCount + 2);
    const size_t vertices = scene.positions.size();

    // Positions and triangles are the BVH's own buffers, viewed again for this set.
    views_.emplace_back(ctx, geometry.positions, VK_FORMAT_R32G32B32A32_SFLOAT, 16, "pt/positions-view");
    set_.writeTexelBuffer(gpu::kPtBindingPositions, views_.back());
    views_.emplace_back(ctx, geometry.triangles, VK_FORMAT_R32G32B32A32_UINT, 16, "pt/triangles-view");
    set_.writeTexelBuffer(gpu::kPtBindingTriangles, views_.back());

    {
        std::vector<glm::vec4> normals(vertices);
        for (size_t v = 0; v < vertices; ++v) normals[v] = glm::vec4(scene.normals[v], 0.0f);
        addTexels(gpu::kPtBindingNormals, normals, VK_FORMAT_R32G32B32A32_SFLOAT, "pt/normals");
    }
    {
        std::vector<glm::vec4> uvs(vertices);
        for (size_t v = 0; v < vertices; ++v) {
            const glm::vec2 uv0 = v < scene.texcoords.size() ? scene.texcoords[v] : glm::vec2(0.0f);
            const glm::vec2 uv1 = v < scene.texcoords1.size() ? scene.texcoords1[v] : glm::vec2(0.0f);
            uvs[v] = glm::vec4(uv0, uv1);
        }
        addTexels(gpu::kPtBindingTexcoords, uvs, VK_FORMAT_R32G32B32A32_SFLOAT, "pt/texcoords");
    }
    addTexels(gpu::kPtBindingTangents, scene.tangents, VK_FORMAT_R32G32B32A32_SFLOAT, "pt/tangents");
    // Without COLOR_0 the shaders take white (kPtFeatureVertexColors off) and this is a placeholder.
    addTexels(gpu::kPtBindingColors, scene.colors, VK_FORMAT_R32G32B32A32_SFLOAT, "pt/colors");
    if (!scene.colors.empty()) features_ |= gpu::kPtFeatureVertexColors;
    for (const scene::Material& m : scene.materials) {
        for (int32_t t : {m.baseColorTexture, m.metallicRoughnessTexture, m.emissiveTexture, m.normalTexture,
                          m.specularTexture, m.specularColorTexture, m.transmissionTexture})
            if (t != scene::kNoTexture) features_ |= gpu::kPtFeatureTextures;
        if (m.normalTexture != scene::kNoTexture) features_ |= gpu::kPtFeatureNormalMaps;
        if (m.transmission > 0.0f) features_ |= gpu::kPtFeatureTransmission | gpu::kPtFeatureMicrofacet;
        if (m.metallic > 0.0f || m.specularFactor > 0.0f) features_ |= gpu::kPtFeatureMicrofacet;
        if (m.alphaMode != scene::AlphaMode::Opaque) features_ |= gpu::kPtFeatureAlpha;
        if (m.unlit) features_ |= gpu::kPtFeatureUnlit;
    }
    addTexels(gpu::kPtBindingTriangleMaterials, scene.triangleMaterials, VK_FORMAT_R32_UINT, "pt/triangle-materials");
    addTexels(gpu::kPtBindingMaterials, packMaterials(scene.materials), VK_FORMAT_R32G32B32A32_SFLOAT, "pt/materials");

    // Textures: one RGBA8 texel buffer, halving the largest until the whole set fits one view.
    {
        std::vector<scene::Texture> textures = scene.textures;
        const uint64_t limit = ctx.info().maxTexelBufferElements;
        auto total = [&] {
            uint64_t sum = 0;
            for (const scene::Texture& t : textures) sum += uint64_t{t.width} * t.height;
            return sum;
        };
        uint32_t halvings = 0;
        while (total() > limit) {
            auto largest = std::max_element(textures.begin(), textures.end(), [](const auto& a, const auto& b) {
                return uint64_t{a.width} * a.height < uint64_t{b.width} * b.height;
            });
            halve(*largest);
            ++halvings;
        }
        if (halvings > 0)
            warnings_.push_back("the scene's textures exceed one texel buffer of " + std::to_string(limit) +
                                " texels on " + ctx.info().name + "; " + std::to_string(halvings) +
                                " were halved in size");
        std::vector<glm::uvec4> table;
        std::vector<uint8_t> texels;
        texels.reserve(total() * 4);
        for (const scene::Texture& t : textures) {
            uint32_t flags = static_cast<uint32_t>(t.wrapS) | (static_cast<uint32_t>(t.wrapT) << 2);
            if (t.magFilter == scene::FilterMode::Nearest) flags |= gpu::kPtTextureNearest;
            if (t.colorSpace == scene::ColorSpace::Srgb) flags |= gpu::kPtTextureSrgb;
            table.emplace_back(static_cast<uint32_t>(texels.size() / 4), t.width, t.height, flags);
            texels.insert(texels.end(), t.rgba8.begin(), t.rgba8.end());
        }
        summary_.textureTexels = texels.size() / 4;
        addTexels(gpu::kPtBindingTextureTable, table, VK_FORMAT_R32G32B32A32_UINT, "pt/texture-table");
        std::vector<uint32_t> packed(texels.size() / 4);
        if (!packed.empty()) std::memcpy(packed.data(), texels.data(), texels.size());
        addTexels(gpu::kPtBindingTextureTexels, packed, VK_FORMAT_R8G8B8A8_UNORM, "pt/texture-texels");
    }

    // Environment: constant, or the map with its distribution.
    const glm::vec3 envScale = scene.environment.radiance;
    double envMean = (static_cast<double>(envScale.r) + envScale.g + envScale.b) / 3.0;
    frameFields_.environment = glm::vec4(envScale, 0.0f);
    std::vector<glm::vec4> envTexels;
    std::vector<float> marginal, conditional;
    if (!environmentMap.rgba.empty()) {
        const auto w = static_cast<uint32_t>(environmentMap.width), h = static_cast<uint32_t>(environmentMap.height);
        scene::EnvironmentDistribution d = scene::buildEnvironmentDistribution(environmentMap.rgba, w, h, envScale);
        envMean = d.meanRadiance;
        envTexels.resize(size_t{w} * h);
        std::memcpy(envTexels.data(), environmentMap.rgba.data(), envTexels.size() * sizeof(glm::vec4));
        marginal = std::move(d.marginalCdf);
        conditional = std::move(d.conditionalCdf);
        frameFields_.environment.w = 1.0f;
        features_ |= gpu::kPtFeatureEnvMap;
        frameFields_.envMapSize = glm::uvec4(w, h, gpu::kPtNoTexture, 0);
        frameFields_.envMapStats = glm::vec4(static_cast<float>(d.integral), 0.0f, 0.0f, 0.0f);
    } else {
        frameFields_.envMapSize = glm::uvec4(0, 0, gpu::kPtNoTexture, 0);
    }
    addTexels(gpu::kPtBindingEnvTexels, envTexels, VK_FORMAT_R32G32B32A32_SFLOAT, "pt/env-texels");
    addTexels(gpu::kPtBindingEnvMarginal, marginal, VK_FORMAT_R32_SFLOAT, "pt/env-marginal");
    addTexels(gpu::kPtBindingEnvConditional, conditional, VK_FORMAT_R32_SFLOAT, "pt/env-conditional");

    // Lights.
    scene::LightList lights = scene::buildLightList(scene, envMean);
    std::vector<glm::vec4> lightTexels;
    lightTexels.reserve(lights.lights.size() * gpu::kPtLightTexels);
    for (size_t i = 0; i < lights.lights.size(); ++i) {
        const scene::LightEntry& e = lights.lights[i];
        const auto type = static_cast<uint32_t>(e.kind);
        lightTexels.emplace_back(lights.table.probability[i], fromBits(lights.table.alias[i]), lights.table.pmf[i],
                                 fromBits(type));
        if (e.kind == scene::LightKind::Triangle) {
            lightTexels.emplace_back(fromBits(e.index), 0.0f, 0.0f, 0.0f);
            lightTexels.emplace_back(0.0f);
            lightTexels.emplace_back(0.0f);
            ++summary_.emitterCount;
        } else if (e.kind == scene::LightKind::Environment) {
            lightTexels.emplace_back(0.0f);
            lightTexels.emplace_back(0.0f);
            lightTexels.emplace_back(0.0f);
            frameFields_.envMapSize.z = static_cast<uint32_t>(i);
            summary_.environmentIsLight = true;
        } else {
            const scene::PunctualLight& l = scene.lights[e.index];
            lightTexels.emplace_back(l.position, l.range);
            lightTexels.emplace_back(l.direction, std::cos(l.outerConeAngle));
            lightTexels.emplace_back(l.intensity, std::cos(l.innerConeAngle));
            ++summary_.punctualCount;
        }
    }
    summary_.lightCount = static_cast<uint32_t>(lights.lights.size());
    if (summary_.emitterCount > 0) features_ |= gpu::kPtFeatureEmitters;
    if (summary_.punctualCount > 0) features_ |= gpu::kPtFeaturePunctual;
    if (summary_.environmentIsLight) features_ |= gpu::kPtFeatureEnvLight;
    addTexels(gpu::kPtBindingLights, lightTexels, VK_FORMAT_R32G32B32A32_SFLOAT, "pt/lights");
    addTexels(gpu::kPtBindingTriangleLightPmf, lights.triangleLightPmf, VK_FORMAT_R32_SFLOAT, "pt/triangle-light-pmf");
    frameFields_.lightCount = summary_.lightCount;
    const scene::BoundingSphere sphere = scene::boundingSphere(scene);
    frameFields_.sceneSphere = glm::vec4(sphere.centre, sphere.radius);
}

void PtSceneData::fillFrame(gpu::PtFrame& frame) const {
    frame.environment = frameFields_.environment;
    frame.envMapSize = frameFields_.envMapSize;
    frame.envMapStats = frameFields_.envMapStats;
    frame.sceneSphere = frameFields_.sceneSphere;
    frame.lightCount = frameFields_.lightCount;
}

}  // namespace rt
