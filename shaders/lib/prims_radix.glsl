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

// This pass's digit: pc.digitBits bits from bit pc.shift. Shifts are multiples of kRadixBits, so a digit
// never straddles the two words of a 64-bit key.
uint keyDigit(uvec2 key) {
    uint word = pc.shift >= 32u ? key.y : key.x;
    return (word >> (pc.shift & 31u)) & ((1u << pc.digitBits) - 1u);
}

#endif
