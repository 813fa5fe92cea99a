// Key access shared by prims/radix_histogram and prims/radix_scatter: keys are uint32 or, with the
// kKeyWords spec constant set to 2, uint64 (held as uvec2(low, high) so only 32-bit arithmetic is needed).
// Expects `pc` to be a RadixPush and kKeyWords to be declared.
#ifndef RT_LIB_PRIMS_RADIX_GLSL
#define RT_LIB_PRIMS_RADIX_GLSL

#include "lib/common.glsl"

uvec2 loadKey(uint64_t address, uint index) {
    if (kKeyWords == 2u) return unpackUint2x32(Uint64Array(address).v[index]);
    return uvec2(UintArray(address).v[index], 0u);
}

void storeKey(uint64_t address, uint index, uvec2 key) {
    if (kKeyWords == 2u) {
        Uint64Array(address).v[index] = packUint2x32(key);
    } else {
        UintArray(address).v[index] = key.x;
    }
}

// This pass's digit: pc.digitBits bits from bit pc.shift. With digits that are not 8 bits wide a digit may
// straddle the two words of a 64-bit key (bits 30-39 for 10-bit digits).
uint keyDigit(uvec2 key) {
    uint s = pc.shift & 31u;
    uint word = pc.shift >= 32u ? key.y : ((key.x >> s) | (s != 0u ? key.y << (32u - s) : 0u));
    if (pc.shift >= 32u) word >>= s;
    return word & ((1u << pc.digitBits) - 1u);
}

#endif
