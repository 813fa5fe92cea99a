#version 460
// raysort/hash: the coherence key of every ray of a queue (Garanzha and Loop 2010, sec. 3.1, "ray
// hashing"): the origin's cell on a grid over the scene box as the high part and the direction's cell on
// the direction cube as the low part (shared/raysort.h has the bit layouts; engine/raysort/ray_sort_key.cpp
// repeats every operation, so the host reference matches bit for bit). With kWriteHeads the pass also
// marks where a run of equal keys starts in queue order, the compression's head flags: it hashes ray i - 1
// as well, which on lavapipe costs two texel fetches and arithmetic where a separate pass over the keys
// would cost two lane loops of loads, a store and a dispatch.
// Contract: reads rays [0, count) through set 0 (a RayBuffer); writes keys[i], and heads[i] (kWriteHeads)
// or values[i] = i (kWriteValues), for i < count.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "shared/raysort.h"
#include "shared/ray.h"
#include "lib/common.glsl"

layout(constant_id = 2) const uint kKeyWords = 1;
layout(constant_id = 3) const uint kKeyKind = 0;  // kRaySortKeyGl or kRaySortKeyMorton
layout(constant_id = 4) const bool kWriteHeads = false;
layout(constant_id = 5) const bool kWriteValues = false;

layout(set = 0, binding = 0) uniform usamplerBuffer queueRays;  // kTraceBindingRays: 2 texels per ray
layout(push_constant, scalar) uniform Push { RaySortHashPush pc; };

// Spreads the low 10 bits of v so that bit b lands on bit 3b.
uint spread3(uint v) {
    v &= 0x3FFu;
    v = (v | (v << 16)) & 0x030000FFu;
    v = (v | (v << 8)) & 0x0300F00Fu;
    v = (v | (v << 4)) & 0x030C30C3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
}

// floor(t * cells) clamped to [0, cells - 1], as an integer.
uint cellOf(float t, float cells) {
    precise float s = t * cells;
    return uint(clamp(s, 0.0, cells - 1.0));
}

uint64_t rayKey(uint i) {
    vec3 o = uintBitsToFloat(texelFetch(queueRays, int(2u * i)).xyz);
    vec3 d = uintBitsToFloat(texelFetch(queueRays, int(2u * i + 1u)).xyz);
    const float originCells = float(1u << pc.originBits);
    uvec3 q;
    [[unroll]] for (int a = 0; a < 3; ++a) {
        float extent = pc.sceneExtent[a];
        precise float t = extent > 0.0 ? (o[a] - pc.sceneMin[a]) / extent : 0.0;
        q[a] = cellOf(t, originCells);
    }
    // The direction cube: the major axis (x, then y, then z on ties) and its sign name the face; the
    // other two components, in cyclic order after it, are the face's coordinates. Selects, not a
    // dynamically indexed vector (llvmpipe would loop over the lanes).
    vec3 m = abs(d);
    bool xMajor = m.x >= m.y && m.x >= m.z, yMajor = !xMajor && m.y >= m.z;
    uint axis = xMajor ? 0u : (yMajor ? 1u : 2u);
    float major = xMajor ? m.x : (yMajor ? m.y : m.z);
    float along = xMajor ? d.x : (yMajor ? d.y : d.z);
    float first = xMajor ? d.y : (yMajor ? d.z : d.x);
    float second = xMajor ? d.z : (yMajor ? d.x : d.y);
    uint face = 2u * axis + (along < 0.0 ? 1u : 0u);
    const float dirCells = float(1u << pc.dirBits);
    precise float su = first / major;
    precise float sv = second / major;
    precise float tu = su * 0.5 + 0.5;
    precise float tv = sv * 0.5 + 0.5;
    uint u = cellOf(tu, dirCells), v = cellOf(tv, dirCells);
    uint dirBitCount = 3u + 2u * pc.dirBits;
    if (kKeyKind == kRaySortKeyGl) {
        uint originCode = spread3(q.x) | (spread3(q.y) << 1) | (spread3(q.z) << 2);
        uint dirCode = (face << (2u * pc.dirBits)) | (u << pc.dirBits) | v;
        return (uint64_t(originCode) << dirBitCount) | uint64_t(dirCode);
    }
    // Morton: the face on top, then level by level from the most significant bit qz, qy, qx (the seed's
    // order), u, v.
    uint64_t key = uint64_t(face);
    uint levels = max(pc.originBits, pc.dirBits);
    for (uint level = 0u; level < levels; ++level) {
        if (level < pc.originBits) {
            uint bit = pc.originBits - 1u - level;
            uint triple = ((q.z >> bit) & 1u) << 2 | ((q.y >> bit) & 1u) << 1 | ((q.x >> bit) & 1u);
            key = (key << 3) | uint64_t(triple);
        }
        if (level < pc.dirBits) {
            uint bit = pc.dirBits - 1u - level;
            key = (key << 2) | uint64_t(((u >> bit) & 1u) << 1 | ((v >> bit) & 1u));
        }
    }
    return key;
}

void main() {
    uint n = min(UintArray(pc.countAddress).v[0], pc.maxCount);
    uint i = linearInvocationIndex();
    if (i >= n) return;
    uint64_t key = rayKey(i);
    if (kKeyWords == 2u)
        Uint64Array(pc.keys).v[i] = key;
    else
        UintArray(pc.keys).v[i] = uint(key);
    if (kWriteHeads) {
        bool head = i == 0u || rayKey(max(i, 1u) - 1u) != key;
        UintArray(pc.heads).v[i] = head ? 1u : 0u;
    }
    if (kWriteValues) UintArray(pc.values).v[i] = i;
}
