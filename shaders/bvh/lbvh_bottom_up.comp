#version 460
// bvh/hierarchy (--bvh karras), pass 2 of 2: Apetrei 2014, "Fast and Simple Agglomerative LBVH
// Construction": the binary radix tree of Karras 2012 over the sorted, index-augmented codes, built
// bottom-up in one pass straight into the traversal layout of shared/bvh_node.h, with its boxes, parent
// links (when asked for) and height (what the split list needs bvh/layout and bvh/boxes for).
// One thread per leaf k walks towards the root. A node covering sorted positions [l, r] is the left child of
// the node that splits at r when delta(r, r + 1) > delta(l - 1, l), else the right child of the node that
// splits at l - 1 (delta = common prefix of the augmented keys, lib/morton.glsl; -1 past either end; the
// two are never equal). Node ids are split positions, so the parent's id is known at once. The thread
// writes its child slot in the parent, then swaps into the parent's 64-bit visit word the far end of its
// range, the delta there and its height: the first child to arrive gets 0 back and stops; the second gets
// its sibling's far end, delta and height in the same atomic, reads the sibling's slot for its box, so it
// knows the parent's box and range, and goes on. No thread waits for another (work-groups make no
// forward-progress promise). The root's height, the traversal stack bound, comes for free.
// By address, one 64-bit exchange instead of a separate bound store, a 32-bit exchange and a bound load: on
// llvmpipe each is a loop over the lanes, and the bound array's lines were cold (spheres-1M bvh/hierarchy,
// docs/bvh.md). Through a storage texel view (kVisitsAsTexels, CPU devices) the split form wins: an image
// atomic is a cheaper lane loop, and the far end's imageLoad is a gather.
// Loads and stores go through 64-bit words where two 32-bit fields sit side by side: llvmpipe executes
// every component of a global access as its own loop over the lanes, so this halves those loops.
// Contract: reads keys[n] (sorted), the geometry texels, for 63-bit codes primIds, header.rootSplit
// (lbvh_root.comp); visitWords[n - 1] zeroed by the caller (scratch; 32-bit words [0, n - 1) and room
// for 3 (n - 1) with kVisitsAsTexels); writes every child slot of
// nodes[n - 1], for 30-bit codes primIds[n] (from the keys), with spec constant 6 parents[1 .. n - 2]
// (bvh_node.h ids; the root's is lbvh_root's), header.treeHeight, and with spec constant 4 keep[n - 1]
// and ranges[n - 1] for bvh/collapse. Runs only for n >= 2. Set 1 bindings 0 and 1 are the node array
// pc.nodes points at (see kSlotsThroughBinding and kSlotsPerBinding).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_EXT_shader_atomic_int64 : require
#include "shared/bvh_build.h"
#include "shared/bvh_node.h"
#include "lib/common.glsl"
#include "lib/morton.glsl"
#define RT_GEOMETRY_BOX_PAIRS_ID 7  // specialization constant 7: GpuSceneGeometry::boxPairs
#include "lib/geometry_texels.glsl"

layout(push_constant, scalar) uniform Push { BvhBottomUpPush pc; };

// Specialization constant 3: memoryBarrierBuffer() inside the divergent loop orders each slot and bound
// write before the visit word that publishes it, as GPUs with incoherent caches need. llvmpipe gets false:
// it lowers any memory barrier to a work-group control barrier, which in divergent control flow silently
// drops the lanes that reach it (issue 5, see lbvh_boxes.comp), and it needs none: its atomics are
// sequentially consistent on the host CPU, whose stores are not reordered with them.
layout(constant_id = 3) const bool kDivergentBarriers = true;
// Specialization constant 4: --max-leaf-size > 1, also write keep[] and ranges[] for bvh/collapse.
layout(constant_id = 4) const bool kCollapse = false;
// Specialization constant 5: the child slots go through the storage-buffer binding below, which covers the
// whole node array, rather than through pc.nodes. llvmpipe makes every buffer-reference access one loop
// over the lanes per component, but a descriptor-bound storage-buffer access one loop for all its
// components: a slot's 32 bytes are one u64vec4 instead of four 64-bit words, and spheres-1M bvh/hierarchy
// went from 46 to 37 ms (docs/bvh.md, "Slot bindings"). False when the node array is larger than two of the
// device's maxStorageBufferRange (lavapipe: 128 MiB each, about 4M triangles in all); the bindings then
// cover a prefix, unused.
layout(constant_id = 5) const bool kSlotsThroughBinding = true;
// Specialization constant 6: write parents[] (BuildOptions::parentLinks, or --max-leaf-size > 1 for
// bvh/collapse). Their store was about 8 % of spheres-1M's bvh/hierarchy, and nothing else reads them.
layout(constant_id = 6) const bool kParentLinks = true;

// At most kMortonBits + 32 inner nodes on any root-to-leaf path (the common prefix of the augmented keys
// grows by at least 1 per level); 128 bounds the loop without depending on it.
const uint kMaxSteps = 128u;

// The nodes as 64-bit words: child slot (node, side) is words 8 node + 4 side + (0: min.xy, 1: min.z and
// index, 2: max.xy, 3: max.z and count); Words32 views the same memory as 32-bit words.
layout(buffer_reference, std430, buffer_reference_align = 8) coherent buffer Words64 { uint64_t v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) coherent buffer Words32 { uint v[]; };

// The same nodes as child slots of 32 bytes: slot 2 node + side. Specialization constant 8: with a
// value s > 0 binding 0 holds slots [0, s) and binding 1 the rest, for node arrays above
// maxStorageBufferRange (lavapipe's 128 MiB, 2M triangles) but within two of it (spheres-4M). A slot
// access then runs both bindings' loops over the lanes, each for its own lanes: still fewer loops than
// the device address's one per component.
layout(constant_id = 8) const uint kSlotsPerBinding = 0;
layout(set = 1, binding = 0, std430) coherent buffer NodeSlots { u64vec4 slot[]; } nodeSlots;
layout(set = 1, binding = 1, std430) coherent buffer NodeSlotsHigh { u64vec4 slot[]; } nodeSlotsHigh;
// The sorted keys as RG32UI texels (kKeysFromTexels) and the build header, both of LbvhBottomUpPass::
// makeSlotSet. On lavapipe every buffer-reference load is a loop over the 8 lanes whose passes wait on each
// other (each stores its lane into the result vector on the stack, then reloads the vector, which the CPU
// cannot forward); a texel fetch gathers with independent loads, and a uniform buffer read at a constant
// offset is one scalar load. spheres-1M bvh/hierarchy x0.90-0.93 (docs/bvh.md, "Texel reads").
layout(constant_id = 9) const bool kKeysFromTexels = false;
layout(set = 1, binding = 2) uniform usamplerBuffer sortedKeyTexels;
layout(set = 1, binding = 3, std140) uniform HeaderBinding { BvhBuildHeader header; } headerBinding;
// The node array as RGBA32UI texels, two per child slot (lo.xyz, ref; hi.xyz, count), for the climb's read
// of the sibling's slot (kSiblingsFromTexels): an imageLoad is a gather on lavapipe, a storage-buffer load a
// loop over the lanes with a stalled reload per lane. bvh/hierarchy x0.88.
layout(constant_id = 10) const bool kSiblingsFromTexels = false;
// Rows of leaves per subgroup, 1 or 2 (LbvhBottomUpPass): with 2 each lane climbs from two leaves in turn.
layout(constant_id = 11) const uint kRowsPerSubgroup = 1;
layout(set = 1, binding = 4, rgba32ui) coherent readonly uniform uimageBuffer nodeSlotTexels;
// Specialization constant 12: the visit exchange through an R32UI storage texel view of the visit words
// (binding 5) instead of the 64-bit atomic by address. Words [0, n - 1) are the nodes' exchanged words,
// (delta at the far end + 1) | (height + 1) << 8, zeroed by the caller; words n - 1 + 2 node + side hold
// the far end of child `side` (0 left, 1 right), stored before the exchange that publishes it. On
// lavapipe an atomic with a result is a loop over the lanes either way, but the image atomic's loop
// costs less than the buffer reference's: with the far end's extra store and imageLoad (a gather),
// spheres-1M bvh/hierarchy x0.84-0.85 (docs/bvh.md, "The visit exchange").
layout(constant_id = 12) const bool kVisitsAsTexels = false;
layout(set = 1, binding = 5, r32ui) coherent uniform uimageBuffer visitTexels;

uint64_t loadSortedKey(uint i) {
    if (!kKeysFromTexels) return mortonLoadKey(pc.keys, i);
    uint64_t word = packUint2x32(texelFetch(sortedKeyTexels, int(i)).xy);
    return kMortonBits == 30u ? word & 0xFFFFFFFFul : word;
}

uint loadSortedKeyAndPrimId(uint i, out uint64_t code) {
    if (!kKeysFromTexels) return mortonLoadKeyAndPrimId(pc.keys, pc.primIds, i, code);
    uvec2 word = texelFetch(sortedKeyTexels, int(i)).xy;
    if (kMortonBits == 30u) {
        code = uint64_t(word.x);
        return word.y;
    }
    code = packUint2x32(word);
    return UintArray(pc.primIds).v[i];
}

u64vec4 loadSlot(uint s) {
    if (kSlotsPerBinding == 0u) return nodeSlots.slot[s];
    u64vec4 v;
    if (s < kSlotsPerBinding) {
        v = nodeSlots.slot[s];
    } else {
        v = nodeSlotsHigh.slot[s - kSlotsPerBinding];
    }
    return v;
}

void storeSlot(uint s, u64vec4 v) {
    if (kSlotsPerBinding == 0u) {
        nodeSlots.slot[s] = v;
    } else if (s < kSlotsPerBinding) {
        nodeSlots.slot[s] = v;
    } else {
        nodeSlotsHigh.slot[s - kSlotsPerBinding] = v;
    }
}

uint64_t pack2(float a, float b) { return packUint2x32(uvec2(floatBitsToUint(a), floatBitsToUint(b))); }
uint64_t pack2(float a, uint b) { return packUint2x32(uvec2(floatBitsToUint(a), b)); }

// A child slot's box, stored as (lo.xy, lo.z + index, hi.xy, hi.z + count) from 64-bit word w0.
void loadBox(uint64_t base, uint w0, out vec3 lo, out vec3 hi) {
    if (kSiblingsFromTexels) {
        int texel = int(w0 >> 1);  // two texels per 4-word slot
        lo = uintBitsToFloat(imageLoad(nodeSlotTexels, texel).xyz);
        hi = uintBitsToFloat(imageLoad(nodeSlotTexels, texel + 1).xyz);
        return;
    }
    if (kSlotsThroughBinding) {
        u64vec4 s = loadSlot(w0 >> 2);
        lo = vec3(uintBitsToFloat(unpackUint2x32(s.x)), uintBitsToFloat(unpackUint2x32(s.y).x));
        hi = vec3(uintBitsToFloat(unpackUint2x32(s.z)), uintBitsToFloat(unpackUint2x32(s.w).x));
        return;
    }
    Words64 w64 = Words64(base);
    Words32 w32 = Words32(base);
    uvec2 a = unpackUint2x32(w64.v[w0]);
    uvec2 b = unpackUint2x32(w64.v[w0 + 2u]);
    lo = vec3(uintBitsToFloat(a), uintBitsToFloat(w32.v[2u * w0 + 2u]));
    hi = vec3(uintBitsToFloat(b), uintBitsToFloat(w32.v[2u * w0 + 6u]));
}

int delta(uint64_t ci, uint64_t cj, uint i, uint j) { return mortonCommonPrefix(ci, cj, i, j); }

// Child slot (node, side) := (box, ref, count).
void writeChildSlot(Words64 slots, uint node, bool left, vec3 lo, vec3 hi, uint ref, uint count) {
    u64vec4 slot = u64vec4(pack2(lo.x, lo.y), pack2(lo.z, ref), pack2(hi.x, hi.y), pack2(hi.z, count));
    if (kSlotsThroughBinding) {
        storeSlot(2u * node + (left ? 0u : 1u), slot);
        return;
    }
    uint w = 8u * node + (left ? 0u : 4u);
    slots.v[w] = slot.x;
    slots.v[w + 1u] = slot.y;
    slots.v[w + 2u] = slot.z;
    slots.v[w + 3u] = slot.w;
}

// A lane's state after the leaf step and the in-subgroup rounds: the node it holds, and whether it climbs
// on from there.
struct Climber {
    vec3 lo, hi;
    uint l, r;        // the node's leaf range
    uint ref, count;  // its slot's index and count fields
    uint height;
    int deltaLeft, deltaRight;
    bool climb;  // the climb must take the node on to its parent
    bool root;   // the node is the root
};

// The leaf step and the in-subgroup rounds for leaf k, one of a row of gl_SubgroupSize consecutive leaves
// held by the subgroup's lanes in order. Uniform control flow: every lane calls it, valid or not (the rounds
// shuffle); lanes past n hold a copy of leaf n - 1 and no node.
Climber leafPhase(uint k, bool valid, uint n, uint rootSplit, Words64 slots, Words32 parents) {
    uint lane = gl_SubgroupInvocationID;
    // The leaf: its box and the deltas just outside its range [k, k].
    uint64_t code;
    uint prim = loadSortedKeyAndPrimId(k, code);
    // The triangle's vertex indices now, its vertices below: the gather then overlaps the neighbour loads
    // and deltas (spheres-1M bvh/hierarchy x0.98-0.99, both kernels in one process).
    uvec3 triangle = geometryTriangle(prim);
    if (kMortonBits == 30u && valid) UintArray(pc.primIds).v[k] = prim;  // the leaf order, for traversal
    // The neighbours' codes from the neighbouring lanes; only the subgroup's end lanes load theirs.
    uint64_t codeLeft = packUint2x32(subgroupShuffle(unpackUint2x32(code), max(lane, 1u) - 1u));
    uint64_t codeRight = packUint2x32(subgroupShuffle(unpackUint2x32(code), min(lane + 1u, gl_SubgroupSize - 1u)));
    if (lane == 0u) codeLeft = loadSortedKey(max(k, 1u) - 1u);
    if (lane + 1u == gl_SubgroupSize || k + 1u >= n) codeRight = loadSortedKey(min(k + 1u, n - 1u));
    int deltaLeft = k > 0u ? delta(codeLeft, code, k - 1u, k) : -1;
    int deltaRight = k + 1u < n ? delta(code, codeRight, k, k + 1u) : -1;
    vec3 lo, hi;
    geometryTriangleBoxOf(triangle, lo, hi);
    uint l = k, r = k;
    uint ref = k;     // the slot's index field: sorted position of a leaf, node id of an inner node
    uint count = 1u;  // the slot's count field: 1 for a leaf, 0 for an inner node
    uint height = 0u;
    bool root = false;

    // Leaf pairs. When leaves k and k + 1 are the two children of node k (about 2 in 3 leaves of an LBVH)
    // and sit in one subgroup, the left one completes node k from its neighbour's registers: no visit
    // word, no sibling bound, no reread of the sibling's slot. Shuffles are vector permutes on llvmpipe,
    // where the atomic and the reads it saves are loops over the lanes. Lanes past n hold a copy of leaf
    // n - 1 and no node (valid is false); their values are only read where k + 1 < n.
    bool leftChild = deltaRight > deltaLeft;
    bool nextLeft = subgroupShuffle(leftChild ? 1u : 0u, min(lane + 1u, gl_SubgroupSize - 1u)) != 0u;
    bool previousLeft = subgroupShuffle(leftChild ? 1u : 0u, max(lane, 1u) - 1u) != 0u;
    int nextDeltaRight = subgroupShuffle(deltaRight, min(lane + 1u, gl_SubgroupSize - 1u));
    vec3 nextLo = subgroupShuffle(lo, min(lane + 1u, gl_SubgroupSize - 1u));
    vec3 nextHi = subgroupShuffle(hi, min(lane + 1u, gl_SubgroupSize - 1u));
    bool pairLeft = valid && leftChild && !nextLeft && lane + 1u < gl_SubgroupSize && k + 1u < n;
    bool pairRight = valid && !leftChild && previousLeft && lane > 0u;
    if (pairLeft || pairRight) {
        uint node = bvhCanonicalId(pairLeft ? k : k - 1u, rootSplit);
        writeChildSlot(slots, node, pairLeft, lo, hi, k, 1u);
        if (pairLeft) {
            lo = min(lo, nextLo);
            hi = max(hi, nextHi);
            r = k + 1u;
            deltaRight = nextDeltaRight;
            height = 1u;
            ref = node;
            count = 0u;
            if (kCollapse) {
                UintArray(pc.keep).v[node] = node == 0u || 2u > pc.maxLeafSize ? 1u : 0u;
                Words64(pc.ranges).v[node] = packUint2x32(uvec2(l, r));
            }
            root = node == 0u;
        }
    }
    // Pairs of the nodes just formed. A head (a lane holding a node: a leaf, or the left leaf of a pair)
    // that is a left child, and the next head when that one is a right child, are the two children of one
    // node, so they complete it as the pairs did: each writes its own slot, the left one takes over. The
    // next head is 1 or 2 lanes on (the size of this node), so both are shuffled in and one kept: shuffles
    // whose source lane is known when llvmpipe compiles are vector permutes, a data-dependent source is a
    // loop over the lanes. With uniform random codes this round completes another 1 inner node in 6 (the
    // pairs 1 in 3); spheres-1M bvh/hierarchy x0.90-0.96 (both kernels in one process, builds interleaved).
    // A third round (sources 1-4 lanes on, another 1 in 13) cost more than it saved: x1.06-1.12.
    bool head = valid && !pairRight && !root;
    {
        uint size = r - l + 1u;  // 1 or 2
        bool isLeft = deltaRight > deltaLeft;
        uint info = (head && !isLeft ? 1u : 0u) | (height << 1);  // (a right-child head, its height)
        uint nextInfo = 0u, nextR = 0u;
        int nextDeltaRightOfNext = 0;
        vec3 nextHeadLo = vec3(0.0), nextHeadHi = vec3(0.0);
        [[unroll]] for (uint d = 1u; d <= 2u; ++d) {
            uint source = min(lane + d, gl_SubgroupSize - 1u);
            uint sourceInfo = subgroupShuffle(info, source);
            uint sourceR = subgroupShuffle(r, source);
            int sourceDeltaRight = subgroupShuffle(deltaRight, source);
            vec3 sourceLo = subgroupShuffle(lo, source);
            vec3 sourceHi = subgroupShuffle(hi, source);
            bool pick = size == d;
            nextInfo = pick ? sourceInfo : nextInfo;
            nextR = pick ? sourceR : nextR;
            nextDeltaRightOfNext = pick ? sourceDeltaRight : nextDeltaRightOfNext;
            nextHeadLo = pick ? sourceLo : nextHeadLo;
            nextHeadHi = pick ? sourceHi : nextHeadHi;
        }
        bool merge = head && isLeft && lane + size < gl_SubgroupSize && (nextInfo & 1u) != 0u;
        // A right-child head is taken when the head `size` lanes before it merges.
        uint mergeSize = merge ? size : 0u;
        bool taken = false;
        [[unroll]] for (uint d = 1u; d <= 2u; ++d)
            taken = taken || (lane >= d && subgroupShuffle(mergeSize, max(lane, d) - d) == d);
        if (merge || taken) {
            uint node = bvhCanonicalId(merge ? r : l - 1u, rootSplit);
            writeChildSlot(slots, node, merge, lo, hi, ref, count);
            if (kParentLinks && count == 0u) parents.v[ref] = node | (merge ? 0u : kBvhParentRightBit);
        }
        if (taken) head = false;
        if (merge) {
            uint node = bvhCanonicalId(r, rootSplit);
            lo = min(lo, nextHeadLo);
            hi = max(hi, nextHeadHi);
            r = nextR;
            deltaRight = nextDeltaRightOfNext;
            height = 1u + max(height, nextInfo >> 1);
            ref = node;
            count = 0u;
            if (kCollapse) {
                UintArray(pc.keep).v[node] = node == 0u || r - l + 1u > pc.maxLeafSize ? 1u : 0u;
                Words64(pc.ranges).v[node] = packUint2x32(uvec2(l, r));
            }
            if (node == 0u) {
                root = true;
                head = false;
            }
        }
    }
    Climber c;
    c.lo = lo;
    c.hi = hi;
    c.l = l;
    c.r = r;
    c.ref = ref;
    c.count = count;
    c.height = height;
    c.deltaLeft = deltaLeft;
    c.deltaRight = deltaRight;
    c.climb = head;
    c.root = root;
    return c;
}

// One step of the climb: writes c's slot into its parent and exchanges the parent's visit word. Returns
// false when this lane stops: the sibling has not arrived yet (it finishes the parent), or c became the root.
bool climbStep(inout Climber c, uint rootSplit, Words64 slots, Words32 parents, Uint64Array visits) {
    bool left = c.deltaRight > c.deltaLeft;  // the parent splits at r (we are its left child) or at l - 1
    uint node = bvhCanonicalId(left ? c.r : c.l - 1u, rootSplit);
    uint w = 8u * node + (left ? 0u : 4u);
    writeChildSlot(slots, node, left, c.lo, c.hi, c.ref, c.count);
    if (kParentLinks && c.count == 0u) parents.v[c.ref] = node | (left ? 0u : kBvhParentRightBit);
    // (far end, (delta there + 1) | (height + 1) << 8): never 0, as height + 1 >= 1. Deltas stay below 96
    // and heights below kMaxSteps + 2, so each fits its byte.
    uint farDelta = uint((left ? c.deltaLeft : c.deltaRight) + 1);  // + 1: -1 past either end
    uint64_t mine = packUint2x32(uvec2(left ? c.l : c.r, farDelta | ((c.height + 1u) << 8)));
    uvec2 theirs;
    if (kVisitsAsTexels) {
        uint farEnds = pc.primCount - 1u + 2u * node;
        imageStore(visitTexels, int(farEnds + (left ? 0u : 1u)), uvec4(left ? c.l : c.r));
        if (kDivergentBarriers) {  // release the slot and the far end just written
            memoryBarrierBuffer();
            memoryBarrierImage();
        }
        theirs.y = imageAtomicExchange(visitTexels, int(node), unpackUint2x32(mine).y);
        if (theirs.y == 0u) return false;  // the other child finishes this node
        if (kDivergentBarriers) memoryBarrierImage();  // acquire the sibling's far end
        theirs.x = imageLoad(visitTexels, int(farEnds + (left ? 1u : 0u))).x;
    } else {
        if (kDivergentBarriers) memoryBarrierBuffer();  // release the slot just written
        theirs = unpackUint2x32(atomicExchange(visits.v[node], mine));
        if (theirs.y == 0u) return false;  // the other child finishes this node
    }
    if (kDivergentBarriers) memoryBarrierBuffer();  // acquire the sibling's
    uvec2 far = uvec2(theirs.x, theirs.y & 0xFFu);
    uint sibling = theirs.y >> 8;  // its height + 1
    vec3 siblingLo, siblingHi;
    loadBox(pc.nodes, w ^ 4u, siblingLo, siblingHi);
    c.lo = min(c.lo, siblingLo);
    c.hi = max(c.hi, siblingHi);
    if (left) {
        c.r = far.x;
        c.deltaRight = int(far.y) - 1;
    } else {
        c.l = far.x;
        c.deltaLeft = int(far.y) - 1;
    }
    c.height = 1u + max(c.height, sibling - 1u);
    c.ref = node;
    c.count = 0u;
    if (kCollapse) {
        // The root always stays a node: the layout has no leaf roots.
        UintArray(pc.keep).v[node] = node == 0u || c.r - c.l + 1u > pc.maxLeafSize ? 1u : 0u;
        Words64(pc.ranges).v[node] = packUint2x32(uvec2(c.l, c.r));
    }
    c.root = node == 0u;
    return !c.root;
}

void main() {
    uint n = pc.primCount;
    uint lane = gl_SubgroupInvocationID;
    // The subgroup's leaves: kRowsPerSubgroup rows of gl_SubgroupSize consecutive leaves.
    uint first = (linearInvocationIndex() - lane) * kRowsPerSubgroup;
    if (first >= n || n < 2u) return;  // whole subgroups
    uint rootSplit = headerBinding.header.rootSplit;
    Words64 slots = Words64(pc.nodes);
    Uint64Array visits = Uint64Array(pc.visitWords);
    Words32 parents = Words32(pc.parents);
    uint kA = first + lane;
    Climber a = leafPhase(min(kA, n - 1u), kA < n, n, rootSplit, slots, parents);
    Climber b = a;
    b.climb = false;
    b.root = false;
    if (kRowsPerSubgroup == 2u && first + gl_SubgroupSize < n) {  // uniform in the subgroup
        uint kB = kA + gl_SubgroupSize;
        b = leafPhase(min(kB, n - 1u), kB < n, n, rootSplit, slots, parents);
    }
    // Each lane climbs from its row-A node, then from its row-B node: the loop runs as many iterations as
    // the busiest lane's two climbs together, where two subgroups would each run their own busiest climb.
    // On lavapipe an iteration costs the same for idle lanes (the visit exchange's lane loop stalls on
    // each): spheres-1M bvh/hierarchy x0.93-0.95 with two rows (docs/bvh.md, "Two rows of leaves").
    bool root = a.root || b.root;
    uint rootHeight = a.root ? a.height : b.height;
    Climber c = a.climb ? a : b;
    bool next = a.climb && b.climb;  // b still waits
    bool climbing = a.climb || b.climb;
    for (uint step = 0u; climbing && step < kRowsPerSubgroup * kMaxSteps; ++step) {
        if (climbStep(c, rootSplit, slots, parents, visits)) continue;
        if (c.root) {
            root = true;
            rootHeight = c.height;
        }
        climbing = next;
        c = next ? b : c;
        next = false;
    }
    if (root) BvhBuildHeaderRef(pc.header).h.treeHeight = rootHeight;
}
