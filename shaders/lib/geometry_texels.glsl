// The scene's triangle soup read through texel buffers (engine/bvh/gpu_scene_geometry.h): set 0, binding 0
// = one RGBA32F texel per vertex, binding 1 = one RGBA32UI texel per triangle (xyz = vertex indices).
// On llvmpipe a texelFetch is one call that loads all 8 lanes' 16 bytes, while a buffer load loops over the
// lanes once per 32- or 64-bit component (a throw-away kernel over 4M elements: a 16-byte texel fetch added
// 1.0 ns per element, two 64-bit buffer loads 2.0 ns, a uvec4 buffer load 2.8 ns).
#ifndef RT_LIB_GEOMETRY_TEXELS_GLSL
#define RT_LIB_GEOMETRY_TEXELS_GLSL

layout(set = 0, binding = 0) uniform samplerBuffer geometryPositions;
layout(set = 0, binding = 1) uniform usamplerBuffer geometryTriangles;

// Box-pair geometry (GpuSceneGeometry::fromBoxes, a build from primitive boxes): primitive t is the
// degenerate triangle (2t, 2t + 1, 2t), whose vertices are its box's low and high corners and whose box is
// that box. A pass that defines RT_GEOMETRY_BOX_PAIRS_ID before including this file gets a specialization
// constant of that id; set for such geometry, the pass reads the two corners without the triangle texel
// (one dependent gather fewer), with the same results as through it.
#ifdef RT_GEOMETRY_BOX_PAIRS_ID
layout(constant_id = RT_GEOMETRY_BOX_PAIRS_ID) const bool kGeometryBoxPairs = false;
#else
const bool kGeometryBoxPairs = false;
#endif

uvec3 geometryTriangle(uint t) {
    if (kGeometryBoxPairs) return uvec3(2u * t, 2u * t + 1u, 2u * t);
    return texelFetch(geometryTriangles, int(t)).xyz;
}
vec3 geometryVertex(uint v) { return texelFetch(geometryPositions, int(v)).xyz; }

void geometryTriangleVertices(uint t, out vec3 a, out vec3 b, out vec3 c) {
    if (kGeometryBoxPairs) {
        a = geometryVertex(2u * t);
        b = geometryVertex(2u * t + 1u);
        c = a;
        return;
    }
    uvec3 tri = geometryTriangle(t);
    a = geometryVertex(tri.x);
    b = geometryVertex(tri.y);
    c = geometryVertex(tri.z);
}

// The box of a triangle whose vertex indices (geometryTriangle) were fetched earlier, so that the dependent
// vertex fetches start later and the index fetch's latency overlaps other work.
void geometryTriangleBoxOf(uvec3 tri, out vec3 lo, out vec3 hi) {
    vec3 a = geometryVertex(tri.x);
    vec3 b = geometryVertex(tri.y);
    vec3 c = kGeometryBoxPairs ? a : geometryVertex(tri.z);
    lo = min(min(a, b), c);
    hi = max(max(a, b), c);
}

void geometryTriangleBox(uint t, out vec3 lo, out vec3 hi) {
    vec3 a, b, c;
    geometryTriangleVertices(t, a, b, c);
    lo = min(min(a, b), c);
    hi = max(max(a, b), c);
}

#endif
