// Path identity and path-state access for the pt passes (shared/pt.h): a slot's path, pixel and sample,
// and typed views of the frame's buffers. Needs lib/pt_scene.glsl (the frame block) and a push block
// `pc` of type PtPush.
#ifndef RT_LIB_PT_PATH_GLSL
#define RT_LIB_PT_PATH_GLSL

#include "shared/ray.h"

// The frame path in batch slot `slot`, and its pixel and sample (path = sample * pixelCount + pixel).
void ptPathOf(PtPush p, uint slot, out uint pixel, out uint sampleIndex) {
    uint64_t path = packUint2x32(uvec2(p.firstPathLo, p.firstPathHi)) + uint64_t(slot);
    uint64_t pixels = uint64_t(frame.pixelCount);
    sampleIndex = uint(path / pixels);
    pixel = uint(path - uint64_t(sampleIndex) * pixels);
}

uint64_t ptQueueRays(uint queue) { return queue == 0u ? frame.queueRays0 : frame.queueRays1; }
uint64_t ptQueueSlots(uint queue) { return queue == 0u ? frame.queueSlots0 : frame.queueSlots1; }

// vec4 i of a buffer as two 64-bit words: llvmpipe runs one lane loop per component of a buffer access,
// so two 64-bit accesses cost half of four 32-bit ones.
vec4 ptLoadVec4(uint64_t address, uint i) {
    Uint64Array w = Uint64Array(address);
    return uintBitsToFloat(uvec4(unpackUint2x32(w.v[2u * i]), unpackUint2x32(w.v[2u * i + 1u])));
}
void ptStoreVec4(uint64_t address, uint i, vec4 value) {
    uvec4 bits = floatBitsToUint(value);
    Uint64Array w = Uint64Array(address);
    w.v[2u * i] = packUint2x32(bits.xy);
    w.v[2u * i + 1u] = packUint2x32(bits.zw);
}

// Appends to a queue whose length is counter word `word`: one atomic per subgroup, the lanes that append
// taking consecutive entries in lane order.
uint ptAppend(uint word, bool appends) {
    uvec4 ballot = subgroupBallot(appends);
    uint total = subgroupBallotBitCount(ballot);
    uint base = 0u;
    if (subgroupElect() && total > 0u) base = atomicAdd(UintArray(frame.counters).v[word], total);
    base = subgroupBroadcastFirst(base);
    return base + subgroupBallotExclusiveBitCount(ballot);
}

#endif
