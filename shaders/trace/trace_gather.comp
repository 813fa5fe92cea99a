#version 460
// Lays the triangles out in leaf order for traversal (shared/trace.h): for each slot s < slotCount,
// texels[3s .. 3s+2] = the three vertices of triangle primIndices[s], with its id in texel 0's w and its
// flags (or 0) in texel 1's w. With nodesIn set, also copies the BVH nodes into the buffer traversal
// views as texels (the builder's own buffer is not created for texel views). Runs after every BVH build,
// so a GPU-built tree never goes to the host.
#extension GL_GOOGLE_include_directive : require
#include "shared/trace.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { TraceGatherPush pc; };

void main() {
    uint i = linearInvocationIndex();
    if (i < pc.slotCount) {
        uint tri = UintArray(pc.primIndices).v[i];
        UintArray indices = UintArray(pc.triangles);
        Vec4Array positions = Vec4Array(pc.positions);
        uint flags = pc.flags != 0 ? UintArray(pc.flags).v[tri] : 0u;
        Vec4Array texels = Vec4Array(pc.texels);
        texels.v[3 * i + 0] = vec4(positions.v[indices.v[4 * tri + 0]].xyz, uintBitsToFloat(tri));
        texels.v[3 * i + 1] = vec4(positions.v[indices.v[4 * tri + 1]].xyz, uintBitsToFloat(flags));
        texels.v[3 * i + 2] = vec4(positions.v[indices.v[4 * tri + 2]].xyz, 0.0);
    }
    if (pc.nodesIn != 0 && i < pc.nodeCount) {
        Vec4Array src = Vec4Array(pc.nodesIn);
        Vec4Array dst = Vec4Array(pc.nodesOut);
        for (uint k = 0; k < 4; ++k) dst.v[4 * i + k] = src.v[4 * i + k];
    }
}
