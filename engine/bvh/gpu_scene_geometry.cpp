#include "engine/bvh/gpu_scene_geometry.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace rt {

GpuSceneGeometry GpuSceneGeometry::upload(const Context& ctx, std::span<const glm::vec3> positions,
                                          std::span<const glm::uvec3> triangles) {
    if (positions.size() > UINT32_MAX || triangles.size() > (1u << 30))
        throw std::invalid_argument("scene geometry: " + std::to_string(triangles.size()) +
                                    " triangles are more than the BVH build supports (2^30)");
    for (size_t i = 0; i < triangles.size(); ++i) {
        const glm::uvec3& t = triangles[i];
        if (t.x >= positions.size() || t.y >= positions.size() || t.z >= positions.size())
            throw std::invalid_argument("scene geometry: triangle " + std::to_string(i) +
                                        " names a vertex past the " + std::to_string(positions.size()) +
                                        " given");
    }
    GpuSceneGeometry g;
    g.vertexCount = static_cast<uint32_t>(positions.size());
    g.triangleCount = static_cast<uint32_t>(triangles.size());
    std::vector<glm::vec4> packed(positions.size());
    for (size_t i = 0; i < positions.size(); ++i) packed[i] = glm::vec4(positions[i], 1.0f);
    g.positions = Buffer(ctx, packed.size() * sizeof(glm::vec4), MemoryUsage::DeviceLocal, "scene/positions");
    g.positions.upload(packed);
    static_assert(sizeof(glm::uvec3) == 12);
    g.triangles =
        Buffer(ctx, triangles.size() * sizeof(glm::uvec3), MemoryUsage::DeviceLocal, "scene/triangles");
    g.triangles.upload(triangles.data(), triangles.size() * sizeof(glm::uvec3));
    return g;
}

GpuSceneGeometry GpuSceneGeometry::upload(const Context& ctx, const scene::Scene& scene) {
    return upload(ctx, scene.positions, scene.triangles);
}

}  // namespace rt
