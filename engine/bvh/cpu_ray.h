#pragma once
// CPU closest-hit queries for testing BVHs: Möller-Trumbore ray/triangle intersection, a brute-force loop
// over all triangles, and a stack traversal of the traversal layout (bvh_node.h). Ties in t go to the
// lower triangle id in both, so a correct BVH gives exactly the brute-force answer. No Vulkan here.
#include <cstdint>
#include <glm/glm.hpp>
#include <limits>
#include <span>

#include "engine/bvh/bvh_host.h"

namespace rt {

struct Ray {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f, 0.0f, 1.0f};
    float tMin = 0.0f;
    float tMax = std::numeric_limits<float>::infinity();
};

struct RayHit {
    float t = std::numeric_limits<float>::infinity();
    uint32_t prim = gpu::kBvhInvalidIndex;
    float u = 0.0f;
    float v = 0.0f;
    bool hit() const { return prim != gpu::kBvhInvalidIndex; }
};

// Möller & Trumbore 1997; double-sided; a hit needs tMin < t < tMax.
bool intersectTriangle(const Ray& ray, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, float& t,
                       float& u, float& v);

RayHit closestHitBruteForce(const Ray& ray, std::span<const glm::vec3> positions,
                            std::span<const glm::uvec3> triangles);

// nodesVisited (optional) counts the nodes popped, for the bench's traversal statistics.
RayHit closestHitBvh(const Ray& ray, const BvhHost& bvh, std::span<const glm::vec3> positions,
                     std::span<const glm::uvec3> triangles, uint64_t* nodesVisited = nullptr);

}  // namespace rt
