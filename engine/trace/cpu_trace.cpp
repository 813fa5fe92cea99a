#include "engine/trace/cpu_trace.h"

#include <cmath>
#include <cstring>
#include <utility>

#include "shaders/shared/trace.h"

// Every expression below mirrors shaders/lib/intersect.glsl, whose variables are `precise` (no fused
// multiply-add). Host builds for x86-64 without -mfma never contract; a build that enables FMA must also
// pass -ffp-contract=off for this file to stay bit-identical with the GPU.
namespace rt::trace {

ShearedRay shearRay(const gpu::Ray& ray) {
    ShearedRay r;
    r.origin = glm::vec3(ray.originTMin);
    r.tMin = ray.originTMin.w;
    glm::vec3 dir(ray.directionTMax);
    glm::vec3 a = glm::abs(dir);
    uint32_t kz = a.x >= a.y ? (a.x >= a.z ? 0u : 2u) : (a.y >= a.z ? 1u : 2u);
    uint32_t kx = kz == 2u ? 0u : kz + 1u;
    uint32_t ky = kx == 2u ? 0u : kx + 1u;
    if (dir[kz] < 0.0f) std::swap(kx, ky);
    r.axes = {kx, ky, kz};
    float invDz = 1.0f / dir[kz];
    r.shear = {dir[kx] * invDz, dir[ky] * invDz, invDz};
    return r;
}

bool intersectTriangle(const ShearedRay& r, const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2,
                       float tMax, float& t, glm::vec2& barycentrics) {
    const uint32_t kx = r.axes.x, ky = r.axes.y, kz = r.axes.z;
    const glm::vec3 a = v0 - r.origin, b = v1 - r.origin, c = v2 - r.origin;
    const float ax = a[kx] - r.shear.x * a[kz];
    const float ay = a[ky] - r.shear.y * a[kz];
    const float bx = b[kx] - r.shear.x * b[kz];
    const float by = b[ky] - r.shear.y * b[kz];
    const float cx = c[kx] - r.shear.x * c[kz];
    const float cy = c[ky] - r.shear.y * c[kz];
    const float u = cx * by - cy * bx;
    const float v = ax * cy - ay * cx;
    const float w = bx * ay - by * ax;
    t = 0.0f;
    barycentrics = glm::vec2(0.0f);
    if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return false;
    const float det = u + v + w;
    if (det == 0.0f) return false;
    const float az = r.shear.z * a[kz];
    const float bz = r.shear.z * b[kz];
    const float cz = r.shear.z * c[kz];
    const float T = u * az + v * bz + w * cz;
    const float invDet = 1.0f / det;
    t = T * invDet;
    barycentrics = glm::vec2(v * invDet, w * invDet);
    return t > r.tMin && t < tMax;
}

namespace {
bool alphaAccepts(const AlphaMask* alpha, uint32_t triangle, glm::vec2 bary) {
    if (!alpha || alpha->triangleFlags.empty()) return true;
    if ((alpha->triangleFlags[triangle] & gpu::kTraceTriangleAlphaMasked) == 0) return true;
    return alpha->accepts ? alpha->accepts(triangle, bary) : true;
}
}  // namespace

gpu::Hit bruteForceClosest(const TriangleMesh& mesh, const gpu::Ray& ray, const AlphaMask* alpha) {
    ShearedRay r = shearRay(ray);
    gpu::Hit best{ray.directionTMax.w, gpu::kHitMiss, glm::vec2(0.0f)};
    for (uint32_t i = 0; i < mesh.triangles.size(); ++i) {
        const glm::uvec3& tri = mesh.triangles[i];
        float t;
        glm::vec2 bary;
        if (intersectTriangle(r, mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z], best.t,
                              t, bary) &&
            alphaAccepts(alpha, i, bary))
            best = {t, i, bary};
    }
    return best;
}

uint32_t bruteForceAny(const TriangleMesh& mesh, const gpu::Ray& ray, const AlphaMask* alpha) {
    ShearedRay r = shearRay(ray);
    for (uint32_t i = 0; i < mesh.triangles.size(); ++i) {
        const glm::uvec3& tri = mesh.triangles[i];
        float t;
        glm::vec2 bary;
        if (intersectTriangle(r, mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z],
                              ray.directionTMax.w, t, bary) &&
            alphaAccepts(alpha, i, bary))
            return i;
    }
    return gpu::kHitMiss;
}

glm::vec3 hitPosition(const TriangleMesh& mesh, const gpu::Hit& hit) {
    const glm::uvec3& tri = mesh.triangles[hit.triangle];
    float b1 = hit.barycentrics.x, b2 = hit.barycentrics.y;
    return (1.0f - b1 - b2) * mesh.positions[tri.x] + b1 * mesh.positions[tri.y] + b2 * mesh.positions[tri.z];
}

glm::vec3 geometricNormal(const TriangleMesh& mesh, uint32_t triangle) {
    const glm::uvec3& tri = mesh.triangles[triangle];
    glm::vec3 n = glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x],
                             mesh.positions[tri.z] - mesh.positions[tri.x]);
    float len = glm::length(n);
    return len > 0.0f ? n / len : glm::vec3(0.0f);
}

glm::vec3 offsetRayOrigin(const glm::vec3& p, const glm::vec3& n) {
    constexpr float kOrigin = 1.0f / 32.0f;
    constexpr float kFloatScale = 1.0f / 65536.0f;
    constexpr float kIntScale = 256.0f;
    glm::vec3 out;
    for (int i = 0; i < 3; ++i) {
        int32_t ofi = static_cast<int32_t>(kIntScale * n[i]);
        int32_t bits;
        std::memcpy(&bits, &p[i], 4);
        bits += p[i] < 0.0f ? -ofi : ofi;
        float moved;
        std::memcpy(&moved, &bits, 4);
        out[i] = std::fabs(p[i]) < kOrigin ? p[i] + kFloatScale * n[i] : moved;
    }
    return out;
}

}  // namespace rt::trace
