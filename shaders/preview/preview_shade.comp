#version 460
// Shades each primary hit with a unit-radiance "eye light" at the camera (base colour times |cos| between
// the shading normal and the view direction) plus the material's emission; misses see the environment. Accumulates weight * radiance into the image: one thread per pixel, so no atomics and the
// sum is deterministic.
#extension GL_GOOGLE_include_directive : require
#include "shared/preview.h"
#include "shared/ray.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { PreviewShadePush pc; };
// Every read and write moves 64-bit words: llvmpipe runs each component of a buffer access as its own
// loop over the lanes, so a pixel costs 21 such loops instead of 38.
vec4 loadVec4Words(Uint64Array a, uint i) {
    return uintBitsToFloat(uvec4(unpackUint2x32(a.v[2u * i]), unpackUint2x32(a.v[2u * i + 1u])));
}
vec3 loadVec3Words(Uint64Array a, uint i) {
    return vec3(uintBitsToFloat(unpackUint2x32(a.v[2u * i])), uintBitsToFloat(unpackUint2x32(a.v[2u * i + 1u]).x));
}

void main() {
    uint pixel = linearInvocationIndex();
    if (pixel >= pc.pixelCount) return;
    Uint64Array hitWords = Uint64Array(pc.hits);
    uvec2 tTriangle = unpackUint2x32(hitWords.v[2u * pixel]);
    vec2 bary = uintBitsToFloat(unpackUint2x32(hitWords.v[2u * pixel + 1u]));
    uint triangle = tTriangle.y;
    vec3 radiance = pc.environment.rgb;
    if (triangle != kHitMiss) {
        Uint64Array tris = Uint64Array(pc.triangles);
        uvec2 i01 = unpackUint2x32(tris.v[2u * triangle]);
        uint i2 = unpackUint2x32(tris.v[2u * triangle + 1u]).x;
        Uint64Array normals = Uint64Array(pc.normals);
        float b1 = bary.x, b2 = bary.y;
        vec3 n = (1.0 - b1 - b2) * loadVec3Words(normals, i01.x) + b1 * loadVec3Words(normals, i01.y) +
                 b2 * loadVec3Words(normals, i2);
        float len = length(n);
        // The ray's direction is words 2 and 3 of its 4 (shared/ray.h).
        Uint64Array rayWords = Uint64Array(pc.rays);
        vec3 dir = vec3(uintBitsToFloat(unpackUint2x32(rayWords.v[4u * pixel + 2u])),
                        uintBitsToFloat(unpackUint2x32(rayWords.v[4u * pixel + 3u]).x));
        vec3 toEye = -normalize(dir);
        float cosine = len > 0.0 ? abs(dot(n / len, toEye)) : 1.0;
        uint material = UintArray(pc.triangleMaterials).v[triangle];
        Uint64Array materials = Uint64Array(pc.materials);  // PreviewMaterial: baseColor, emissive
        vec3 baseColor = loadVec3Words(materials, 2u * material);
        vec3 emissive = loadVec3Words(materials, 2u * material + 1u);
        radiance = emissive + baseColor * cosine;
    }
    Uint64Array image = Uint64Array(pc.image);
    vec4 sum = loadVec4Words(image, pixel) + vec4(pc.sampleWeight * radiance, pc.sampleWeight);
    uvec4 bits = floatBitsToUint(sum);
    image.v[2u * pixel] = packUint2x32(bits.xy);
    image.v[2u * pixel + 1u] = packUint2x32(bits.zw);
}
