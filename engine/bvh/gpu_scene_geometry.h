#pragma once
// The triangle soup on the GPU as the BVH build and traversal read it: one vec4 per vertex (xyz = world
// position, w = 1; vec4 rather than 3 floats so each vertex is one aligned 16-byte load) and three uint
// vertex indices per triangle.
#include <cstdint>
#include <glm/glm.hpp>
#include <span>

#include "engine/vk/buffer.h"

namespace rt {

class Context;
namespace scene {
struct Scene;
}

struct GpuSceneGeometry {
    Buffer positions;  // vertexCount vec4
    Buffer triangles;  // triangleCount * 3 uint
    uint32_t vertexCount = 0;
    uint32_t triangleCount = 0;

    static GpuSceneGeometry upload(const Context& ctx, std::span<const glm::vec3> positions,
                                   std::span<const glm::uvec3> triangles);
    static GpuSceneGeometry upload(const Context& ctx, const scene::Scene& scene);
};

}  // namespace rt
