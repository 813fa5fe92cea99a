#version 460
// Lays the triangles out in leaf order for traversal (shared/trace.h): for each slot s < slotCount,
// texels[3s .. 3s+2] = the three vertices of triangle primIndices[s], with its id in texel 0's w and its
// flags (or 0) in texel 1's w. Runs after every BVH build, so a GPU-built tree never goes to the host;
// traversal views that tree's nodes in the builder's own buffer.
#extension GL_GOOGLE_include_directive : require
#include "shared/trace.h"
#include "lib/common.glsl"
#include "lib/geometry_texels.glsl"

layout(push_constant, scalar) uniform Push { TraceGatherPush pc; };

// The triangle and its vertices come through the geometry texels (lib/geometry_texels.glsl): four texel
// fetches, which llvmpipe gathers for all lanes at once, where buffer loads through the vertex indices were
// a loop over the lanes per component. The slot is stored as 64-bit words, two lane loops per texel
// instead of four.
void storeWords(Uint64Array a, uint i, uvec4 value) {
    a.v[2u * i] = packUint2x32(value.xy);
    a.v[2u * i + 1u] = packUint2x32(value.zw);
}

void main() {
    uint i = linearInvocationIndex();
    if (i >= pc.slotCount) return;
    uint tri = UintArray(pc.primIndices).v[i];
    vec3 a, b, c;
    geometryTriangleVertices(tri, a, b, c);
    uint flags = pc.flags != 0 ? UintArray(pc.flags).v[tri] : 0u;
    Uint64Array texels = Uint64Array(pc.texels);
    storeWords(texels, 3u * i + 0u, uvec4(floatBitsToUint(a), tri));
    storeWords(texels, 3u * i + 1u, uvec4(floatBitsToUint(b), flags));
    storeWords(texels, 3u * i + 2u, uvec4(floatBitsToUint(c), 0u));
}
