// Rays and hits as every tracing stage stores them: the trace passes (shaders/trace/*.comp), the CPU
// references (engine/trace/cpu_trace) and the path tracer's ray queues share these two layouts.
#ifndef RT_SHARED_RAY_H
#define RT_SHARED_RAY_H
#include "prelude.h"

RT_GPU_BEGIN

// Hit::triangle of a ray that hit nothing; also the any-hit result of an unoccluded ray.
RT_GPU_CONST kHitMiss = 0xFFFFFFFFu;

// A ray hits a triangle at parameter t when tMin < t < tMax (both strict: a ray that starts on a surface
// with tMin = 0 does not hit it at t = 0, and a shadow ray to a light point at tMax does not hit the
// light's own triangle). The direction need not be unit length; t is in units of |direction|.
struct Ray {
    vec4 originTMin;     // xyz = world-space origin, w = tMin (>= 0)
    vec4 directionTMax;  // xyz = direction (not all zero), w = tMax (may be +inf)
};

// The closest hit. For a miss: triangle = kHitMiss, t = the ray's tMax, barycentrics = 0.
struct Hit {
    float t;
    uint triangle;      // scene triangle id (index into Scene::triangles), or kHitMiss
    vec2 barycentrics;  // (b1, b2): point = (1 - b1 - b2) * v0 + b1 * v1 + b2 * v2
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::Ray) == 32);
static_assert(sizeof(rt::gpu::Hit) == 16);
#else
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer RayArray { Ray v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer HitArray { Hit v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) buffer RayWords64 { uint64_t v[]; };

// Ray i and hit i as 64-bit words: llvmpipe runs every component of a buffer access as its own loop over
// the lanes, so a ray costs 4 such loops instead of 8 and a hit 2 instead of 4 (the camera pass's output
// and the trace kernels' hits; the trace kernels read rays as texels, lib/traverse.glsl traceLoadRay).

void storeRayWords(uint64_t rays, uint i, Ray ray) {
    RayWords64 w = RayWords64(rays);
    uvec4 o = floatBitsToUint(ray.originTMin), d = floatBitsToUint(ray.directionTMax);
    w.v[4u * i] = packUint2x32(o.xy);
    w.v[4u * i + 1u] = packUint2x32(o.zw);
    w.v[4u * i + 2u] = packUint2x32(d.xy);
    w.v[4u * i + 3u] = packUint2x32(d.zw);
}

void storeHitWords(uint64_t hits, uint i, Hit hit) {
    RayWords64 w = RayWords64(hits);
    w.v[2u * i] = packUint2x32(uvec2(floatBitsToUint(hit.t), hit.triangle));
    w.v[2u * i + 1u] = packUint2x32(floatBitsToUint(hit.barycentrics));
}
#endif
#endif
