#version 460
// Shades each primary hit with a unit-radiance "eye light" at the camera (base colour times |cos| between
// the shading normal and the view direction) plus the material's emission; misses see the environment. Accumulates weight * radiance into the image: one thread per pixel, so no atomics and the
// sum is deterministic.
#extension GL_GOOGLE_include_directive : require
#include "shared/preview.h"
#include "shared/ray.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { PreviewShadePush pc; };
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer PreviewMaterialArray { PreviewMaterial v[]; };

void main() {
    uint pixel = linearInvocationIndex();
    if (pixel >= pc.pixelCount) return;
    Hit hit = HitArray(pc.hits).v[pixel];
    vec3 radiance = pc.environment.rgb;
    if (hit.triangle != kHitMiss) {
        UintArray tris = UintArray(pc.triangles);
        uint i0 = tris.v[4 * hit.triangle + 0];
        uint i1 = tris.v[4 * hit.triangle + 1];
        uint i2 = tris.v[4 * hit.triangle + 2];
        Vec4Array normals = Vec4Array(pc.normals);
        float b1 = hit.barycentrics.x, b2 = hit.barycentrics.y;
        vec3 n = (1.0 - b1 - b2) * normals.v[i0].xyz + b1 * normals.v[i1].xyz + b2 * normals.v[i2].xyz;
        float len = length(n);
        vec3 toEye = -normalize(RayArray(pc.rays).v[pixel].directionTMax.xyz);
        float cosine = len > 0.0 ? abs(dot(n / len, toEye)) : 1.0;
        PreviewMaterial m = PreviewMaterialArray(pc.materials).v[UintArray(pc.triangleMaterials).v[hit.triangle]];
        radiance = m.emissive.rgb + m.baseColor.rgb * cosine;
    }
    Vec4Array image = Vec4Array(pc.image);
    image.v[pixel] += vec4(pc.sampleWeight * radiance, pc.sampleWeight);
}
