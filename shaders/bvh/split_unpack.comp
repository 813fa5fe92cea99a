#version 460
// bvh/hierarchy/unpack (--bvh split-list): turns the compacted slot numbers of split_markers.comp back
// into markers <i, h> as two arrays: levels[p] = h, the key of the stable sort by level that follows, and
// pairs[p] = i, its value. The compaction kept (i, h) order, so after the stable sort each level's markers
// are in ascending i: the seed's "for each level h, ranges of indices in the resulting list".
// Contract: reads markerCount and slots[markerCount]; writes levels/pairs[markerCount]. Dispatched
// indirectly with at least markerCount threads (split_args.comp).
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"
#include "lib/morton.glsl"

layout(push_constant, scalar) uniform Push { BvhSplitUnpackPush pc; };

void main() {
    uint p = linearInvocationIndex();
    if (p >= UintArray(pc.markerCount).v[0]) return;
    uint slot = UintArray(pc.slots).v[p];
    UintArray(pc.levels).v[p] = slot % kMortonBits + 1u;
    UintArray(pc.pairs).v[p] = slot / kMortonBits;
}
