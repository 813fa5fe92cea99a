#version 460
// bvh/hierarchy (--bvh split-list): the indirect dispatch size of split_unpack.comp and split_nodes.comp,
// max(markerCount, n) threads, known only on the GPU after the compaction. Group counts past
// maxGroupsX fold into x * y as CommandRecorder::dispatchGroups does; shaders undo it with
// linearGroupIndex().
// Contract: one invocation; reads markerCount; writes args = (x, y, 1).
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { BvhSplitArgsPush pc; };

void main() {
    if (linearInvocationIndex() != 0u) return;
    uint threads = max(UintArray(pc.markerCount).v[0], pc.primCount);
    uint groups = (threads + pc.groupSize - 1u) / pc.groupSize;
    uint x = min(groups, pc.maxGroupsX);
    uint y = x == 0u ? 1u : (groups + x - 1u) / x;
    UintArray args = UintArray(pc.args);
    args.v[0] = x;
    args.v[1] = y;
    args.v[2] = 1u;
}
