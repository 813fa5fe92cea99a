#version 460
// bvh/hierarchy (--bvh karras): Karras 2012, "Maximizing Parallelism in the Construction of BVHs, Octrees,
// and k-d Trees", §4 and Figure 4: one thread per inner node i in [0, n - 2] finds its key range
// [min(i, j), max(i, j)] by an exponential then a binary search on delta (the common prefix of the
// augmented keys, lib/morton.glsl, so duplicate codes get a balanced subtree over their positions), then
// its split position gamma by a second binary search. Node 0 is the root. Every search is O(log n) steps,
// so no invocation runs long loops (lavapipe caps each 8-lane group's total loop iterations).
// Contract: reads keys[n] (sorted); writes buildNodes[i] for i < n - 1 (left, right, split, first, last; the
// parent field of each inner child and of node 0), header.rootNode and rootSplit.
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "shared/bvh_node.h"
#include "lib/common.glsl"
#include "lib/morton.glsl"

layout(push_constant, scalar) uniform Push { BvhKarrasPush pc; };

int gN;
uint64_t gKeyI;
int gI;

// delta(i, j) of Karras 2012, -1 outside [0, n - 1].
int delta(int j) {
    if (j < 0 || j >= gN) return -1;
    return mortonCommonPrefix(gKeyI, mortonLoadKey(pc.keys, uint(j)), uint(gI), uint(j));
}

void main() {
    gN = int(pc.primCount);
    gI = int(linearInvocationIndex());
    if (gI >= gN - 1) return;
    int i = gI;
    gKeyI = mortonLoadKey(pc.keys, uint(i));

    // Direction of the range: towards the neighbour with the longer common prefix (never equal, since
    // augmented keys are distinct).
    int d = delta(i + 1) - delta(i - 1) >= 0 ? 1 : -1;
    int deltaMin = delta(i - d);
    int lengthMax = 2;
    while (delta(i + lengthMax * d) > deltaMin) lengthMax <<= 1;
    int length = 0;
    for (int t = lengthMax >> 1; t >= 1; t >>= 1) {
        if (delta(i + (length + t) * d) > deltaMin) length += t;
    }
    int j = i + length * d;

    // The split: the last position whose prefix with i is longer than the node's own prefix.
    int deltaNode = delta(j);
    int s = 0;
    int divisor = 2;
    int t = (length + divisor - 1) / divisor;
    while (true) {
        if (delta(i + (s + t) * d) > deltaNode) s += t;
        if (t == 1) break;
        divisor <<= 1;
        t = (length + divisor - 1) / divisor;
    }
    int gamma = i + s * d + min(d, 0);

    BvhBuildNodeArray nodes = BvhBuildNodeArray(pc.buildNodes);
    uint left, right;
    if (min(i, j) == gamma) {
        left = kBvhLeafFlag | uint(gamma);
    } else {
        left = uint(gamma);
        nodes.v[gamma].parent = uint(i);
    }
    if (max(i, j) == gamma + 1) {
        right = kBvhLeafFlag | uint(gamma + 1);
    } else {
        right = uint(gamma + 1);
        nodes.v[gamma + 1].parent = uint(i);
    }
    // Only this thread writes these fields of node i; its parent field belongs to its parent.
    nodes.v[i].left = left;
    nodes.v[i].right = right;
    nodes.v[i].split = uint(gamma);
    nodes.v[i].first = uint(min(i, j));
    nodes.v[i].last = uint(max(i, j));
    if (i == 0) {
        nodes.v[0].parent = kBvhInvalidIndex;
        BvhBuildHeaderRef header = BvhBuildHeaderRef(pc.header);
        header.h.rootNode = 0u;
        header.h.rootSplit = uint(gamma);
    }
}
