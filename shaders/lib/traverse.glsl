// Closest-hit and any-hit traversal of the binary BVH of shaders/shared/bvh_node.h, for any pass that
// traces (trace_closest.comp, trace_any.comp, the path tracer's extend and shadow stages).
//
// Stack-based, nearer child first (Aila and Laine, "Understanding the Efficiency of Ray Traversal on
// GPUs", HPG 2009). A node step fetches one node (4 texels), tests both child boxes (lib/intersect.glsl),
// queues the hit leaf children's triangle ranges nearer first, goes on to the nearer hit inner child and
// pushes the farther one; with no inner child to visit it pops. Only inner nodes are pushed.
//
// What lavapipe (llvmpipe, 8 lanes) does with this code decides its shape: every statement of a loop body
// runs once per iteration for all lanes, under a mask (both sides of every divergent if, and the body of
// an inner loop that no lane enters); only the loop back-edges branch. An indexed private or shared
// array access becomes a loop over the 8 lanes. Measured on sampleroom and chinesedragon, paired runs in
// one process, LP_NUM_THREADS=1, Mrays/s (details and the method in docs/trace.md):
//                                         dragon primary  dragon diffuse  room primary  room diffuse
//   private-array stack (first version)             4.71            0.83          1.60          1.47
//   shared-memory stack                             6.14            1.12          2.39          1.92
//   + push and pop without branches                 6.86            1.30          2.32          2.25
//   + 8-entry register window (below)               6.95            1.27          2.42          2.35
// Loop structure (kTraceLoop*, a specialization constant; same node and triangle steps in all four):
//   while-while                                     6.84            1.12          2.92          2.72
//   if-if                                           7.04            1.12          2.27          2.43
//   speculative (the default)                       7.25            1.44          2.90          2.90
//   step-leaves                                     6.91            1.14          2.37          2.28
// A fifth, kTraceLoopPacket (below), traverses the subgroup as one packet: 0.26-0.74x of speculative here.
// A 4-wide copy of the tree (grandchildren per node, 8 texels, sorted children, block stack) halved the
// node visits but ran at 0.50-1.02x of this loop (docs/trace.md, "A 4-wide node copy"): not kept.
// Any-hit rays take the children in stored order instead of nearer first (docs/trace.md, "Node step"): shadow
// rays 1.06-1.38x (paired medians), dragon shadow nodes/ray 48.1 -> 44.3. Measured and not kept: negDir and
// the slab bias recomputed from invDir (fewer live registers, ~0.95x), one atomicExchange for the shared
// stack's push and pop (0.7-1.1x), a per-lane break for any-hit (dragon shadow 0.6x), 3 queue slots (mixed).
// Speculative traversal keeps lanes that already hold leaves stepping through nodes until every lane
// holds one; the triangle loop then runs with more lanes active (leaf-loop utilization 20% -> 40% on
// diffuse rays), and on lavapipe a loop iteration costs the same however few lanes are active.
//
// Stack: the top kTraceRegisterWindow entries live in registers (a shift register: a push or pop is 8
// selects), the rest in shared memory (kTraceStackSize entries per lane, a specialization constant the
// pass sizes from the tree's stack need minus the window). A push that does not fit is not made: the
// ray is marked truncated, so a wrong depth bound shows up as a counted error, never as corruption.
//
// lavapipe's loop limiter: llvmpipe ends every loop of an 8-lane group once the group has run 65535 loop
// iterations in total, silently. A ray that ends that way still has work queued; trace kernels count such
// rays (TracePush::truncated). The busiest subgroups of the trace bench stay below 1000 (docs/trace.md).
//
// Alpha masks: a shader that defines RT_TRACE_ALPHA_HOOK before including this file must define
//   bool traceAlphaAccepts(uint triangleId, vec2 barycentrics)
// which decides whether a candidate hit on a kTraceTriangleAlphaMasked triangle counts. Without the hook
// those triangles are opaque.
#ifndef RT_LIB_TRAVERSE_GLSL
#define RT_LIB_TRAVERSE_GLSL

#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_EXT_control_flow_attributes : require

#include "shared/bvh_node.h"
#include "shared/ray.h"
#include "shared/trace.h"
#include "lib/intersect.glsl"

#ifndef RT_TRACE_SET
#define RT_TRACE_SET 0
#endif
layout(set = RT_TRACE_SET, binding = 0) uniform samplerBuffer traceNodes;      // kTraceBindingNodes
layout(set = RT_TRACE_SET, binding = 1) uniform samplerBuffer traceTriangles;  // kTraceBindingTriangles
#ifndef RT_TRACE_RAY_SET
#define RT_TRACE_RAY_SET 1
#endif
layout(set = RT_TRACE_RAY_SET, binding = 0) uniform usamplerBuffer traceRays;  // kTraceBindingRays

layout(constant_id = 2) const uint kTraceStackSize = 56;      // kTraceSpecStackSize: shared entries per lane
layout(constant_id = 3) const bool kTraceStatistics = false;  // kTraceSpecStatistics
layout(constant_id = 4) const uint kTraceLoop = 2;            // kTraceSpecLoop
layout(constant_id = 5) const uint kTracePacketRegisters = 8; // kTraceSpecPacketRegisters (packet loop only)

const uint kTraceDone = 0xFFFFFFFFu;  // `node` once the stack is exhausted (= kBvhInvalidIndex)
// Leaf ranges a lane may hold untested: one node step queues at most two, and the speculative loop lets a
// lane that holds two take one more step.
const uint kTraceQueueSlots = kTraceLoop == kTraceLoopSpeculative ? 4u : 2u;

struct TraceCounters {
    uint nodes;
    uint triangles;
    uint iterations;
    uint nodeIterations;  // the TraceGroupStats fields, spread over the elected lanes; summed at the end
    uint nodeActiveLanes;
    uint leafIterations;
    uint leafActiveLanes;
};

TraceCounters traceCountersZero() { return TraceCounters(0u, 0u, 0u, 0u, 0u, 0u, 0u); }

// One subgroup iteration with `lanes` active, added by the one lane that `counts` it.
void traceAddGroupIteration(inout TraceCounters c, bool leafLoop, uint lanes, bool counts) {
    if (!counts) return;
    if (leafLoop) {
        c.leafIterations++;
        c.leafActiveLanes += lanes;
    } else {
        c.nodeIterations++;
        c.nodeActiveLanes += lanes;
    }
}

// One ballot per loop iteration; the lane that subgroupElect picks adds it to its own counters.
void traceCountIteration(inout TraceCounters c, bool leafLoop) {
    if (!kTraceStatistics) return;
    uint lanes = subgroupBallotBitCount(subgroupBallot(true));
    c.iterations++;
    traceAddGroupIteration(c, leafLoop, lanes, subgroupElect());
}

// The stack below the register window. Entry i of invocation l sits at i * kWorkgroupSize + l, so the
// lanes of one step touch consecutive words.
shared uint traceSharedStack[kTraceStackSize * kWorkgroupSize];
#define traceStackEntry(i) traceSharedStack[(i) * kWorkgroupSize + gl_LocalInvocationIndex]

struct TraceState {
    uint node;      // next inner node to fetch, kTraceDone when there is none
    uvec4 w0, w1;   // the register window: w0.x is the top of the stack, w1.w the oldest entry
    uint windowCount;
    uint memCount;  // entries below the window, in traceSharedStack
    bool overflow;  // a push did not fit (the pass was built for a shallower tree)
    uint queueLen;  // leaf ranges waiting: q0 is tested first
    uvec2 q0, q1, q2, q3;  // (first slot, triangles left)
    Hit hit;        // best hit so far; hit.t is the current tMax
};

// Appends the leaf ranges a (if hasA) and b (if hasB), in that order, without branches.
void traceQueuePush(inout TraceState s, bool hasA, uvec2 a, bool hasB, uvec2 b) {
    uvec2 first = hasA ? a : b;
    if (kTraceQueueSlots == 2u) {
        s.q0 = first;  // the queue is empty whenever the non-speculative loops step
        s.q1 = b;
    } else {
        bool one = hasA || hasB, two = hasA && hasB;
        uint n = s.queueLen;
        s.q0 = (n == 0u && one) ? first : s.q0;
        s.q1 = (n == 1u && one) ? first : ((n == 0u && two) ? b : s.q1);
        s.q2 = (n == 2u && one) ? first : ((n == 1u && two) ? b : s.q2);
        s.q3 = (n == 3u && one) ? first : ((n == 2u && two) ? b : s.q3);
    }
    s.queueLen += uint(hasA) + uint(hasB);
}

// Whether a candidate of intersectTriangle (t <= the current best's t) becomes the closest hit: nearer, or
// as near with a smaller triangle id. The id decides ties (a ray through an edge or vertex that several
// triangles share), so the closest hit is the same whatever order traversal meets the triangles in: for
// every loop structure, every tree and every batch order (ray sorting must not change the image).
// Against no hit yet (triangle kHitMiss) the range stays open: t = tMax is not a hit.
bool traceAcceptsHit(float t, uint triangle, Hit best) {
    return t < best.t || (best.triangle != kHitMiss && triangle < best.triangle);
}

// Tests the next queued triangle. Returns true when it was hit (for any-hit: the ray is finished).
bool traceTriangleStep(inout TraceState s, TraceRay r, inout TraceCounters c) {
    int base = int(s.q0.x * kTraceTexelsPerTriangle);
    vec4 t0 = texelFetch(traceTriangles, base);
    vec4 t1 = texelFetch(traceTriangles, base + 1);
    vec4 t2 = texelFetch(traceTriangles, base + 2);
    if (kTraceStatistics) c.triangles++;
    s.q0 += uvec2(1u, 0xFFFFFFFFu);  // next slot, one triangle fewer
    bool rangeDone = s.q0.y == 0u;
    s.q0 = rangeDone ? s.q1 : s.q0;
    if (kTraceQueueSlots > 2u) {
        s.q1 = rangeDone ? s.q2 : s.q1;
        s.q2 = rangeDone ? s.q3 : s.q2;
    }
    s.queueLen -= rangeDone ? 1u : 0u;
    float t;
    vec2 bary;
    bool hit = intersectTriangle(r, t0.xyz, t1.xyz, t2.xyz, s.hit.t, t, bary) &&
               traceAcceptsHit(t, floatBitsToUint(t0.w), s.hit);
#ifdef RT_TRACE_ALPHA_HOOK
    if (hit && (floatBitsToUint(t1.w) & kTraceTriangleAlphaMasked) != 0u)
        hit = traceAlphaAccepts(floatBitsToUint(t0.w), bary);
#endif
    if (hit) s.hit = Hit(t, floatBitsToUint(t0.w), bary);
    return hit;
}

void traceNodeStep(inout TraceState s, TraceRay r, const bool anyHit, inout TraceCounters c) {
    int base = int(s.node * kTraceTexelsPerNode);
    vec4 lmin = texelFetch(traceNodes, base);
    vec4 lmax = texelFetch(traceNodes, base + 1);
    vec4 rmin = texelFetch(traceNodes, base + 2);
    vec4 rmax = texelFetch(traceNodes, base + 3);
    if (kTraceStatistics) c.nodes++;
    float tl = intersectBox(r, lmin.xyz, lmax.xyz, s.hit.t);
    float tr = intersectBox(r, rmin.xyz, rmax.xyz, s.hit.t);
    bool hitL = tl != kTraceMissed;
    bool hitR = tr != kTraceMissed;
    uint idxL = floatBitsToUint(lmin.w), cntL = floatBitsToUint(lmax.w);
    uint idxR = floatBitsToUint(rmin.w), cntR = floatBitsToUint(rmax.w);
    // Any-hit rays stop at the first occluder wherever it is: no ordering (saves the compare and selects).
    bool leftFirst = anyHit || tl <= tr;
    // Leaf children go to the queue, nearer first.
    bool leafL = hitL && cntL != 0u, leafR = hitR && cntR != 0u;
    traceQueuePush(s, leftFirst ? leafL : leafR, leftFirst ? uvec2(idxL, cntL) : uvec2(idxR, cntR),
                   leftFirst ? leafR : leafL, leftFirst ? uvec2(idxR, cntR) : uvec2(idxL, cntL));
    // Inner children: visit the nearer, push the farther; with neither, pop. Written as selects, since
    // lavapipe would run every branch of an if-else chain anyway.
    bool innerL = hitL && cntL == 0u, innerR = hitR && cntR == 0u;
    bool push = innerL && innerR;
    bool pop = !innerL && !innerR;
    // A push onto a full window first moves the window's oldest entry to shared memory.
    if (push && s.windowCount == kTraceRegisterWindow) {
        if (s.memCount < kTraceStackSize) traceStackEntry(s.memCount) = s.w1.w;
        s.overflow = s.overflow || s.memCount == kTraceStackSize;
        s.memCount = min(s.memCount + 1u, kTraceStackSize);
    }
    if (push) {
        s.w1 = uvec4(s.w0.w, s.w1.xyz);
        s.w0 = uvec4(leftFirst ? idxR : idxL, s.w0.xyz);
    }
    s.windowCount = push ? min(s.windowCount + 1u, kTraceRegisterWindow) : s.windowCount;
    uint top = s.w0.x;
    bool popWindow = pop && s.windowCount > 0u;
    bool popMemory = pop && s.windowCount == 0u && s.memCount > 0u;
    if (popMemory) {
        s.memCount--;
        top = traceStackEntry(s.memCount);
    }
    if (popWindow) {
        s.w0 = uvec4(s.w0.yzw, s.w1.x);
        s.w1 = uvec4(s.w1.yzw, 0u);
        s.windowCount--;
    }
    uint visit = push ? (leftFirst ? idxL : idxR) : (innerL ? idxL : idxR);
    s.node = pop ? ((popWindow || popMemory) ? top : kTraceDone) : visit;
}

// The traversal core. `anyHit` is a constant at every call site, so each kernel keeps one branch.
// `truncated`: the ray ended with work left (loop limiter) or a push did not fit.
Hit traceRay(Ray ray, bool valid, uint root, const bool anyHit, inout TraceCounters c, out bool truncated) {
    TraceRay r = makeTraceRay(ray.originTMin.xyz, ray.directionTMax.xyz, ray.originTMin.w);
    TraceState s;
    s.node = valid ? root : kTraceDone;
    s.w0 = s.w1 = uvec4(0u);
    s.windowCount = 0u;
    s.memCount = 0u;
    s.overflow = false;
    s.queueLen = 0u;
    s.q0 = s.q1 = s.q2 = s.q3 = uvec2(0u);
    s.hit = Hit(ray.directionTMax.w, kHitMiss, vec2(0.0));
    if (kTraceLoop == kTraceLoopIfIf) {
        // One flat loop: every iteration costs a node step plus a triangle test (both branches run).
        while (s.node != kTraceDone || s.queueLen > 0u) {
            if (s.queueLen > 0u) {
                traceCountIteration(c, /* leafLoop = */ true);
                if (traceTriangleStep(s, r, c) && anyHit) {
                    s.node = kTraceDone;
                    s.queueLen = 0u;
                }
            } else {
                traceCountIteration(c, /* leafLoop = */ false);
                traceNodeStep(s, r, anyHit, c);
            }
        }
    } else {
        while (s.node != kTraceDone || s.queueLen > 0u) {
            if (kTraceLoop == kTraceLoopStepLeaves) {
                // One node step, then the leaves it found.
                if (s.node != kTraceDone) {
                    traceCountIteration(c, false);
                    traceNodeStep(s, r, anyHit, c);
                }
            } else {
                // While-while: step until this lane holds a leaf. Speculative: until every lane still
                // stepping holds one, as long as the queue has room for another step's two leaves.
                while (s.node != kTraceDone && s.queueLen + 2u <= kTraceQueueSlots) {
                    traceCountIteration(c, false);
                    traceNodeStep(s, r, anyHit, c);
                    if (kTraceLoop == kTraceLoopSpeculative && subgroupAll(s.queueLen > 0u)) break;
                }
            }
            while (s.queueLen > 0u) {
                traceCountIteration(c, true);
                if (traceTriangleStep(s, r, c) && anyHit) {
                    s.node = kTraceDone;
                    s.queueLen = 0u;
                }
            }
        }
    }
    truncated = valid && (s.overflow || s.node != kTraceDone || s.queueLen > 0u);
    return s.hit;
}

// ---- Packet traversal (kTraceLoopPacket) ----
// The subgroup's rays traverse together (the packets of Garanzha and Loop 2010, one subgroup each): one
// node at a time, entered when any of them hits its box, so the node index, every control decision and
// the stack are the same in all lanes. The stack lives in registers spread over the lanes (entry e in
// lane e % kSubgroupSize of register e / kSubgroupSize; a push or pop is kTracePacketRegisters selects and
// one shuffle, never an indexed array access); the votes are xor-shuffle butterflies. Leaf triangles are
// tested as soon as their leaf is hit, nearer leaf first, by every lane. The closest hit does not depend
// on the visiting order (traceAcceptsHit breaks ties by triangle id), so results equal the per-ray loops'.
// The price is visiting the union of the nodes the packet's rays need, which is small only for coherent
// rays: on lavapipe (rendertool-bench trace --quick, paired runs, docs/trace.md "Packet traversal") it ran
// at 0.26-0.74x the speculative loop on every ray set, with 1.1-2.4x the node visits per ray for primary
// rays and 2-4x for diffuse and shadow rays, while an iteration cost about what a per-ray one does. It is
// here for ray-sorted batches and wide-SIMD devices, where it is to be measured, not assumed.
// Measured and not kept: one texelFetch per node with lane l fetching texel l % 4 and subgroupBroadcast
// handing the texels out (0.5x: llvmpipe's broadcasts of a vec4 cost more than three fetches of a
// texel every lane wants), subgroupAny / subgroupAdd instead of the butterflies (no difference).

// The packet's decisions: an OR and a sum over all lanes by xor butterflies.
bool tracePacketAny(bool value) {
    uint x = value ? 1u : 0u;
    [[unroll]] for (uint m = 1u; m < kSubgroupSize; m <<= 1u) x |= subgroupShuffleXor(x, m);
    return x != 0u;
}

int tracePacketSum(int value) {
    [[unroll]] for (uint m = 1u; m < kSubgroupSize; m <<= 1u) value += subgroupShuffleXor(value, m);
    return value;
}

// Statistics: one iteration for every lane, `useful` lanes counted as active (their ray needed the step).
void traceCountPacketIteration(inout TraceCounters c, bool leafLoop, bool useful) {
    if (!kTraceStatistics) return;
    uint lanes = uint(tracePacketSum(useful ? 1 : 0));
    c.iterations += useful ? 1u : 0u;
    traceAddGroupIteration(c, leafLoop, lanes, gl_SubgroupInvocationID == 0u);
}

Hit tracePacket(Ray ray, bool valid, uint root, const bool anyHit, inout TraceCounters c, out bool truncated) {
    TraceRay r = makeTraceRay(ray.originTMin.xyz, ray.directionTMax.xyz, ray.originTMin.w);
    Hit hit = Hit(ray.directionTMax.w, kHitMiss, vec2(0.0));
    bool live = valid;  // the lane's ray still needs traversal (any-hit: until it finds an occluder)
    uint node = tracePacketAny(live) ? root : kTraceDone;
    uint stack[kTracePacketRegisters];
    [[unroll]] for (uint j = 0u; j < kTracePacketRegisters; ++j) stack[j] = 0u;
    uint depth = 0u;  // entries on the stack
    bool overflow = false;
    const uint capacity = kTracePacketRegisters * kSubgroupSize;
    uint lane = gl_SubgroupInvocationID;

    while (node != kTraceDone) {
        vec4 lmin, lmax, rmin, rmax;
        int base = int(node * kTraceTexelsPerNode);
        lmin = texelFetch(traceNodes, base);
        lmax = texelFetch(traceNodes, base + 1);
        rmin = texelFetch(traceNodes, base + 2);
        rmax = texelFetch(traceNodes, base + 3);
        float tl = intersectBox(r, lmin.xyz, lmax.xyz, hit.t);
        float tr = intersectBox(r, rmin.xyz, rmax.xyz, hit.t);
        bool hitL = live && tl != kTraceMissed;
        bool hitR = live && tr != kTraceMissed;
        if (kTraceStatistics && live) c.nodes++;
        traceCountPacketIteration(c, false, hitL || hitR);
        uint idxL = floatBitsToUint(lmin.w), cntL = floatBitsToUint(lmax.w);
        uint idxR = floatBitsToUint(rmin.w), cntR = floatBitsToUint(rmax.w);
        // The side more of the packet's rays reach first goes first; any-hit keeps the stored order.
        bool leftFirst = anyHit || tracePacketSum(hitL && (!hitR || tl <= tr) ? 1 : (hitR ? -1 : 0)) >= 0;
        bool anyL = tracePacketAny(hitL), anyR = tracePacketAny(hitR);
        bool anyA = leftFirst ? anyL : anyR, anyB = leftFirst ? anyR : anyL;
        bool hitA = leftFirst ? hitL : hitR, hitB = leftFirst ? hitR : hitL;
        uint idxA = leftFirst ? idxL : idxR, cntA = leftFirst ? cntL : cntR;
        uint idxB = leftFirst ? idxR : idxL, cntB = leftFirst ? cntR : cntL;

        // Leaf children: their triangles now, nearer leaf first.
        uint leafA = anyA ? cntA : 0u, leafB = anyB ? cntB : 0u;
        for (uint k = 0u; k < leafA + leafB; ++k) {
            bool inA = k < leafA;
            traceCountPacketIteration(c, true, inA ? hitA : hitB);
            int triangle = int((inA ? idxA + k : idxB + (k - leafA)) * kTraceTexelsPerTriangle);
            vec4 t0 = texelFetch(traceTriangles, triangle);
            vec4 t1 = texelFetch(traceTriangles, triangle + 1);
            vec4 t2 = texelFetch(traceTriangles, triangle + 2);
            if (kTraceStatistics && live) c.triangles++;
            float t;
            vec2 bary;
            bool found = live && intersectTriangle(r, t0.xyz, t1.xyz, t2.xyz, hit.t, t, bary) &&
                         traceAcceptsHit(t, floatBitsToUint(t0.w), hit);
#ifdef RT_TRACE_ALPHA_HOOK
            if (found && (floatBitsToUint(t1.w) & kTraceTriangleAlphaMasked) != 0u)
                found = traceAlphaAccepts(floatBitsToUint(t0.w), bary);
#endif
            if (found) hit = Hit(t, floatBitsToUint(t0.w), bary);
            if (anyHit && found) live = false;
        }

        // Inner children: visit the first, push the second; with neither, pop.
        bool innerA = anyA && cntA == 0u, innerB = anyB && cntB == 0u;
        bool push = innerA && innerB;
        bool fits = depth < capacity;
        uint at = push ? depth : depth - 1u;  // the entry pushed or popped
        uint reg = at / kSubgroupSize, slot = at % kSubgroupSize;
        bool pushHere = push && fits && lane == slot;
        uint popped = stack[0];
        [[unroll]] for (uint j = 0u; j < kTracePacketRegisters; ++j) {
            popped = j == reg ? stack[j] : popped;
            stack[j] = (pushHere && j == reg) ? idxB : stack[j];
        }
        popped = subgroupShuffle(popped, slot);
        overflow = overflow || (push && !fits);
        bool pop = !innerA && !innerB;
        uint next = innerA ? idxA : (innerB ? idxB : (depth > 0u ? popped : kTraceDone));
        depth = push ? (fits ? depth + 1u : depth) : (pop && depth > 0u ? depth - 1u : depth);
        // Any-hit: the packet ends when every ray has found an occluder.
        node = anyHit && !tracePacketAny(live) ? kTraceDone : next;
    }
    truncated = valid && (overflow || (node != kTraceDone));
    return hit;
}

// Every lane of the subgroup calls these, in uniform control flow, as the packet loop needs all of them.
// `valid` false: the lane holds no ray (past the end of a batch); its result means nothing.
Hit traceClosestHit(Ray ray, bool valid, uint root, inout TraceCounters c, out bool truncated) {
    if (kTraceLoop == kTraceLoopPacket) return tracePacket(ray, valid, root, false, c, truncated);
    return traceRay(ray, valid, root, false, c, truncated);
}

// The first hit found within (tMin, tMax) ends the ray: its triangle id, or kHitMiss.
uint traceAnyHit(Ray ray, bool valid, uint root, inout TraceCounters c, out bool truncated) {
    if (kTraceLoop == kTraceLoopPacket) return tracePacket(ray, valid, root, true, c, truncated).triangle;
    return traceRay(ray, valid, root, true, c, truncated).triangle;
}

// Ray i of the batch (engine/trace/ray_buffer.h: two texels per ray, which lavapipe gathers faster than it
// loads a buffer reference's four 64-bit words).
Ray traceLoadRay(uint i) {
    int texel = int(i * kTraceTexelsPerRay);
    return Ray(uintBitsToFloat(texelFetch(traceRays, texel)), uintBitsToFloat(texelFetch(traceRays, texel + 1)));
}

// TracePush's interleaved work-group order, from the push constants or (indirect dispatches) the GPU.
uint traceGroupIndex(TracePush p) {
    uvec2 order = uvec2(p.groupStride, p.groupCount);
    if (p.groupOrder != 0) {
        UintArray words = UintArray(p.groupOrder);
        order = uvec2(words.v[0], words.v[1]);
    }
    return interleavedGroupIndex(order.x, order.y);
}

// The ray this invocation traces: its work-group's block in the interleaved order of TracePush.
uint traceRayIndex(TracePush p) { return traceGroupIndex(p) * kWorkgroupSize + gl_LocalInvocationIndex; }

// Statistics epilogue, in uniform control flow (every lane of the subgroup, traced or not): sums the
// counters over the subgroup and writes its TraceGroupStats (indexed by ray index / subgroup size), for
// subgroups that hold rays < rayCapacity.
void traceWriteGroupStats(TraceCounters c, TracePush p) {
    if (!kTraceStatistics) return;
    uint64_t groupStats = p.groupStats;
    uint rayCapacity = p.rayCount;
    uvec4 sums = subgroupAdd(uvec4(c.nodeIterations, c.nodeActiveLanes, c.leafIterations, c.leafActiveLanes));
    uint subgroup = traceGroupIndex(p) * (kWorkgroupSize / gl_SubgroupSize) +
                    gl_SubgroupID;
    if (subgroupElect() && subgroup * gl_SubgroupSize < rayCapacity)
        TraceGroupStatsArray(groupStats).v[subgroup] = TraceGroupStats(sums.x, sums.y, sums.z, sums.w);
}

#endif
