#version 460
// Shades each primary hit with a unit-radiance "eye light" at the camera (base colour times |cos| between
// the shading normal and the view direction) plus the material's emission; misses see the environment.
// Accumulates weight * radiance into the image: one thread per pixel, so no atomics and the sum is
// deterministic. Every input is a texel fetch (shared/preview.h has the sets); on lavapipe the buffer-
// reference loads they replace were loops over the lanes, 21 per pixel, and the pass took as long as
// tracing the rays.
#extension GL_GOOGLE_include_directive : require
#include "shared/preview.h"
#include "shared/ray.h"
#include "lib/common.glsl"
#include "lib/geometry_texels.glsl"

layout(set = 1, binding = 0) uniform usamplerBuffer shadeRays;  // two texels per ray (engine/trace/ray_buffer.h)
layout(set = 2, binding = 0) uniform usamplerBuffer shadeHits;
layout(set = 2, binding = 1) uniform samplerBuffer shadeNormals;
layout(set = 2, binding = 2) uniform usamplerBuffer shadeTriangleMaterials;
layout(set = 2, binding = 3) uniform samplerBuffer shadeMaterials;
layout(set = 2, binding = 4) uniform samplerBuffer shadeImage;

layout(push_constant, scalar) uniform Push { PreviewShadePush pc; };

void main() {
    uint pixel = linearInvocationIndex();
    if (pixel >= pc.pixelCount) return;
    uvec4 hit = texelFetch(shadeHits, int(pixel));  // t, triangle, barycentrics
    uint triangle = hit.y;
    vec3 radiance = pc.environment.rgb;
    if (triangle != kHitMiss) {
        uvec3 v = geometryTriangle(triangle);
        float b1 = uintBitsToFloat(hit.z), b2 = uintBitsToFloat(hit.w);
        vec3 n = (1.0 - b1 - b2) * texelFetch(shadeNormals, int(v.x)).xyz +
                 b1 * texelFetch(shadeNormals, int(v.y)).xyz + b2 * texelFetch(shadeNormals, int(v.z)).xyz;
        float len = length(n);
        vec3 dir = uintBitsToFloat(texelFetch(shadeRays, int(2u * pixel + 1u)).xyz);  // directionTMax
        vec3 toEye = -normalize(dir);
        float cosine = len > 0.0 ? abs(dot(n / len, toEye)) : 1.0;
        int material = int(texelFetch(shadeTriangleMaterials, int(triangle)).x);
        vec3 baseColor = texelFetch(shadeMaterials, 2 * material).rgb;
        vec3 emissive = texelFetch(shadeMaterials, 2 * material + 1).rgb;
        radiance = emissive + baseColor * cosine;
    }
    vec4 sum = texelFetch(shadeImage, int(pixel)) + vec4(pc.sampleWeight * radiance, pc.sampleWeight);
    // The image is written by address: two 64-bit words, so llvmpipe runs two store loops, not four.
    uvec4 bits = floatBitsToUint(sum);
    Uint64Array image = Uint64Array(pc.image);
    image.v[2u * pixel] = packUint2x32(bits.xy);
    image.v[2u * pixel + 1u] = packUint2x32(bits.zw);
}
