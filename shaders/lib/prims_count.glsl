// Element counts of the GPU primitives (shaders/shared/prims.h): a host count, or a uint32 read from a
// device address at execution time and clamped to the maximum that sized the dispatch and the scratch.
#ifndef RT_LIB_PRIMS_COUNT_GLSL
#define RT_LIB_PRIMS_COUNT_GLSL

#extension GL_EXT_control_flow_attributes : require

#include "lib/common.glsl"

uint primCount(uint64_t countAddress, uint hostCount, uint maxCount) {
    uint n = hostCount;
    if (countAddress != 0ul) n = min(UintArray(countAddress).v[0], maxCount);
    return n;
}

// ceil(n / d) without the overflow of (n + d - 1) / d near 2^32.
uint divCeil(uint n, uint d) { return n / d + (n % d != 0u ? 1u : 0u); }

// Length of level `level` of a reduce-then-scan whose level 0 has n elements: each level holds one entry
// per tile of the level below.
uint levelLength(uint n, uint level, uint tileSize) {
    for (uint l = 0u; l < level; ++l) n = divCeil(n, tileSize);
    return n;
}

#endif
