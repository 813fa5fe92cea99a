#pragma once
// The ray sets the trace benchmark and the tests share, built on the host so that our kernels and Embree
// trace identical rays: primary rays from a camera, cosine-weighted diffuse bounces from their hits, and
// shadow rays from the hits towards sampled light points. Deterministic: every random number is a hash of
// (ray index, dimension, seed), as in shaders/lib/rng.glsl.
#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "engine/scene/scene.h"
#include "engine/trace/cpu_trace.h"
#include "shaders/shared/ray.h"

namespace rt::trace {

// One ray per pixel centre, row-major from the top-left, unit directions, tMin = 0, tMax = +inf. The
// aspect ratio is width / height (the camera's own is ignored).
std::vector<gpu::Ray> makePrimaryRays(const scene::Camera& camera, uint32_t width, uint32_t height);

// For each ray i that hit (hits[i].triangle != kHitMiss), in order: a cosine-weighted direction about the
// geometric normal on the side the ray came from, starting at the rebuilt hit point moved off the surface
// with offsetRayOrigin. Rays that missed produce nothing.
std::vector<gpu::Ray> makeDiffuseRays(const TriangleMesh& mesh, std::span<const gpu::Ray> rays,
                                      std::span<const gpu::Hit> hits, uint32_t seed);

// For each ray i that hit: a ray towards lightPoints[hash(i) % size] with tMax just short of the point
// (1 - 1e-4 of the distance), unit direction. Skipped where the point lies behind the surface as seen by
// the incoming ray (a renderer would not trace those), so the set may be smaller than the hits.
std::vector<gpu::Ray> makeShadowRays(const TriangleMesh& mesh, std::span<const gpu::Ray> rays,
                                     std::span<const gpu::Hit> hits, std::span<const glm::vec3> lightPoints,
                                     uint32_t seed);

// Points on the scene's lights: punctual light positions (directional lights are skipped), then points
// on emissive triangles, area-weighted. A scene with neither (all the shared scenes) gets a stand-in area
// light: the top tenth of its bounds along +y, glTF's up axis, sampled uniformly.
std::vector<glm::vec3> sampleLightPoints(const scene::Scene& scene, uint32_t count, uint32_t seed);

// A float in [0, 1) from (index, dimension, seed): the host copy of lib/rng.glsl's randomUnit.
float hashedUnit(uint32_t index, uint32_t dimension, uint32_t seed);

}  // namespace rt::trace
