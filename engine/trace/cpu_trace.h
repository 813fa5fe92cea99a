#pragma once
// CPU references for the traversal kernels: the watertight ray/triangle test of shaders/lib/intersect.glsl
// operation for operation (so that lavapipe and the host agree bit for bit), brute-force closest and any
// hit over every triangle, and the ray-origin offset of shaders/lib/ray_offset.glsl. No Vulkan.
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <span>

#include "shaders/shared/ray.h"

namespace rt::trace {

struct TriangleMesh {
    std::span<const glm::vec3> positions;
    std::span<const glm::uvec3> triangles;
};

// What the watertight test precomputes per ray (Woop, Benthin and Wald 2013).
struct ShearedRay {
    glm::vec3 origin{0.0f};
    float tMin = 0.0f;
    glm::uvec3 axes{0, 1, 2};  // kx, ky, kz; kz = the dominant axis of the direction
    glm::vec3 shear{0.0f};     // d[kx] / d[kz], d[ky] / d[kz], 1 / d[kz]
};

ShearedRay shearRay(const gpu::Ray& ray);

// Hit iff tMin < t < tMax; t = T / det; barycentrics weight v1 and v2.
bool intersectTriangle(const ShearedRay& ray, const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2,
                       float tMax, float& t, glm::vec2& barycentrics);

// Optional alpha test, the CPU side of RT_TRACE_ALPHA_HOOK: called for candidate hits on triangles whose
// flag (gpu::kTraceTriangleAlphaMasked) is set; returns whether the hit counts.
struct AlphaMask {
    std::span<const uint32_t> triangleFlags;  // one per triangle
    std::function<bool(uint32_t triangle, glm::vec2 barycentrics)> accepts;
};

// Closest hit over all triangles in id order (a tie keeps the lower id). Miss: kHitMiss, t = tMax.
gpu::Hit bruteForceClosest(const TriangleMesh& mesh, const gpu::Ray& ray, const AlphaMask* alpha = nullptr);
// Whether any triangle is hit within (tMin, tMax): the lowest such id, or kHitMiss.
uint32_t bruteForceAny(const TriangleMesh& mesh, const gpu::Ray& ray, const AlphaMask* alpha = nullptr);

// The hit point rebuilt from the triangle and the barycentrics (closer to the surface than o + t d).
glm::vec3 hitPosition(const TriangleMesh& mesh, const gpu::Hit& hit);
// The triangle's unit geometric normal, (v1 - v0) x (v2 - v0) normalized; 0 for a degenerate triangle.
glm::vec3 geometricNormal(const TriangleMesh& mesh, uint32_t triangle);

// Ray Tracing Gems, chapter 6 (Wächter and Binder): the point moved off the surface along `normal` (unit,
// on the side the new ray leaves) by a number of float ULPs, so the offset scales with |p|.
glm::vec3 offsetRayOrigin(const glm::vec3& p, const glm::vec3& normal);

}  // namespace rt::trace
