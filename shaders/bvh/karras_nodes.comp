#version 460
// bvh/hierarchy/nodes for --bvh karras-top-down: Karras 2012 ("Maximizing Parallelism in the Construction
// of BVHs, Octrees, and k-d Trees", section 4 and figure 4) as published, one thread per inner node.
// Thread i owns the node whose range has one end at sorted position i: the direction d of the range's other
// end is the side whose neighbour shares the longer prefix with i; an exponential then a binary search find
// the other end j (the farthest position sharing more than δmin = δ(i, i - d) bits with i); a second binary
// search finds the split, the last position that shares more than δ(i, j) bits with i.
// δ is the prefix of the index-augmented keys (lib/morton.glsl: mortonCommonPrefix), -1 past either end, so
// duplicate codes get the radix tree over their positions and no two neighbours tie.
// The node is written under its split position, the id the split list uses too, and linked into its parent
// the same way (split_nodes.comp): of the two pairs just outside its range, the parent is the one that splits
// at the higher level. bvh/layout and bvh/boxes (atomic visit counters) then finish the tree exactly as
// for the split list, and the nodes come out byte for byte those of the split list and of --bvh karras.
// Each of the three loops runs at most 31 times per invocation (n <= 2^30): far under lavapipe's cap on
// the loop iterations of a lane group.
// Contract: reads keys[n] (n >= 2, sorted; by address, or as the texels of set 0); writes buildNodes[n - 1]
// and header.rootNode / rootSplit. Thread t < n - 1 makes the node whose range ends at t, thread t < n
// links leaf t.
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "shared/bvh_node.h"
#include "lib/common.glsl"
#include "lib/morton.glsl"

layout(push_constant, scalar) uniform Push { BvhKarrasNodesPush pc; };

// The sorted keys as RG32UI texels (CPU devices, LbvhBuilderTuning::hierarchyKeysFromTexels): llvmpipe
// gathers a texel fetch in one unrolled sequence, where a load by address loops over the lanes
// (docs/bvh.md, "Texel reads"), and the searches below load about 3 log2 n keys per thread.
layout(constant_id = 3) const bool kKeysFromTexels = false;
layout(set = 0, binding = 0) uniform usamplerBuffer sortedKeyTexels;

uint gN;

uint64_t loadKey(uint i) {
    if (!kKeysFromTexels) return mortonLoadKey(pc.keys, i);
    uint64_t word = packUint2x32(texelFetch(sortedKeyTexels, int(i)).xy);
    return kMortonBits == 30u ? word & 0xFFFFFFFFul : word;
}

// δ(i, j): common prefix of the augmented keys at i and j; -1 when j lies outside [0, n - 1].
int delta(uint i, uint64_t codeI, int64_t j) {
    if (j < 0l || j >= int64_t(gN)) return -1;
    return mortonCommonPrefix(codeI, loadKey(uint(j)), i, uint(j));
}

uint pairLevel(uint i) {
    return mortonPairLevel(loadKey(i), loadKey(i + 1u), i);
}

// The parent of the node over [a, b]: the enclosing pair with the higher level (a tree of n >= 2).
uint parentOf(uint a, uint b) {
    if (a == 0u && b == gN - 1u) return kBvhInvalidIndex;
    if (a == 0u) return b;
    if (b == gN - 1u) return a - 1u;
    return pairLevel(a - 1u) > pairLevel(b) ? a - 1u : b;
}

void main() {
    gN = pc.primCount;
    uint t = linearInvocationIndex();
    if (gN < 2u || t >= gN) return;
    BvhBuildNodeArray nodes = BvhBuildNodeArray(pc.buildNodes);

    if (t + 1u < gN) {
        const uint i = t;
        const uint64_t codeI = loadKey(i);
        const int64_t pos = int64_t(i);
        // The two neighbours never tie: equal codes fall back on the positions, whose prefixes differ.
        const int64_t d = delta(i, codeI, pos + 1l) > delta(i, codeI, pos - 1l) ? 1l : -1l;
        const int deltaMin = delta(i, codeI, pos - d);
        int64_t lengthBound = 2l;
        while (delta(i, codeI, pos + lengthBound * d) > deltaMin) lengthBound *= 2l;
        int64_t length = 0l;
        for (int64_t step = lengthBound / 2l; step >= 1l; step /= 2l) {
            if (delta(i, codeI, pos + (length + step) * d) > deltaMin) length += step;
        }
        const int64_t j = pos + length * d;
        const int deltaNode = delta(i, codeI, j);
        // The split: the farthest s from i, towards j, that still shares more than deltaNode bits with i;
        // steps ceil(length / 2), ceil(length / 4), ... down to 1.
        int64_t s = 0l;
        int64_t divisor = 2l;
        int64_t step;
        do {
            step = (length + divisor - 1l) / divisor;
            if (delta(i, codeI, pos + (s + step) * d) > deltaNode) s += step;
            divisor *= 2l;
        } while (step > 1l);
        const uint split = uint(pos + s * d + min(d, 0l));
        const uint a = uint(min(pos, j));
        const uint b = uint(max(pos, j));

        uint parent = parentOf(a, b);
        nodes.v[split].split = split;
        nodes.v[split].first = a;
        nodes.v[split].last = b;
        nodes.v[split].parent = parent;
        if (parent == kBvhInvalidIndex) {
            BvhBuildHeaderRef header = BvhBuildHeaderRef(pc.header);
            header.h.rootNode = split;
            header.h.rootSplit = split;
        } else if (parent == b) {
            nodes.v[b].left = split;
        } else {
            nodes.v[parent].right = split;
        }
    }

    // Leaf t: the left child of pair t or the right child of pair t - 1.
    uint parent = parentOf(t, t);
    if (parent == t) {
        nodes.v[t].left = kBvhLeafFlag | t;
    } else {
        nodes.v[parent].right = kBvhLeafFlag | t;
    }
}
