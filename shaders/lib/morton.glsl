// Morton codes as the seed defines them (Construction of the Z-Order Curve in 3D): 2^k lattice points per
// axis over the unit cube, k = 10 (30-bit codes) or k = 21 (63-bit codes), and the bit order
// m(p) = b_z,k b_y,k b_x,k ... b_z,1 b_y,1 b_x,1, so that bit 3k - 1 (the first bit read from the left) is
// z's top bit. Also the common-prefix function of Karras 2012 §4 on keys augmented by their index, which
// makes duplicate codes work (§4: "concatenate each key with its index").
// Both code widths travel as uint64_t here and in the buffers (see mortonLoadKey).
#ifndef RT_LIB_MORTON_GLSL
#define RT_LIB_MORTON_GLSL

// Specialization constant 2 (kBvhSpecMortonBits in shared/bvh_build.h): 30 or 63.
layout(constant_id = 2) const uint kMortonBits = 30;
const uint kMortonAxisBits = kMortonBits / 3u;

// Spreads the low 21 bits of v so that bit b lands on bit 3b (the "magic numbers" bit interleave).
uint64_t mortonSpread3(uint v) {
    uint64_t x = uint64_t(v & 0x1FFFFFu);
    x = (x | (x << 32)) & 0x1F00000000FFFFul;
    x = (x | (x << 16)) & 0x1F0000FF0000FFul;
    x = (x | (x << 8)) & 0x100F00F00F00F00Ful;
    x = (x | (x << 4)) & 0x10C30C30C30C30C3ul;
    x = (x | (x << 2)) & 0x1249249249249249ul;
    return x;
}

// The same for the low 10 bits in 32-bit arithmetic: for 30-bit codes, LLVM keeps this in vector registers
// on llvmpipe, where it scalarized the 64-bit chain lane by lane (docs/bvh.md, "32-bit Morton arithmetic").
uint mortonSpread3x10(uint v) {
    v &= 0x3FFu;
    v = (v | (v << 16)) & 0x030000FFu;
    v = (v | (v << 8)) & 0x0300F00Fu;
    v = (v | (v << 4)) & 0x030C30C3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
}

uint64_t mortonEncode(uvec3 q) {
    if (kMortonBits == 30u)
        return uint64_t(mortonSpread3x10(q.x) | (mortonSpread3x10(q.y) << 1) | (mortonSpread3x10(q.z) << 2));
    return mortonSpread3(q.x) | (mortonSpread3(q.y) << 1) | (mortonSpread3(q.z) << 2);
}

// The lattice cell of point c in the box [lo, hi] scaled to the unit cube: floor(t * 2^k) clamped to
// 2^k - 1, with t = (c - lo) / (hi - lo) and t = 0 on a flat axis. `precise` keeps the compiler from
// turning the division into a reciprocal multiply, so the CPU reference (engine/bvh/cpu_bvh) matches bit
// for bit.
// With `cube` (MortonLattice::Cube) every axis uses the box's longest extent: cubic cells.
uvec3 mortonLattice(vec3 c, vec3 lo, vec3 hi, bool cube) {
    const float cells = float(1u << kMortonAxisBits);
    precise vec3 extents = hi - lo;
    float longest = max(max(extents.x, extents.y), extents.z);
    uvec3 q;
    for (int a = 0; a < 3; ++a) {
        float extent = cube ? longest : extents[a];
        precise float t = extent > 0.0 ? (c[a] - lo[a]) / extent : 0.0;
        precise float s = t * cells;
        q[a] = uint(clamp(s, 0.0, cells - 1.0));
    }
    return q;
}

// Sorted-key access for either width (needs lib/common.glsl).
// 30-bit codes share a uint64_t with their triangle id (code in the low word, bvh/morton_codes.comp);
// 63-bit codes fill theirs and the ids sit in their own array.
uint64_t mortonLoadKey(uint64_t keys, uint i) {
    if (kMortonBits == 30u) return Uint64Array(keys).v[i] & 0xFFFFFFFFul;
    return Uint64Array(keys).v[i];
}

// The triangle id at sorted position i, and its code with it (one load for 30-bit keys).
uint mortonLoadKeyAndPrimId(uint64_t keys, uint64_t primIds, uint i, out uint64_t code) {
    uint64_t word = Uint64Array(keys).v[i];
    if (kMortonBits == 30u) {
        code = word & 0xFFFFFFFFul;
        return uint(word >> 32);
    }
    code = word;
    return UintArray(primIds).v[i];
}

uint clz32(uint x) { return uint(31 - findMSB(x)); }  // findMSB(0) = -1, so clz32(0) = 32
uint clz64(uint64_t x) {
    uint hi = uint(x >> 32);
    return hi != 0u ? clz32(hi) : 32u + clz32(uint(x));
}

// Karras 2012's delta(i, j): the length of the common prefix of the augmented keys (code_i, i) and
// (code_j, j), in [0, kMortonBits + 32]. Codes sit in the low kMortonBits bits of a uint64_t.
int mortonCommonPrefix(uint64_t ci, uint64_t cj, uint i, uint j) {
    uint64_t x = ci ^ cj;
    if (x != 0ul) return int(clz64(x)) - int(64u - kMortonBits);
    return int(kMortonBits + clz32(i ^ j));
}

// The seed's split level of the adjacent pair (i, i + 1): the first bit position h, read from the left and
// counted from 1, where their codes differ (1..3k); for equal codes, 3k + 1 + the first differing bit of
// the indices, which continues the tree below level 3k as a radix tree over positions.
uint mortonPairLevel(uint64_t ci, uint64_t cNext, uint i) {
    return uint(mortonCommonPrefix(ci, cNext, i, i + 1u)) + 1u;
}

#endif
