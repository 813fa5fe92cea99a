#version 460
// bvh/boxes: the boxes of the traversal layout, bottom-up (Karras 2012 §4, last paragraph; Apetrei 2014):
// one thread per leaf writes its triangle's box and reference into its parent's child slot, then walks
// towards the root. At each inner node an atomic exchange on the node's visit word lets the first
// arriving child stop and the second continue: by then both child slots hold their boxes, so the second
// thread writes their union, with the node's own reference, into the slot of the node's parent. No thread
// waits for another (work-groups make no forward-progress promise). The visit word carries the first
// child's height + 1, so the root's height, the traversal stack bound, comes for free.
// Contract: reads the sorted keys (for 63-bit codes also primIds), the geometry texels, parents and
// leafParents (bvh/layout); for 30-bit codes writes primIds[n] from the keys; visitCounts[n - 1] zeroed by
// the caller; writes every child slot of nodes[n - 1] and header.treeHeight. Runs only for n >= 2.
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "shared/bvh_node.h"
#include "lib/common.glsl"
#include "lib/morton.glsl"
#include "lib/geometry_texels.glsl"

layout(push_constant, scalar) uniform Push { BvhBoxesPush pc; };

// Specialization constant 3 (kBvhSpecDivergentBarriers; 2 is the Morton width): memoryBarrierBuffer() inside this divergent loop
// orders each slot write before the visit word that publishes it, as GPUs with incoherent caches need.
// llvmpipe gets false: it lowers any memory barrier to a work-group control barrier, which in divergent
// control flow silently drops the lanes that reach it (issue 5), and it needs none: its atomics are
// sequentially consistent on the host CPU, whose stores are not reordered with them.
layout(constant_id = 3) const bool kDivergentBarriers = true;

// At most kMortonBits + 32 inner nodes on any root-to-leaf path (the common prefix of the augmented keys
// grows by at least 1 per level, lib/morton.glsl); 128 bounds the loop without depending on it.
const uint kMaxSteps = 128u;

// The nodes as vec4s: child slot (node, side) is v[4 node + 2 side] (min, index) and v[4 node + 2 side + 1]
// (max, count). Addressing slots by side rather than branching on it halves the stores: both sides of a
// divergent branch execute on SIMD CPUs such as llvmpipe.
layout(buffer_reference, std430, buffer_reference_align = 16) coherent buffer CoherentSlots { vec4 v[]; };

uint slotOf(uint parentRef) {
    return 4u * (parentRef & ~kBvhParentRightBit) + ((parentRef & kBvhParentRightBit) != 0u ? 2u : 0u);
}

void main() {
    uint k = linearInvocationIndex();
    if (k >= pc.primCount || pc.primCount < 2u) return;
    CoherentSlots slots = CoherentSlots(pc.nodes);
    UintArray visits = UintArray(pc.visitCounts);
    UintArray parents = UintArray(pc.parents);
    uint parentRef = UintArray(pc.leafParents).v[k];
    uint64_t code;
    uint prim = mortonLoadKeyAndPrimId(pc.keys, pc.primIds, k, code);
    if (kMortonBits == 30u) UintArray(pc.primIds).v[k] = prim;  // the leaf order, for traversal
    vec3 lo, hi;
    geometryTriangleBox(prim, lo, hi);
    uint slot = slotOf(parentRef);
    slots.v[slot] = vec4(lo, uintBitsToFloat(k));
    slots.v[slot + 1u] = vec4(hi, uintBitsToFloat(1u));
    uint height = 0u;  // of the child whose box (lo, hi) this thread has just written into `slot`
    for (uint step = 0u; step < kMaxSteps; ++step) {
        uint node = slot >> 2;
        uint up = parents.v[node];  // loaded before the atomic so that the two latencies overlap
        if (kDivergentBarriers) memoryBarrierBuffer();  // release the slot just written
        uint sibling = atomicExchange(visits.v[node], height + 1u);
        if (sibling == 0u) break;  // the other child finishes this node
        if (kDivergentBarriers) memoryBarrierBuffer();  // acquire the sibling's slot
        height = 1u + max(height, sibling - 1u);
        uint siblingSlot = slot ^ 2u;
        lo = min(lo, slots.v[siblingSlot].xyz);
        hi = max(hi, slots.v[siblingSlot + 1u].xyz);
        if (up == kBvhInvalidIndex) {
            BvhBuildHeaderRef(pc.header).h.treeHeight = height;
            break;
        }
        slot = slotOf(up);
        slots.v[slot] = vec4(lo, uintBitsToFloat(node));
        slots.v[slot + 1u] = vec4(hi, uintBitsToFloat(0u));
    }
}
