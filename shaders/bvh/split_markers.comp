#version 460
// bvh/hierarchy/markers (--bvh split-list), the seed's split list: "each thread i checks polygons i and
// i+1 ... let h be the left-most bit position where the two Morton codes differ; output split markers
// <i, h>, ..., <i, 3k>". There are at most 3k markers per thread, so the list is statically sized: thread
// i owns slots [3k i, 3k i + 3k), slot 3k i + (l - 1) standing for the marker <i, l>, and flags the ones
// it outputs. Stream compaction then keeps the flagged slots in (i, l) order. Pairs with equal codes
// output nothing: split_nodes.comp gives their positions a subtree of their own below level 3k.
// Contract: reads keys[n] (sorted); writes flags[3k (n - 1)] (1 = marker, 0 = empty slot).
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"
#include "lib/morton.glsl"

layout(push_constant, scalar) uniform Push { BvhSplitMarkersPush pc; };

void main() {
    uint i = linearInvocationIndex();
    if (pc.primCount < 2u || i >= pc.primCount - 1u) return;
    uint h = mortonPairLevel(mortonLoadKey(pc.keys, i), mortonLoadKey(pc.keys, i + 1u), i);
    UintArray flags = UintArray(pc.flags);
    uint first = i * kMortonBits;
    for (uint slot = 0u; slot < kMortonBits; ++slot) flags.v[first + slot] = slot + 1u >= h ? 1u : 0u;
}
