#version 460
// The foundation's test image: an analytic sphere on a checkered floor under a sky gradient, shaded by
// one directional light, with `samplesPerPixel` jittered samples per pixel. It exercises device, pipeline,
// push constants, device addresses, dispatch, readback and EXR end to end until the path tracer exists.
// Contract: writes imageAddress[0 .. width*height) once each; reads nothing.
#extension GL_GOOGLE_include_directive : require
#include "shared/test_pattern.h"
#include "lib/common.glsl"
#include "lib/rng.glsl"

layout(push_constant, scalar) uniform Push { TestPatternPush pc; };

vec3 sky(vec3 dir) { return mix(vec3(1.0), vec3(0.35, 0.55, 1.0), clamp(dir.y, 0.0, 1.0)); }

vec3 shade(vec3 origin, vec3 dir) {
    const vec3 center = vec3(0.0, 1.0, 0.0);
    const float radius = 1.0;
    const vec3 toLight = normalize(vec3(0.6, 1.0, 0.4));
    vec3 oc = origin - center;
    float b = dot(oc, dir);
    float c = dot(oc, oc) - radius * radius;
    float disc = b * b - c;
    float tSphere = disc > 0.0 ? -b - sqrt(disc) : -1.0;
    float tFloor = dir.y < 0.0 ? -origin.y / dir.y : -1.0;
    if (tSphere > 0.0 && (tFloor < 0.0 || tSphere < tFloor)) {
        vec3 n = normalize(origin + tSphere * dir - center);
        return vec3(0.8, 0.3, 0.2) * (0.15 + max(dot(n, toLight), 0.0));
    }
    if (tFloor > 0.0) {
        vec3 p = origin + tFloor * dir;
        float checker = (int(floor(p.x)) + int(floor(p.z))) % 2 == 0 ? 0.7 : 0.2;
        // Soft shadow test against the sphere along the light direction.
        vec3 op = p - center;
        float sb = dot(op, toLight);
        float sc = dot(op, op) - radius * radius;
        float lit = (sb < 0.0 && sb * sb - sc > 0.0) ? 0.0 : 1.0;
        return vec3(checker) * (0.15 + lit * toLight.y);
    }
    return sky(dir);
}

void main() {
    uint pixel = linearInvocationIndex();
    if (pixel >= pc.width * pc.height) return;
    uint x = pixel % pc.width;
    uint y = pixel / pc.width;
    const vec3 eye = vec3(0.0, 1.5, 5.0);
    const float tanHalfFov = 0.41421356;  // 45 degrees vertical
    float aspect = float(pc.width) / float(pc.height);
    vec3 sum = vec3(0.0);
    for (uint s = 0; s < pc.samplesPerPixel; ++s) {
        float jx = randomUnit(pixel, s, 0u, pc.seed);
        float jy = randomUnit(pixel, s, 1u, pc.seed);
        float u = (2.0 * (float(x) + jx) / float(pc.width) - 1.0) * tanHalfFov * aspect;
        float v = (1.0 - 2.0 * (float(y) + jy) / float(pc.height)) * tanHalfFov;
        vec3 dir = normalize(vec3(u, v - 0.15, -1.0));
        sum += shade(eye, dir);
    }
    Vec4Array(pc.imageAddress).v[pixel] = vec4(sum / float(max(pc.samplesPerPixel, 1u)), 1.0);
}
