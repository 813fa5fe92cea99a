#version 460
// Wavefront "shade" (shared/pt.h), one invocation per entry of the extension queue just traced:
//  - a miss adds the environment's radiance, weighted against the light choice by MIS;
//  - a hit adds the surface's emission (MIS against the light choice when a BSDF sample found it), then,
//    unless the path is at its last bounce: samples one light (next-event estimation) and queues its
//    shadow ray with the contribution it carries if unoccluded (MIS against the BSDF); samples the BSDF;
//    plays Russian roulette from frame.rouletteFromBounce on; and queues the extension ray.
// Multiple importance sampling with the power heuristic (Veach 1997, chapter 9); the light choice is
// Walker's alias table over power (engine/scene/light_tables.h). Shading normals: the BSDF is evaluated in
// the frame of the (normal-mapped) shading normal, bent towards the viewer when it faces away, and a
// direction on the wrong side of the *geometric* surface for its lobe (reflection below, transmission
// above) is refused, so light never leaks through geometry.
// Single-sided materials: the front (counter-clockwise) side is the surface; the back reflects and emits
// nothing and absorbs the path, as pbrt's and Mitsuba's one-sided BSDFs and area lights do. Double-sided
// materials shade both sides alike. Transmissive volumes (transmission > 0, not thin-walled) are one
// dielectric interface on both sides: the back is the inside.
// Contract: reads the queue's rays (set 1), slots and hits [0, count); reads and writes the path state of
// those slots; appends to the next extension queue and to the shadow queue (subgroup-aggregated atomics:
// the order of entries is not fixed, their content is).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/pt.h"
#include "shared/ray.h"
#include "lib/common.glsl"
#include "lib/pt_scene.glsl"
// The lobes the scene has no material for compile away (shared/pt.h, kPtFeature*).
#define BSDF_MICROFACET ptHas(kPtFeatureMicrofacet)
#define BSDF_TRANSMISSION ptHas(kPtFeatureTransmission)
#include "lib/bsdf.glsl"
#include "lib/ray_offset.glsl"

layout(set = 1, binding = 0) uniform usamplerBuffer shadeRays;  // two texels per ray (RayBuffer)
layout(push_constant, scalar) uniform Push { PtPush pc; };
#include "lib/pt_path.glsl"

struct ShadingFrame {
    vec3 t, b, n;
};
vec3 toLocal(ShadingFrame f, vec3 v) { return vec3(dot(v, f.t), dot(v, f.b), dot(v, f.n)); }
vec3 toWorld(ShadingFrame f, vec3 v) { return v.x * f.t + v.y * f.b + v.z * f.n; }

// The material's BSDF inputs at a surface point (glTF metallic-roughness with KHR_materials_specular,
// _transmission and _ior), and the normal-mapped shading normal.
BsdfParams materialAt(PtSurface s, out vec3 shadingNormal) {
    uint m = s.material;
    vec4 base = ptMaterialTexel(m, 0u);
    vec4 t2 = ptMaterialTexel(m, 2u);
    vec4 t3 = ptMaterialTexel(m, 3u);
    vec4 t4 = ptMaterialTexel(m, 4u);
    uint flags = floatBitsToUint(t4.y);
    BsdfParams p;
    p.baseColor = base.rgb * s.color.rgb * ptSampleSlot(m, kPtSlotBaseColor, s.uv01, vec4(1.0)).rgb;
    vec4 mr = ptSampleSlot(m, kPtSlotMetallicRoughness, s.uv01, vec4(1.0));
    p.metallic = clamp(t2.x * mr.b, 0.0, 1.0);
    p.roughness = clamp(t2.y * mr.g, 0.0, 1.0);
    p.ior = t2.w;
    p.specular = t3.w * ptSampleSlot(m, kPtSlotSpecular, s.uv01, vec4(1.0)).a;
    p.specularColor = t3.rgb * ptSampleSlot(m, kPtSlotSpecularColor, s.uv01, vec4(1.0)).rgb;
    p.transmission = t4.x * ptSampleSlot(m, kPtSlotTransmission, s.uv01, vec4(1.0)).r;
    p.thinWalled = (flags & kPtMaterialThinWalled) != 0u;
    if (!ptHas(kPtFeatureTransmission)) p.transmission = 0.0;
    if (!ptHas(kPtFeatureMicrofacet)) {
        p.metallic = 0.0;
        p.specular = 0.0;
    }

    shadingNormal = s.shadingNormal;
    if (!ptHas(kPtFeatureNormalMaps)) return p;
    vec4 normalTexel = ptSampleSlot(m, kPtSlotNormal, s.uv01, vec4(0.5, 0.5, 1.0, 1.0));
    vec3 tangent = s.tangent.xyz - shadingNormal * dot(shadingNormal, s.tangent.xyz);
    float tangentLength = length(tangent);
    if (normalTexel.xyz != vec3(0.5, 0.5, 1.0) && tangentLength > 1e-8) {
        tangent /= tangentLength;
        vec3 bitangent = cross(shadingNormal, tangent) * s.tangent.w;
        vec3 tn = normalTexel.xyz * 2.0 - 1.0;
        tn.xy *= t2.z;  // normalScale
        vec3 mapped = tn.x * tangent + tn.y * bitangent + tn.z * shadingNormal;
        float len = length(mapped);
        if (len > 1e-8) shadingNormal = mapped / len;
    }
    return p;
}

void main() {
    uint i = linearInvocationIndex();
    uint current = pc.bounce & 1u, next = current ^ 1u;
    uint count = ptCounters[current == 0u ? kPtCounterQueue0 : kPtCounterQueue1];
    bool live = i < count;
    // Every lane reaches the appends below (subgroup operations), so inactive lanes only skip work.
    uint slot = 0u, pixel = 0u, sampleIndex = 0u;
    vec4 throughput = vec4(0.0), radiance = vec4(0.0);
    Ray ray = Ray(vec4(0.0), vec4(0.0, 0.0, 1.0, 0.0));
    Hit hit = Hit(0.0, kHitMiss, vec2(0.0));
    if (live) {
        slot = (current == 0u ? texelFetch(ptQueueSlotTexels0, int(i)) : texelFetch(ptQueueSlotTexels1, int(i))).x;
        ptPathOf(pc, slot, pixel, sampleIndex);
        throughput = texelFetch(ptThroughputTexels, int(slot));
        radiance = texelFetch(ptRadianceTexels, int(slot));
        ray = Ray(uintBitsToFloat(texelFetch(shadeRays, int(2u * i))),
                  uintBitsToFloat(texelFetch(shadeRays, int(2u * i + 1u))));
        uvec4 h = texelFetch(ptHitTexels, int(i));
        hit = Hit(uintBitsToFloat(h.x), h.y, uintBitsToFloat(h.zw));
    }
    bool nee = ptHas(kPtFeatureNee);
    bool firstHit = pc.bounce == 0u;
    bool aovs = firstHit && ptHas(kPtFeatureAovs);
    float lastPdf = throughput.w;  // < 0: camera ray or delta lobe, nothing to weigh against
    vec3 dir = normalize(ray.directionTMax.xyz);
    vec3 beta = throughput.rgb;

    bool extend = false, shadow = false;
    Ray nextRay = ray, shadowRay = ray;
    vec3 shadowContribution = vec3(0.0);
    float nextPdf = -1.0;

    if (live && hit.triangle == kHitMiss) {
        vec3 le = ptEnvironmentRadiance(dir);
        float weight = 1.0;
        if (nee && lastPdf >= 0.0 && ptHas(kPtFeatureEnvLight)) {
            float envPmf = ptLightTexel(frame.envMapSize.z, 0u).z;
            weight = powerHeuristic(lastPdf, envPmf * ptEnvironmentPdf(dir));
        }
        radiance.rgb += beta * le * weight;
        if (aovs) {
            ptStoreVec4(frame.aovAlbedo, slot, vec4(clamp(le, 0.0, 1.0), 0.0));
            ptStoreVec4(frame.aovNormalDepth, slot, vec4(0.0, 0.0, 0.0, kPtInf));
        }
    } else if (live) {
        PtSurface s = ptSurface(hit.triangle, hit.barycentrics);
        uint flags = ptMaterialFlags(s.material);
        vec3 wo = -dir;
        bool front = dot(s.geometricNormal, wo) > 0.0;
        bool doubleSided = (flags & kPtMaterialDoubleSided) != 0u;
        vec3 shadingNormal;
        BsdfParams params = materialAt(s, shadingNormal);
        bool volume = ptHas(kPtFeatureTransmission) && params.transmission > 0.0 && !params.thinWalled;
        vec3 ng = s.geometricNormal;
        // Which side is shaded: the viewer's for double-sided surfaces, always the front for volumes (whose
        // back is the inside), and nothing at all on the back of a single-sided surface.
        bool visible = front || doubleSided || volume;
        if (!front && doubleSided && !volume) {
            ng = -ng;
            shadingNormal = -shadingNormal;
        }
        if (visible && (front || doubleSided) && (flags & kPtMaterialEmissive) != 0u) {
            vec3 le = ptEmission(s.material, s.uv01);
            if (le != vec3(0.0)) {
                float weight = 1.0;
                if (nee && lastPdf >= 0.0 && ptHas(kPtFeatureEmitters)) {
                    float cosLight = abs(dot(s.geometricNormal, wo));
                    float dist = hit.t * length(ray.directionTMax.xyz);
                    float lightPdf = cosLight > 0.0 && s.area > 0.0
                                         ? ptTriangleLightPmf(hit.triangle) * dist * dist / (cosLight * s.area)
                                         : 0.0;
                    weight = powerHeuristic(lastPdf, lightPdf);
                }
                radiance.rgb += beta * le * weight;
            }
        }
        bool unlit = ptHas(kPtFeatureUnlit) && (flags & kPtMaterialUnlit) != 0u;
        if (visible && unlit) radiance.rgb += beta * params.baseColor;  // KHR_materials_unlit: base colour, no light
        // The side of wo: +1 when the viewer is on ng's side. For volumes seen from inside, -1.
        float woSide = dot(ng, wo) >= 0.0 ? 1.0 : -1.0;
        // Bend a shading normal that faces away from the viewer until it faces it slightly.
        float cosShading = dot(shadingNormal, wo) * woSide;
        if (cosShading < 0.01) shadingNormal = normalize(shadingNormal + (0.01 - cosShading) * woSide * wo);
        ShadingFrame f;
        f.n = shadingNormal;
        orthonormalBasis(f.n, f.t, f.b);
        vec3 woLocal = toLocal(f, wo);

        if (aovs) {
            vec3 albedo = visible ? (unlit ? params.baseColor : bsdfAlbedo(params)) : vec3(0.0);
            float depth = dot(s.position - frame.cameraOrigin.xyz, frame.cameraForward.xyz);
            ptStoreVec4(frame.aovAlbedo, slot, vec4(albedo, 0.0));
            ptStoreVec4(frame.aovNormalDepth, slot, vec4(shadingNormal * woSide, depth));
        }

        bool continues = visible && !unlit && pc.bounce < frame.maxDepth;
        if (continues && nee) {
            vec3 u = vec3(ptRandom(pixel, sampleIndex, ptDimension(pc.bounce, kPtDimLightChoice)),
                          ptRandom(pixel, sampleIndex, ptDimension(pc.bounce, kPtDimLightPoint)),
                          ptRandom(pixel, sampleIndex, ptDimension(pc.bounce, kPtDimLightPoint + 1u)));
            PtLightSample ls = ptSampleLight(s.position, u);
            float wiSide = dot(ls.direction, ng);
            if (ls.pdf > 0.0 && ls.value != vec3(0.0) && wiSide != 0.0) {
                float bsdfPdf;
                vec3 wiLocal = toLocal(f, ls.direction);
                vec3 value = bsdfEvaluate(params, woLocal, wiLocal, bsdfPdf);
                // Reflection must stay on the viewer's geometric side, transmission must cross it.
                bool reflects = sign(wiLocal.z) == sign(woLocal.z);
                bool sideOk = reflects == (wiSide * woSide > 0.0);
                float weight = ls.isDelta ? 1.0 : powerHeuristic(ls.pdf, bsdfPdf);
                shadowContribution = beta * value * ls.value * (weight / ls.pdf);
                if (sideOk && shadowContribution != vec3(0.0)) {
                    vec3 origin = offsetRayOrigin(s.position, wiSide > 0.0 ? ng : -ng);
                    if (isinf(ls.distance)) {
                        shadowRay = Ray(vec4(origin, 0.0), vec4(ls.direction, kPtInf));
                    } else {
                        // To a point just off the light (area lights) or at it (point lights): tMax = 1.
                        vec3 target = ls.lightPoint;
                        if (ls.isArea)
                            target = offsetRayOrigin(ls.lightPoint, dot(ls.lightNormal, ls.direction) < 0.0
                                                                         ? ls.lightNormal
                                                                         : -ls.lightNormal);
                        shadowRay = Ray(vec4(origin, 0.0), vec4(target - origin, 1.0));
                    }
                    shadow = true;
                }
            }
        }
        if (continues) {
            vec3 u = vec3(ptRandom(pixel, sampleIndex, ptDimension(pc.bounce, kPtDimBsdf)),
                          ptRandom(pixel, sampleIndex, ptDimension(pc.bounce, kPtDimBsdf + 1u)),
                          ptRandom(pixel, sampleIndex, ptDimension(pc.bounce, kPtDimBsdf + 2u)));
            BsdfSample bs = bsdfSample(params, woLocal, u);
            vec3 wi = toWorld(f, bs.wi);
            float wiSide = dot(wi, ng);
            bool reflects = sign(bs.wi.z) == sign(woLocal.z);
            bool sideOk = wiSide != 0.0 && reflects == (wiSide * woSide > 0.0);
            if (bs.valid && sideOk) {
                beta *= bs.weight;
                nextPdf = bs.isDelta ? -1.0 : bs.pdf;
                bool survives = true;
                if (pc.bounce >= frame.rouletteFromBounce) {
                    float q = min(max(beta.r, max(beta.g, beta.b)), 1.0);
                    survives = ptRandom(pixel, sampleIndex, ptDimension(pc.bounce, kPtDimRoulette)) < q;
                    beta /= max(q, 1e-30);
                }
                if (survives && beta != vec3(0.0)) {
                    nextRay = Ray(vec4(offsetRayOrigin(s.position, wiSide > 0.0 ? ng : -ng), 0.0), vec4(wi, kPtInf));
                    extend = true;
                }
            }
        }
    }
    if (live) ptStoreVec4(frame.radiance, slot, radiance);

    uint shadowIndex = ptAppend(kPtCounterShadow, shadow);
    if (shadow) {
        storeRayWords(frame.shadowRays, shadowIndex, shadowRay);
        UintArray(frame.shadowSlots).v[shadowIndex] = slot;
        ptStoreVec4(frame.shadowContribution, shadowIndex, vec4(shadowContribution, 0.0));
    }
    uint nextIndex = ptAppend(next == 0u ? kPtCounterQueue0 : kPtCounterQueue1, extend);
    if (extend) {
        storeRayWords(ptQueueRays(next), nextIndex, nextRay);
        UintArray(ptQueueSlots(next)).v[nextIndex] = slot;
        ptStoreVec4(frame.throughput, slot, vec4(beta, nextPdf));
    }
}
