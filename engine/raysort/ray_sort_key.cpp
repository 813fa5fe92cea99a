#include "engine/raysort/ray_sort_key.h"

#include <algorithm>
#include <cmath>

#include "shaders/shared/raysort.h"

namespace rt {
namespace {

uint32_t spread3(uint32_t v) {
    v &= 0x3FFu;
    v = (v | (v << 16)) & 0x030000FFu;
    v = (v | (v << 8)) & 0x0300F00Fu;
    v = (v | (v << 4)) & 0x030C30C3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
}

// The shader's cellOf: floor(t * cells) clamped to the grid, through a float clamp as GLSL's uint(clamp()).
uint32_t cellOf(float t, float cells) {
    const float s = t * cells;
    return static_cast<uint32_t>(std::clamp(s, 0.0f, cells - 1.0f));
}

}  // namespace

uint64_t raySortKey(const gpu::Ray& ray, const RaySortKeyParams& p) {
    const glm::vec3 o(ray.originTMin), d(ray.directionTMax);
    const auto originCells = static_cast<float>(1u << p.originBits);
    glm::uvec3 q;
    for (int a = 0; a < 3; ++a) {
        const float extent = p.sceneExtent[a];
        const float t = extent > 0.0f ? (o[a] - p.sceneMin[a]) / extent : 0.0f;
        q[a] = cellOf(t, originCells);
    }
    const glm::vec3 m = glm::abs(d);
    const bool xMajor = m.x >= m.y && m.x >= m.z, yMajor = !xMajor && m.y >= m.z;
    const uint32_t axis = xMajor ? 0u : (yMajor ? 1u : 2u);
    const float major = xMajor ? m.x : (yMajor ? m.y : m.z);
    const float along = xMajor ? d.x : (yMajor ? d.y : d.z);
    const float first = xMajor ? d.y : (yMajor ? d.z : d.x);
    const float second = xMajor ? d.z : (yMajor ? d.x : d.y);
    const uint32_t face = 2u * axis + (along < 0.0f ? 1u : 0u);
    const auto dirCells = static_cast<float>(1u << p.dirBits);
    const float su = first / major, sv = second / major;
    const float tu = su * 0.5f + 0.5f, tv = sv * 0.5f + 0.5f;
    const uint32_t u = cellOf(tu, dirCells), v = cellOf(tv, dirCells);
    const uint32_t dirBitCount = 3u + 2u * p.dirBits;
    if (p.keyKind == gpu::kRaySortKeyGl) {
        const uint32_t originCode = spread3(q.x) | (spread3(q.y) << 1) | (spread3(q.z) << 2);
        const uint32_t dirCode = (face << (2u * p.dirBits)) | (u << p.dirBits) | v;
        return (uint64_t{originCode} << dirBitCount) | dirCode;
    }
    uint64_t key = face;
    const uint32_t levels = std::max(p.originBits, p.dirBits);
    for (uint32_t level = 0; level < levels; ++level) {
        if (level < p.originBits) {
            const uint32_t bit = p.originBits - 1u - level;
            key = (key << 3) | (((q.z >> bit) & 1u) << 2) | (((q.y >> bit) & 1u) << 1) | ((q.x >> bit) & 1u);
        }
        if (level < p.dirBits) {
            const uint32_t bit = p.dirBits - 1u - level;
            key = (key << 2) | (((u >> bit) & 1u) << 1) | ((v >> bit) & 1u);
        }
    }
    return key;
}

}  // namespace rt
