#version 460
// bvh/morton, step 2: the Morton code of each triangle's centre point on the 2^k lattice over the scene
// box scaled to the unit cube (lib/morton.glsl has the seed's bit order), and the identity permutation
// that the radix sort carries along as values.
// Contract: reads centroids[primCount] and header's scene box (after bvh/bounds); writes keys[i] (uint for
// 30-bit, uint64_t for 63-bit codes, spec constant 2) and primIds[i] = i.
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"
#include "lib/aabb.glsl"
#include "lib/morton.glsl"

layout(push_constant, scalar) uniform Push { BvhMortonPush pc; };

void main() {
    uint i = linearInvocationIndex();
    if (i >= pc.primCount) return;
    // 64-bit loads: llvmpipe loops over the lanes once per component of a global load (see bounds.comp).
    Uint64Array header = Uint64Array(pc.header);  // sceneMinKey at byte 0, sceneMaxKey at 16
    uvec4 minKey = uvec4(unpackUint2x32(header.v[0]), unpackUint2x32(header.v[1]));
    uvec4 maxKey = uvec4(unpackUint2x32(header.v[2]), unpackUint2x32(header.v[3]));
    vec3 lo = vec3FromOrderedKey(minKey.xyz);
    vec3 hi = vec3FromOrderedKey(maxKey.xyz);
    uvec2 xy = unpackUint2x32(Uint64Array(pc.centroids).v[2u * i]);
    vec3 c = vec3(uintBitsToFloat(xy), FloatArray(pc.centroids).v[4u * i + 2u]);
    uint64_t code = mortonEncode(mortonLattice(c, lo, hi));
    if (kMortonBits == 30u) {
        UintArray(pc.keys).v[i] = uint(code);
    } else {
        Uint64Array(pc.keys).v[i] = code;
    }
    UintArray(pc.primIds).v[i] = i;
}
