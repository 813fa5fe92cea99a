#pragma once
// The triangle soup on the GPU as the BVH build and traversal read it: one vec4 per vertex (xyz = world
// position, w = 1) and one uvec4 per triangle (xyz = vertex indices, w = 0), so that each is one aligned
// 16-byte read. Both buffers are also bound as texel buffers (`texels`, shaders/lib/geometry_texels.glsl),
// which is how the BVH build passes read them: on llvmpipe a 16-byte texelFetch costs what one 4-byte
// buffer load does (every component of a buffer load is its own loop over the lanes).
#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "engine/bvh/bvh_host.h"
#include "engine/vk/buffer.h"
#include "engine/vk/descriptors.h"

namespace rt {

class Context;
namespace scene {
struct Scene;
}

// The set layout of GpuSceneGeometry::texels: binding 0 positions (RGBA32F), 1 triangles (RGBA32UI).
std::vector<BindingDesc> geometryTexelBindings();

struct GpuSceneGeometry {
    Buffer positions;  // max(vertexCount, 1) vec4
    Buffer triangles;  // max(triangleCount, 1) uvec4
    TexelBufferView positionTexels, triangleTexels;
    BindingSet texels;  // bind at set 0 of the passes that include lib/geometry_texels.glsl
    uint32_t vertexCount = 0;
    uint32_t triangleCount = 0;
    // Every vertex is a corner of some triangle (true for loaded scenes, which compact their vertices): the
    // scene box is then the vertices' box, which bvh/bounds reduces more cheaply.
    bool everyVertexUsed = false;
    // Made by fromBoxes: triangle t is (2t, 2t + 1, 2t), its box's two corners (lib/geometry_texels.glsl).
    bool boxPairs = false;

    static GpuSceneGeometry upload(const Context& ctx, std::span<const glm::vec3> positions,
                                   std::span<const glm::uvec3> triangles);
    // Primitive boxes as geometry, what Embree's rtcBuildBVH builds from: box t becomes the degenerate
    // triangle of its low and high corners, whose box it is exactly, so every builder and traversal takes
    // it as it is; the karras passes read the corners without the triangle texels. Throws
    // std::invalid_argument for a box with lo > hi on some axis or a non-finite corner.
    static GpuSceneGeometry fromBoxes(const Context& ctx, std::span<const Aabb> boxes);
    static GpuSceneGeometry upload(const Context& ctx, const scene::Scene& scene);
};

}  // namespace rt
