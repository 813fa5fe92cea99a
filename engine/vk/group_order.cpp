#include "engine/vk/group_order.h"

#include <numeric>
#include <stdexcept>

namespace rt {

uint32_t interleavedGroupStride(uint64_t groupCount) {
    if (groupCount > UINT32_MAX)
        throw std::invalid_argument("interleavedGroupStride: more than 2^32 work-groups");
    if (groupCount < 3) return 1;
    // 0.618... = 1 / golden ratio: the multiples of it modulo 1 are the most evenly spread sequence.
    auto stride = static_cast<uint64_t>(static_cast<double>(groupCount) * 0.6180339887498949);
    while (std::gcd(stride, groupCount) != 1) ++stride;  // terminates: groupCount - 1 is coprime
    return static_cast<uint32_t>(stride);
}

}  // namespace rt
