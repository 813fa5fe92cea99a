// Key access shared by prims/radix_histogram and prims/radix_scatter: keys are uint32 or, with the
// kKeyWords spec constant set to 2, uint64 (held as uvec2(low, high) so only 32-bit arithmetic is needed).
// Expects `pc` to be a RadixPush and kKeyWords to be declared.
#ifndef RT_LIB_PRIMS_RADIX_GLSL
#define RT_LIB_PRIMS_RADIX_GLSL

#include "lib/common.glsl"

// The input keys through a texel view instead (RadixSortOptions::keysFromTexels; set 0, binding 0, R32UI or
// RG32UI texels of keysIn). On lavapipe a buffer-reference load is a loop over the 8 lanes whose every pass
// stores its lane's word into the result vector on the stack and reloads the vector, a store the CPU
// cannot forward to the load, so the passes wait on each other; a texel fetch gathers the lanes' keys with
// independent, branch-free loads (docs/prims.md, "Keys through texel views").
layout(constant_id = 6) const bool kKeysFromTexels = false;
layout(set = 0, binding = 0) uniform usamplerBuffer radixKeysIn;

uvec2 loadKey(uint64_t address, uint index) {
    if (kKeyWords == 2u) return unpackUint2x32(Uint64Array(address).v[index]);
    return uvec2(UintArray(address).v[index], 0u);
}

// Key `index` of this pass's input, pc.keysIn.
uvec2 loadInputKey(uint index) {
    if (kKeysFromTexels) {
        uvec4 texel = texelFetch(radixKeysIn, int(index));
        return kKeyWords == 2u ? texel.xy : uvec2(texel.x, 0u);
    }
    return loadKey(pc.keysIn, index);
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
