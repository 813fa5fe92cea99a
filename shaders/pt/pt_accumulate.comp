#version 460
// Wavefront "accumulate": adds the batch's finished paths to the film, one invocation per pixel that the
// batch touches, each summing its own pixel's paths in slot order (paths of one pixel are pixelCount
// slots apart). No float atomics: a pixel's sum depends only on which paths the batch holds, never on the
// order in which rays finished. A path whose radiance is NaN or infinite is dropped and counted
// (kPtCounterNonFinite); the film's w counts the samples kept, which pt_resolve divides by.
// Contract: invocations j < min(pixelCount, pathCount); reads radiance and AOVs of the batch's slots;
// read-modify-writes film[pixel] for pixel = (firstPath + j) mod pixelCount.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/pt.h"
#include "lib/common.glsl"
#include "lib/pt_scene.glsl"

layout(push_constant, scalar) uniform Push { PtPush pc; };
#include "lib/pt_path.glsl"

void main() {
    uint j = linearInvocationIndex();
    if (j >= min(frame.pixelCount, pc.pathCount)) return;
    uint pixel, sampleIndex;
    ptPathOf(pc, j, pixel, sampleIndex);
    bool aovs = ptHas(kPtFeatureAovs);
    vec3 sum = vec3(0.0), albedo = vec3(0.0), normal = vec3(0.0);
    float kept = 0.0, depth = kPtInf;
    uint dropped = 0u;
    // At most batchCapacity / pixelCount iterations: the renderer bounds that well below lavapipe's
    // 65535-iteration loop limit.
    for (uint slot = j; slot < pc.pathCount; slot += frame.pixelCount) {
        vec3 r = texelFetch(ptRadianceTexels, int(slot)).rgb;
        if (any(isnan(r)) || any(isinf(r))) {
            ++dropped;
        } else {
            sum += r;
            kept += 1.0;
        }
        if (aovs) {
            albedo += texelFetch(ptAovAlbedoTexels, int(slot)).rgb;
            vec4 nd = texelFetch(ptAovNormalDepthTexels, int(slot));
            normal += nd.xyz;
            depth = min(depth, nd.w);
        }
    }
    vec4 film = ptLoadVec4(frame.film, pixel);
    ptStoreVec4(frame.film, pixel, film + vec4(sum, kept));
    if (aovs) {
        vec4 a = ptLoadVec4(frame.filmAlbedo, pixel);
        ptStoreVec4(frame.filmAlbedo, pixel, vec4(a.rgb + albedo, a.w));
        // The film's depth starts as 0 (buffer fill), which stands for "nothing hit yet": a hit's depth is > 0.
        vec4 nd = ptLoadVec4(frame.filmNormalDepth, pixel);
        ptStoreVec4(frame.filmNormalDepth, pixel, vec4(nd.xyz + normal, nd.w == 0.0 ? depth : min(nd.w, depth)));
    }
    if (dropped > 0u) atomicAdd(UintArray(frame.counters).v[kPtCounterNonFinite], dropped);
}
