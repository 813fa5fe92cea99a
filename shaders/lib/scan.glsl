// Workgroup-wide sums and scans built from subgroup operations, correct for every subgroup size that
// divides the workgroup size (lavapipe 8, NVIDIA 32, AMD 64: engine/vk/pipeline.cpp pins it to
// kSubgroupSize with full subgroups). Two levels, as in Harris et al., "Parallel Prefix Sum (Scan) with
// CUDA" (GPU Gems 3, ch. 39.2.5) with subgroups for warps: each subgroup scans its values, subgroup 0 scans
// the per-subgroup totals (in chunks of kSubgroupSize when there are more subgroups than lanes), and each
// invocation adds its subgroup's offset. Every function here contains barrier()s: call it from uniform
// control flow. Only basic, arithmetic, ballot and shuffle subgroup operations are used (what
// engine/vk/context.cpp requires of a device).
#ifndef RT_LIB_SCAN_GLSL
#define RT_LIB_SCAN_GLSL

#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require

#extension GL_EXT_control_flow_attributes : require

#include "lib/common.glsl"

const uint kNumSubgroups = kWorkgroupSize / kSubgroupSize;

shared uint rtScanSums[kNumSubgroups];
shared uint rtScanTotal;
shared uvec2 rtSegSums[kNumSubgroups];  // (any head, sum since the last head) per subgroup
shared uvec2 rtSegTotal;

// Exclusive scan of rtScanSums in place by subgroup 0; rtScanTotal receives the sum.
void rtScanSubgroupSums() {
    if (gl_SubgroupID == 0u) {
        uint carry = 0u;
        [[unroll]] for (uint base = 0u; base < kNumSubgroups; base += kSubgroupSize) {
            uint i = base + gl_SubgroupInvocationID;
            uint v = i < kNumSubgroups ? rtScanSums[i] : 0u;
            uint e = subgroupExclusiveAdd(v);
            if (i < kNumSubgroups) rtScanSums[i] = carry + e;
            carry += subgroupAdd(v);
        }
        if (gl_SubgroupInvocationID == 0u) rtScanTotal = carry;
    }
}

// Sum of x over the workgroup, returned to every invocation.
uint workgroupAdd(uint x) {
    uint s = subgroupAdd(x);
    if (gl_SubgroupInvocationID == 0u) rtScanSums[gl_SubgroupID] = s;
    barrier();
    rtScanSubgroupSums();
    barrier();
    uint total = rtScanTotal;
    barrier();  // the shared sums may be rewritten by the next call
    return total;
}

// Exclusive prefix sum of x in invocation order (gl_LocalInvocationIndex); `total` is the workgroup's sum.
uint workgroupExclusiveAdd(uint x, out uint total) {
    uint incl = subgroupInclusiveAdd(x);
    if (gl_SubgroupInvocationID == kSubgroupSize - 1u) rtScanSums[gl_SubgroupID] = incl;
    barrier();
    rtScanSubgroupSums();
    barrier();
    uint result = rtScanSums[gl_SubgroupID] + incl - x;
    total = rtScanTotal;
    barrier();
    return result;
}

// Inclusive segmented sum across the subgroup: a lane with `head` starts a new segment. `sawHead` tells
// whether a head lies at or before this lane; when none does the sum runs from lane 0. The last head at
// or before each lane is the highest set bit of ballot(head) & gl_SubgroupLeMask; the sum before it comes
// from that lane's exclusive sum (Sengupta et al., "Scan Primitives for GPU Computing", 2007, sec. 3.3,
// with a ballot instead of a flag scan).
uint subgroupSegmentedInclusiveAdd(uint x, bool head, out bool sawHead) {
    uint incl = subgroupInclusiveAdd(x);
    uvec4 heads = subgroupBallot(head) & gl_SubgroupLeMask;
    sawHead = any(notEqual(heads, uvec4(0u)));
    uint lastHead = sawHead ? subgroupBallotFindMSB(heads) : 0u;
    uint beforeHead = subgroupShuffle(incl - x, lastHead);
    return sawHead ? incl - beforeHead : incl;
}

// Exclusive segmented scan of one (head, x) pair per invocation in invocation order, starting from
// `carry` (a running sum with no head before the workgroup). Returns the sum of the x since the last head
// strictly before this invocation, or carry plus everything before it when there is no such head.
// totalHead/totalValue summarize the whole workgroup: any head at all, and the inclusive sum at the last
// invocation (carry included when there was no head).
uint workgroupSegmentedExclusiveAdd(bool head, uint x, uint carry, out bool totalHead, out uint totalValue) {
    uint lane = gl_SubgroupInvocationID;
    uint prevLane = lane == 0u ? 0u : lane - 1u;
    bool saw;
    uint incl = subgroupSegmentedInclusiveAdd(x, head, saw);
    uint exclValue = subgroupShuffle(incl, prevLane);
    uint exclSaw = subgroupShuffle(saw ? 1u : 0u, prevLane);
    if (lane == 0u) {
        exclValue = 0u;
        exclSaw = 0u;
    }
    if (lane == kSubgroupSize - 1u) rtSegSums[gl_SubgroupID] = uvec2(saw ? 1u : 0u, incl);
    barrier();
    if (gl_SubgroupID == 0u) {
        uvec2 running = uvec2(0u, carry);
        [[unroll]] for (uint base = 0u; base < kNumSubgroups; base += kSubgroupSize) {
            uint i = base + lane;
            uvec2 p = i < kNumSubgroups ? rtSegSums[i] : uvec2(0u);
            bool s;
            uint v = subgroupSegmentedInclusiveAdd(p.y, p.x != 0u, s);
            uint inclValue = s ? v : running.y + v;
            uint inclHead = (s || running.x != 0u) ? 1u : 0u;
            uint exValue = subgroupShuffle(inclValue, prevLane);
            uint exHead = subgroupShuffle(inclHead, prevLane);
            if (lane == 0u) {
                exValue = running.y;
                exHead = running.x;
            }
            if (i < kNumSubgroups) rtSegSums[i] = uvec2(exHead, exValue);
            running = uvec2(subgroupShuffle(inclHead, kSubgroupSize - 1u), subgroupShuffle(inclValue, kSubgroupSize - 1u));
        }
        if (lane == 0u) rtSegTotal = running;
    }
    barrier();
    uvec2 subgroupCarry = rtSegSums[gl_SubgroupID];
    uint result = exclSaw != 0u ? exclValue : subgroupCarry.y + exclValue;
    totalHead = rtSegTotal.x != 0u;
    totalValue = rtSegTotal.y;
    barrier();
    return result;
}

#endif
