#include "engine/trace/ray_sets.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rt::trace {
namespace {
constexpr float kPi = 3.14159265358979f;

uint32_t pcgHash(uint32_t v) {
    uint32_t state = v * 747796405u + 2891336453u;
    uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}
uint32_t hashCombine(uint32_t a, uint32_t b) {
    return pcgHash(a ^ (b + 0x9e3779b9u + (a << 6) + (a >> 2)));
}

// Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017.
void orthonormalBasis(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float c = n.x * n.y * a;
    t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

// The geometric normal of the hit triangle, turned to face the ray's origin.
glm::vec3 facingNormal(const TriangleMesh& mesh, const gpu::Ray& ray, const gpu::Hit& hit) {
    glm::vec3 n = geometricNormal(mesh, hit.triangle);
    return glm::dot(n, glm::vec3(ray.directionTMax)) > 0.0f ? -n : n;
}
}  // namespace

float hashedUnit(uint32_t index, uint32_t dimension, uint32_t seed) {
    uint32_t h = hashCombine(hashCombine(hashCombine(seed, index), 0u), dimension);
    return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

std::vector<gpu::Ray> makePrimaryRays(const scene::Camera& camera, uint32_t width, uint32_t height) {
    glm::vec3 forward = glm::normalize(camera.target - camera.position);
    glm::vec3 right = glm::normalize(glm::cross(forward, camera.up));
    glm::vec3 up = glm::cross(right, forward);
    float tanHalf = std::tan(camera.fovYRadians * 0.5f);
    float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1u));
    std::vector<gpu::Ray> rays;
    rays.reserve(uint64_t{width} * height);
    const float inf = std::numeric_limits<float>::infinity();
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            float u =
                (2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(width) - 1.0f) * tanHalf * aspect;
            float v = (1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(height)) * tanHalf;
            glm::vec3 dir = glm::normalize(forward + u * right + v * up);
            rays.push_back({glm::vec4(camera.position, 0.0f), glm::vec4(dir, inf)});
        }
    return rays;
}

std::vector<gpu::Ray> makeDiffuseRays(const TriangleMesh& mesh, std::span<const gpu::Ray> rays,
                                      std::span<const gpu::Hit> hits, uint32_t seed) {
    std::vector<gpu::Ray> out;
    const float inf = std::numeric_limits<float>::infinity();
    for (uint32_t i = 0; i < hits.size(); ++i) {
        if (hits[i].triangle == gpu::kHitMiss) continue;
        glm::vec3 n = facingNormal(mesh, rays[i], hits[i]);
        if (n == glm::vec3(0.0f)) continue;
        glm::vec3 t, b;
        orthonormalBasis(n, t, b);
        float r1 = hashedUnit(i, 0, seed), r2 = hashedUnit(i, 1, seed);
        float r = std::sqrt(r2), phi = 2.0f * kPi * r1;
        glm::vec3 dir =
            glm::normalize(r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(1.0f - r2) * n);
        glm::vec3 origin = offsetRayOrigin(hitPosition(mesh, hits[i]), n);
        out.push_back({glm::vec4(origin, 0.0f), glm::vec4(dir, inf)});
    }
    return out;
}

std::vector<gpu::Ray> makeShadowRays(const TriangleMesh& mesh, std::span<const gpu::Ray> rays,
                                     std::span<const gpu::Hit> hits, std::span<const glm::vec3> lightPoints,
                                     uint32_t seed) {
    std::vector<gpu::Ray> out;
    if (lightPoints.empty()) return out;
    for (uint32_t i = 0; i < hits.size(); ++i) {
        if (hits[i].triangle == gpu::kHitMiss) continue;
        glm::vec3 n = facingNormal(mesh, rays[i], hits[i]);
        if (n == glm::vec3(0.0f)) continue;
        uint32_t pick =
            static_cast<uint32_t>(hashedUnit(i, 2, seed) * static_cast<float>(lightPoints.size()));
        glm::vec3 light = lightPoints[std::min<size_t>(pick, lightPoints.size() - 1)];
        glm::vec3 origin = offsetRayOrigin(hitPosition(mesh, hits[i]), n);
        glm::vec3 toLight = light - origin;
        float distance = glm::length(toLight);
        if (!(distance > 0.0f) || glm::dot(toLight, n) <= 0.0f) continue;
        out.push_back({glm::vec4(origin, 0.0f), glm::vec4(toLight / distance, distance * (1.0f - 1e-4f))});
    }
    return out;
}

std::vector<glm::vec3> sampleLightPoints(const scene::Scene& scene, uint32_t count, uint32_t seed) {
    std::vector<glm::vec3> points;
    for (const scene::PunctualLight& light : scene.lights)
        if (light.type != scene::LightType::Directional) points.push_back(light.position);
    std::vector<uint32_t> emissive = scene::emissiveTriangles(scene);
    if (!emissive.empty()) {
        TriangleMesh mesh{scene.positions, scene.triangles};
        std::vector<double> cumulative;
        double total = 0;
        for (uint32_t t : emissive) {
            const glm::uvec3& tri = scene.triangles[t];
            total += 0.5 * glm::length(glm::cross(scene.positions[tri.y] - scene.positions[tri.x],
                                                  scene.positions[tri.z] - scene.positions[tri.x]));
            cumulative.push_back(total);
        }
        for (uint32_t i = 0; i < count; ++i) {
            double pick = hashedUnit(i, 0, seed) * total;
            size_t k = std::min<size_t>(
                std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
                emissive.size() - 1);
            float r1 = hashedUnit(i, 1, seed), r2 = hashedUnit(i, 2, seed);
            float su = std::sqrt(r1);
            gpu::Hit h{0.0f, emissive[k], glm::vec2(su * (1.0f - r2), su * r2)};
            points.push_back(hitPosition(mesh, h));
        }
    }
    if (!points.empty()) return points;
    glm::vec3 lo = scene.boundsMin, hi = scene.boundsMax;
    lo.y = hi.y - 0.1f * (hi.y - lo.y);
    for (uint32_t i = 0; i < count; ++i) {
        glm::vec3 r(hashedUnit(i, 0, seed), hashedUnit(i, 1, seed), hashedUnit(i, 2, seed));
        points.push_back(lo + r * (hi - lo));
    }
    return points;
}

}  // namespace rt::trace
