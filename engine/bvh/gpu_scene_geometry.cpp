#include "engine/bvh/gpu_scene_geometry.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/scene/scene.h"
#include "engine/vk/context.h"

namespace rt {

std::vector<BindingDesc> geometryTexelBindings() {
    return {{0, BindingKind::UniformTexelBuffer}, {1, BindingKind::UniformTexelBuffer}};
}

GpuSceneGeometry GpuSceneGeometry::upload(const Context& ctx, std::span<const glm::vec3> positions,
                                          std::span<const glm::uvec3> triangles) {
    const uint64_t texelLimit = ctx.info().maxTexelBufferElements;
    if (positions.size() > texelLimit || triangles.size() > texelLimit)
        throw std::invalid_argument("scene geometry: " + std::to_string(triangles.size()) + " triangles and " +
                                    std::to_string(positions.size()) +
                                    " vertices are more than the device can bind as texel buffers "
                                    "(maxTexelBufferElements " + std::to_string(texelLimit) + ")");
    if (positions.size() > UINT32_MAX || triangles.size() > (1u << 30))
        throw std::invalid_argument("scene geometry: " + std::to_string(triangles.size()) +
                                    " triangles are more than the BVH build supports (2^30)");
    std::vector<uint8_t> used(positions.size(), 0);
    for (size_t i = 0; i < triangles.size(); ++i) {
        const glm::uvec3& t = triangles[i];
        if (t.x >= positions.size() || t.y >= positions.size() || t.z >= positions.size())
            throw std::invalid_argument("scene geometry: triangle " + std::to_string(i) +
                                        " names a vertex past the " + std::to_string(positions.size()) +
                                        " given");
        used[t.x] = used[t.y] = used[t.z] = 1;
    }
    GpuSceneGeometry g;
    g.everyVertexUsed = !positions.empty() && std::find(used.begin(), used.end(), 0) == used.end();
    g.vertexCount = static_cast<uint32_t>(positions.size());
    g.triangleCount = static_cast<uint32_t>(triangles.size());
    // At least one texel each, so that the views and the set are valid for an empty scene too.
    std::vector<glm::vec4> packed(std::max<size_t>(positions.size(), 1), glm::vec4(0.0f));
    for (size_t i = 0; i < positions.size(); ++i) packed[i] = glm::vec4(positions[i], 1.0f);
    constexpr VkBufferUsageFlags kTexels = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    g.positions =
        Buffer(ctx, packed.size() * sizeof(glm::vec4), MemoryUsage::DeviceLocal, "scene/positions", kTexels);
    g.positions.upload(packed);
    std::vector<glm::uvec4> padded(std::max<size_t>(triangles.size(), 1), glm::uvec4(0u));
    for (size_t i = 0; i < triangles.size(); ++i) padded[i] = glm::uvec4(triangles[i], 0u);
    g.triangles =
        Buffer(ctx, padded.size() * sizeof(glm::uvec4), MemoryUsage::DeviceLocal, "scene/triangles", kTexels);
    g.triangles.upload(padded);
    g.positionTexels =
        TexelBufferView(ctx, g.positions, VK_FORMAT_R32G32B32A32_SFLOAT, 16, "scene/positions-texels");
    g.triangleTexels =
        TexelBufferView(ctx, g.triangles, VK_FORMAT_R32G32B32A32_UINT, 16, "scene/triangles-texels");
    g.texels = BindingSet(ctx, geometryTexelBindings(), "scene/geometry-texels");
    g.texels.writeTexelBuffer(0, g.positionTexels);
    g.texels.writeTexelBuffer(1, g.triangleTexels);
    return g;
}

GpuSceneGeometry GpuSceneGeometry::fromBoxes(const Context& ctx, std::span<const Aabb> boxes) {
    std::vector<glm::vec3> corners;
    std::vector<glm::uvec3> triangles;
    corners.reserve(2 * boxes.size());
    triangles.reserve(boxes.size());
    for (size_t i = 0; i < boxes.size(); ++i) {
        const Aabb& b = boxes[i];
        bool finite = !glm::any(glm::isnan(b.lo)) && !glm::any(glm::isinf(b.lo)) &&
                      !glm::any(glm::isnan(b.hi)) && !glm::any(glm::isinf(b.hi));
        if (!finite || glm::any(glm::greaterThan(b.lo, b.hi)))
            throw std::invalid_argument("scene geometry: box " + std::to_string(i) +
                                        " is not a finite box with lo <= hi");
        corners.push_back(b.lo);
        corners.push_back(b.hi);
        uint32_t first = static_cast<uint32_t>(2 * i);
        triangles.emplace_back(first, first + 1, first);
    }
    GpuSceneGeometry g = upload(ctx, corners, triangles);
    g.boxPairs = true;
    return g;
}

GpuSceneGeometry GpuSceneGeometry::upload(const Context& ctx, const scene::Scene& scene) {
    return upload(ctx, scene.positions, scene.triangles);
}

}  // namespace rt
