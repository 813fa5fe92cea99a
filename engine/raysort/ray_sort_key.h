#pragma once
// The ray sorter's coherence keys on the host, operation for operation as shaders/raysort/ray_hash.comp
// computes them (the bit layouts are in shaders/shared/raysort.h): the tests' reference and the bench's
// measure of how scrambled a queue is. No Vulkan.
#include <cstdint>
#include <glm/glm.hpp>

#include "shaders/shared/ray.h"

namespace rt {

struct RaySortKeyParams {
    glm::vec3 sceneMin{0.0f};
    glm::vec3 sceneExtent{0.0f};  // max - min per axis, 0 on a flat axis
    uint32_t originBits = 0;      // per axis, <= gpu::kRaySortMaxOriginBits
    uint32_t dirBits = 0;         // per cube-face coordinate, <= gpu::kRaySortMaxDirBits
    uint32_t keyKind = 0;         // gpu::kRaySortKeyGl or gpu::kRaySortKeyMorton
};

// Bits of a key: 3 originBits + 3 (the cube face) + 2 dirBits.
inline uint32_t raySortKeyBits(uint32_t originBits, uint32_t dirBits) {
    return 3 * originBits + 3 + 2 * dirBits;
}

uint64_t raySortKey(const gpu::Ray& ray, const RaySortKeyParams& params);

}  // namespace rt
