#pragma once

// What the app prints after loading (formatLoadStats) and the up-front GPU size check (sceneGpuBytes).

#include <cstdint>
#include <string>

#include "engine/scene/scene.h"

namespace rt::scene {

// An estimate of the device memory a scene occupies once uploaded and its BVH built, so that a scene
// too large for the device is refused before any GPU work. Per-item sizes follow std430 layouts:
//   vertices   position, normal as vec4 (16 B each), texcoord 8 B; tangent 16 B, colour 16 B and
//              second texcoord 8 B when present
//   triangles  indices as uvec4 (16 B), material 4 B, world-space corners for intersection 3 x 16 B
//   BVH        LBVH with 2N - 1 nodes of 64 B, per-primitive bounds 32 B, Morton keys and values
//              (8 + 4 B) double-buffered for the radix sort
//   textures   RGBA8 texels, plus a third for mipmaps where the sampler asks for them
//   other      materials (96 B), lights (64 B), emissive-triangle table and CDF (8 B each)
// Resolution-dependent buffers (ray queues, accumulation) are not included: the renderer adds those.
struct GpuFootprint {
    uint64_t vertexBytes = 0;
    uint64_t triangleBytes = 0;
    uint64_t bvhBytes = 0;
    uint64_t textureBytes = 0;
    uint64_t otherBytes = 0;
    uint64_t largestBufferBytes = 0;  // compare with maxStorageBufferRange
    uint64_t totalBytes() const { return vertexBytes + triangleBytes + bvhBytes + textureBytes + otherBytes; }
};

GpuFootprint gpuFootprint(const Scene& scene);
uint64_t sceneGpuBytes(const Scene& scene);

// Several lines, no trailing newline: counts, bounds, lights and environment (with the line that says
// why it is what it is), camera, and the load time per phase.
std::string formatLoadStats(const Scene& scene);

// 1234567 -> "1,234,567"; 3.5 GiB -> "3.50 GiB".
std::string withThousands(uint64_t value);
std::string humanBytes(uint64_t bytes);

}  // namespace rt::scene
