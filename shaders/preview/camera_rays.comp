#version 460
// One primary ray per pixel for one sample index: a jittered position inside the pixel, keyed by
// (pixel, sample, dimension, seed) so the image never depends on which thread made the ray.
// Contract: writes rays[0 .. width*height).
#extension GL_GOOGLE_include_directive : require
#include "shared/preview.h"
#include "shared/ray.h"
#include "lib/common.glsl"
#include "lib/rng.glsl"

layout(push_constant, scalar) uniform Push { CameraRaysPush pc; };

void main() {
    uint pixel = linearInvocationIndex();
    if (pixel >= pc.width * pc.height) return;
    uint x = pixel % pc.width;
    uint y = pixel / pc.width;
    float jx = randomUnit(pixel, pc.sampleIndex, 0u, pc.seed);
    float jy = randomUnit(pixel, pc.sampleIndex, 1u, pc.seed);
    float u = 2.0 * (float(x) + jx) / float(pc.width) - 1.0;
    float v = 1.0 - 2.0 * (float(y) + jy) / float(pc.height);
    vec3 dir = normalize(pc.forward.xyz + u * pc.right.xyz + v * pc.up.xyz);
    Ray ray;
    ray.originTMin = vec4(pc.origin.xyz, 0.0);
    ray.directionTMax = vec4(dir, uintBitsToFloat(0x7f800000u));  // tMax = +inf
    storeRayWords(pc.rays, pixel, ray);
}
