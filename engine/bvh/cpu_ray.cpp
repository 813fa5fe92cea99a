#include "engine/bvh/cpu_ray.h"

#include <algorithm>
#include <vector>

namespace rt {
namespace {

void offer(RayHit& best, float t, uint32_t prim, float u, float v) {
    if (t < best.t || (t == best.t && prim < best.prim)) best = RayHit{t, prim, u, v};
}

// Slab test against [tMin, tMax]; the far distance is widened by 1 + 2 gamma(3) so that boxes touching
// the hit point are never missed through rounding (Ize 2013, "Robust BVH Ray Traversal").
bool hitsBox(const Aabb& box, const glm::vec3& origin, const glm::vec3& invDir, float tMin, float tMax) {
    constexpr float kWiden = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);
    float t0 = tMin;
    float t1 = tMax;
    for (int a = 0; a < 3; ++a) {
        float tNear = (box.lo[a] - origin[a]) * invDir[a];
        float tFar = (box.hi[a] - origin[a]) * invDir[a];
        if (tNear > tFar) std::swap(tNear, tFar);
        if (!(tNear != tNear)) t0 = std::max(t0, tNear);  // NaN (0 * inf) leaves the interval unchanged
        if (!(tFar != tFar)) t1 = std::min(t1, tFar * kWiden);
        if (t0 > t1) return false;
    }
    return true;
}

}  // namespace

bool intersectTriangle(const Ray& ray, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, float& t,
                       float& u, float& v) {
    glm::vec3 e1 = b - a;
    glm::vec3 e2 = c - a;
    glm::vec3 p = glm::cross(ray.direction, e2);
    float det = glm::dot(e1, p);
    if (det == 0.0f) return false;
    float invDet = 1.0f / det;
    glm::vec3 s = ray.origin - a;
    u = glm::dot(s, p) * invDet;
    if (u < 0.0f || u > 1.0f) return false;
    glm::vec3 q = glm::cross(s, e1);
    v = glm::dot(ray.direction, q) * invDet;
    if (v < 0.0f || u + v > 1.0f) return false;
    t = glm::dot(e2, q) * invDet;
    return t > ray.tMin && t < ray.tMax;
}

RayHit closestHitBruteForce(const Ray& ray, std::span<const glm::vec3> positions,
                            std::span<const glm::uvec3> triangles) {
    RayHit best;
    for (uint32_t i = 0; i < triangles.size(); ++i) {
        float t, u, v;
        const glm::uvec3& tri = triangles[i];
        if (intersectTriangle(ray, positions[tri.x], positions[tri.y], positions[tri.z], t, u, v))
            offer(best, t, i, u, v);
    }
    return best;
}

RayHit closestHitBvh(const Ray& ray, const BvhHost& bvh, std::span<const glm::vec3> positions,
                     std::span<const glm::uvec3> triangles, uint64_t* nodesVisited) {
    RayHit best;
    if (bvh.nodes.empty()) return best;
    glm::vec3 invDir = 1.0f / ray.direction;
    std::vector<uint32_t> stack = {gpu::kBvhRootIndex};
    uint64_t visited = 0;
    while (!stack.empty()) {
        uint32_t nodeIndex = stack.back();
        stack.pop_back();
        ++visited;
        const gpu::BvhNode& node = bvh.nodes[nodeIndex];
        for (int side = 0; side < 2; ++side) {
            BvhChild c = bvhChild(node, side);
            if (c.isEmpty()) continue;
            // The slab test is inclusive: a box starting exactly at best.t may hold a tie with a lower id.
            if (!hitsBox(c.box, ray.origin, invDir, ray.tMin, std::min(ray.tMax, best.t))) continue;
            if (!c.isLeaf()) {
                stack.push_back(c.index);
                continue;
            }
            for (uint32_t slot = c.index; slot < c.index + c.count; ++slot) {
                uint32_t prim = bvh.primIndices[slot];
                const glm::uvec3& tri = triangles[prim];
                float t, u, v;
                if (intersectTriangle(ray, positions[tri.x], positions[tri.y], positions[tri.z], t, u, v))
                    offer(best, t, prim, u, v);
            }
        }
    }
    if (nodesVisited) *nodesVisited += visited;
    return best;
}

}  // namespace rt
