#version 460
// bvh/hierarchy/nodes (--bvh split-list): the seed's last steps on the markers sorted by level: "for each
// level h, ranges of indices in the resulting list; all primitives within a range are in the same node
// on that level", "remove singleton BVH nodes", "convert to a regular BVH with pointers".
// The markers of level h are the pairs i whose codes differ within the first h bits, ascending in i. The
// ranges between consecutive ones are the nodes of level h. A range that a level-h marker <i, h> with
// h = level(i) bounds is new at level h; every other range repeats one of level h - 1 (a singleton node)
// and is skipped. So each pair i splits exactly one node, found from its first marker's neighbours in
// the list: the node [a, b] of level h - 1 with children [a, i] and [i + 1, b] (Apetrei 2014 derives the
// same tree bottom-up). Inner nodes are named by the pair they split. Each node, leaf or inner, then
// finds its parent among the pairs just outside its range: the one with the higher level, i.e. the
// smaller enclosing node, a - 1 (it is that node's right child) or b (its left child). Both are local
// look-ups, so every thread does O(1) work.
// Equal codes (pairs with level > 3k) have no markers; their run [s, e] gets the radix tree over the
// positions, the same as Karras 2012's index tie-break (lib/morton.glsl: mortonPairLevel): pair t, with
// T trailing one bits, spans [max(s, t + 1 - 2^T), min(e, t + 2^T)]. The run ends come from a binary
// search in the sorted codes.
// Thread t handles marker t (t < markerCount), the pair t if its codes are equal, and leaf t (t < n).
// Contract: reads keys[n], levels/pairs[markerCount] sorted by level; writes buildNodes[n - 1] (id = the
// split position), header.rootNode / rootSplit. Dispatched indirectly (split_args.comp).
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "shared/bvh_node.h"
#include "lib/common.glsl"
#include "lib/morton.glsl"

layout(push_constant, scalar) uniform Push { BvhSplitNodesPush pc; };

uint gN;

uint pairLevel(uint i) {
    return mortonPairLevel(mortonLoadKey(pc.keys, i), mortonLoadKey(pc.keys, i + 1u), i);
}

// The parent of the node over [a, b]: the enclosing pair with the higher level (a tree of n >= 2).
uint parentOf(uint a, uint b) {
    if (a == 0u && b == gN - 1u) return kBvhInvalidIndex;
    if (a == 0u) return b;
    if (b == gN - 1u) return a - 1u;
    return pairLevel(a - 1u) > pairLevel(b) ? a - 1u : b;
}

// Inner node i over [a, b]: record it and link it into its parent.
void emitInner(uint i, uint a, uint b) {
    BvhBuildNodeArray nodes = BvhBuildNodeArray(pc.buildNodes);
    uint parent = parentOf(a, b);
    nodes.v[i].split = i;
    nodes.v[i].first = a;
    nodes.v[i].last = b;
    nodes.v[i].parent = parent;
    if (parent == kBvhInvalidIndex) {
        BvhBuildHeaderRef header = BvhBuildHeaderRef(pc.header);
        header.h.rootNode = i;
        header.h.rootSplit = i;
    } else if (parent == b) {
        nodes.v[b].left = i;
    } else {
        nodes.v[parent].right = i;
    }
}

// First position in [lo, hi] whose key is >= key (hi + 1 if none).
uint lowerBound(uint64_t key, uint lo, uint hi) {
    uint count = hi + 1u - lo;
    while (count > 0u) {
        uint half_ = count / 2u;
        if (mortonLoadKey(pc.keys, lo + half_) < key) {
            lo += half_ + 1u;
            count -= half_ + 1u;
        } else {
            count = half_;
        }
    }
    return lo;
}

// First position in [lo, hi] whose key is > key (hi + 1 if none).
uint upperBound(uint64_t key, uint lo, uint hi) {
    uint count = hi + 1u - lo;
    while (count > 0u) {
        uint half_ = count / 2u;
        if (mortonLoadKey(pc.keys, lo + half_) <= key) {
            lo += half_ + 1u;
            count -= half_ + 1u;
        } else {
            count = half_;
        }
    }
    return lo;
}

void main() {
    gN = pc.primCount;
    uint t = linearInvocationIndex();
    if (gN < 2u) return;
    uint markerCount = UintArray(pc.markerCount).v[0];

    // A marker <i, h> with h = level(i): the first marker of pair i, which splits one new node.
    if (t < markerCount) {
        UintArray levels = UintArray(pc.levels);
        UintArray pairs = UintArray(pc.pairs);
        uint h = levels.v[t];
        uint i = pairs.v[t];
        if (h == pairLevel(i)) {
            uint a = t > 0u && levels.v[t - 1u] == h ? pairs.v[t - 1u] + 1u : 0u;
            uint b = t + 1u < markerCount && levels.v[t + 1u] == h ? pairs.v[t + 1u] : gN - 1u;
            emitInner(i, a, b);
        }
    }

    // A pair of equal codes: its node in the positional radix tree of the run.
    if (t + 1u < gN) {
        uint64_t key = mortonLoadKey(pc.keys, t);
        if (mortonLoadKey(pc.keys, t + 1u) == key) {
            uint s = lowerBound(key, 0u, t);
            uint e = upperBound(key, t + 1u, gN - 1u) - 1u;
            uint span = 1u << uint(findMSB(t ^ (t + 1u)));  // 2^T for T trailing ones of t
            uint a = t + 1u >= s + span ? t + 1u - span : s;
            uint b = min(e, t + span);
            emitInner(t, a, b);
        }
    }

    // Leaf t: the left child of pair t or the right child of pair t - 1.
    if (t < gN) {
        uint parent = parentOf(t, t);
        BvhBuildNodeArray nodes = BvhBuildNodeArray(pc.buildNodes);
        if (parent == t) {
            nodes.v[t].left = kBvhLeafFlag | t;
        } else {
            nodes.v[parent].right = kBvhLeafFlag | t;
        }
    }
}
