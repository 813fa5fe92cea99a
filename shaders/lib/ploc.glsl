// What the PLOC kernels share (shaders/bvh/ploc_*.comp): the distance of two clusters, the total order on
// pairs that breaks its ties, and 64-bit stores.
#ifndef RT_LIB_PLOC_GLSL
#define RT_LIB_PLOC_GLSL

// Half the surface area of a box: enough to compare.
float plocHalfArea(vec3 lo, vec3 hi) {
    vec3 e = hi - lo;
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

// Is pair {i, j} before pair {i, k} in the order (area, b - a, a's parity, a) over pairs {a < b}? The
// globally smallest pair is then each of its clusters' choice, so every iteration merges at least one
// pair; and where many boxes are equal (all centre points at one point), (2a, 2a + 1) pairs up, so such
// runs halve each time.
bool plocPairBefore(float areaJ, uint i, uint j, float areaK, uint k) {
    if (areaJ != areaK) return areaJ < areaK;
    uint lowJ = min(i, j), lowK = min(i, k);
    uint gapJ = max(i, j) - lowJ, gapK = max(i, k) - lowK;
    if (gapJ != gapK) return gapJ < gapK;
    if ((lowJ & 1u) != (lowK & 1u)) return (lowJ & 1u) < (lowK & 1u);
    return lowJ < lowK;
}

// Stores go out as 64-bit words: llvmpipe runs every component of a buffer store as its own loop over the
// lanes, so a vec4 as two words is half the loops (a node's 16 floats would be 16).
layout(buffer_reference, std430, buffer_reference_align = 8) buffer PlocWords64 { uint64_t v[]; };

void plocStoreVec4(uint64_t base, uint vec4Index, vec4 v) {
    PlocWords64 words = PlocWords64(base);
    words.v[2u * vec4Index] = packUint2x32(floatBitsToUint(v.xy));
    words.v[2u * vec4Index + 1u] = packUint2x32(floatBitsToUint(v.zw));
}

// The node of merged clusters a (left) and b, whose texels are (a0, a1) and (b0, b1): its two child slots
// are the clusters as they stand, parents of inner children point at it. Returns the merged cluster's
// second texel's height field (1 + the larger child height).
uint plocWriteNode(uint node, vec4 a0, vec4 a1, vec4 b0, vec4 b1, uint64_t nodes, uint64_t parents) {
    uint wordA = floatBitsToUint(a1.w), wordB = floatBitsToUint(b1.w);
    uint countA = wordA & kBvhPlocCountMask, countB = wordB & kBvhPlocCountMask;
    plocStoreVec4(nodes, 4u * node, a0);
    plocStoreVec4(nodes, 4u * node + 1u, vec4(a1.xyz, uintBitsToFloat(countA)));
    plocStoreVec4(nodes, 4u * node + 2u, b0);
    plocStoreVec4(nodes, 4u * node + 3u, vec4(b1.xyz, uintBitsToFloat(countB)));
    if (countA == 0u) UintArray(parents).v[floatBitsToUint(a0.w)] = node;
    if (countB == 0u) UintArray(parents).v[floatBitsToUint(b0.w)] = node | kBvhParentRightBit;
    return 1u + max(wordA >> kBvhPlocHeightShift, wordB >> kBvhPlocHeightShift);
}

#endif
