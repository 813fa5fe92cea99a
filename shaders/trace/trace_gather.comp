#version 460
// Lays the triangles out in leaf order for traversal (shared/trace.h): for each slot s < slotCount,
// texels[3s .. 3s+2] = the three vertices of triangle primIndices[s], with its id in texel 0's w and its
// flags (or 0) in texel 1's w. Runs after every BVH build, so a GPU-built tree never goes to the host;
// traversal views that tree's nodes in the builder's own buffer.
#extension GL_GOOGLE_include_directive : require
#include "shared/trace.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { TraceGatherPush pc; };

// Everything moves as 64-bit words: llvmpipe runs each component of a buffer access as its own loop over
// the lanes, so a vec4 costs two such loops instead of four (a triangle slot 16 loops instead of 27).
uvec4 loadWords(Uint64Array a, uint i) {
    return uvec4(unpackUint2x32(a.v[2u * i]), unpackUint2x32(a.v[2u * i + 1u]));
}
void storeWords(Uint64Array a, uint i, uvec4 value) {
    a.v[2u * i] = packUint2x32(value.xy);
    a.v[2u * i + 1u] = packUint2x32(value.zw);
}

void main() {
    uint i = linearInvocationIndex();
    if (i < pc.slotCount) {
        uint tri = UintArray(pc.primIndices).v[i];
        uvec4 corner = loadWords(Uint64Array(pc.triangles), tri);
        Uint64Array positions = Uint64Array(pc.positions);
        uint flags = pc.flags != 0 ? UintArray(pc.flags).v[tri] : 0u;
        Uint64Array texels = Uint64Array(pc.texels);
        storeWords(texels, 3u * i + 0u, uvec4(loadWords(positions, corner.x).xyz, tri));
        storeWords(texels, 3u * i + 1u, uvec4(loadWords(positions, corner.y).xyz, flags));
        storeWords(texels, 3u * i + 2u, uvec4(loadWords(positions, corner.z).xyz, 0u));
    }
}
