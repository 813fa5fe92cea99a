#version 460
// Camera rays for a batch of paths (wavefront "generate", shared/pt.h): slot i holds frame path
// firstPath + i, its ray through a jittered point of its pixel (random dimensions 0 and 1), and fresh path
// state. Contract: writes queue 0's rays and slots [0, pathCount), throughput, radiance and the AOVs of
// every slot, and sets queue 0's length to pathCount.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_basic : require
#include "shared/pt.h"
#include "lib/common.glsl"
#include "lib/pt_scene.glsl"

layout(push_constant, scalar) uniform Push { PtPush pc; };
#include "lib/pt_path.glsl"

void main() {
    uint slot = linearInvocationIndex();
    if (slot == 0u) UintArray(frame.counters).v[kPtCounterQueue0] = pc.pathCount;
    if (slot >= pc.pathCount) return;
    uint pixel, sampleIndex;
    ptPathOf(pc, slot, pixel, sampleIndex);
    uint x = pixel % frame.width, y = pixel / frame.width;
    float jx = randomUnit(pixel, sampleIndex, 0u, frame.seed);
    float jy = randomUnit(pixel, sampleIndex, 1u, frame.seed);
    float u = 2.0 * (float(x) + jx) / float(frame.width) - 1.0;
    float v = 1.0 - 2.0 * (float(y) + jy) / float(frame.height);
    vec3 dir = normalize(frame.cameraForward.xyz + u * frame.cameraRight.xyz + v * frame.cameraUp.xyz);
    storeRayWords(frame.queueRays0, slot, Ray(vec4(frame.cameraOrigin.xyz, 0.0), vec4(dir, kPtInf)));
    UintArray(frame.queueSlots0).v[slot] = slot;
    ptStoreVec4(frame.throughput, slot, vec4(1.0, 1.0, 1.0, -1.0));  // pdf < 0: nothing to weigh against
    ptStoreVec4(frame.radiance, slot, vec4(0.0));
    if (ptHas(kPtFeatureAovs)) {
        ptStoreVec4(frame.aovAlbedo, slot, vec4(0.0));
        ptStoreVec4(frame.aovNormalDepth, slot, vec4(0.0, 0.0, 0.0, kPtInf));
    }
}
