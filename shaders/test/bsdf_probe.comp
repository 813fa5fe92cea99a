#version 460
// Test kernel (tests/gpu/test_bsdf.cpp): runs lib/bsdf.glsl and lib/sampling.glsl for one material and one
// wo per dispatch, in the mode that shared/bsdf_probe.h describes: samples (with bsdfEvaluate at each
// sampled direction, so the host can compare weight and pdf with it), bsdfEvaluate on a host-chosen set of
// directions (the quadrature behind the chi-square and albedo tests), or the sampling helpers.
#extension GL_GOOGLE_include_directive : require
#include "shared/bsdf_probe.h"
#include "lib/common.glsl"
#include "lib/rng.glsl"
#include "lib/sampling.glsl"
#include "lib/bsdf.glsl"

layout(push_constant, scalar) uniform Push { BsdfProbePush pc; };

layout(buffer_reference, scalar, buffer_reference_align = 16) buffer BsdfProbeSamples {
    BsdfProbeSample v[];
};
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer BsdfProbeHelpersArray {
    BsdfProbeHelpers v[];
};

BsdfParams probeMaterial() {
    BsdfParams m;
    m.baseColor = pc.material.baseColorMetallic.rgb;
    m.metallic = pc.material.baseColorMetallic.a;
    m.roughness = pc.material.roughnessTransmissionIor.x;
    m.specular = pc.material.specularColorSpecular.a;
    m.specularColor = pc.material.specularColorSpecular.rgb;
    m.transmission = pc.material.roughnessTransmissionIor.y;
    m.ior = pc.material.roughnessTransmissionIor.z;
    m.thinWalled = pc.material.thinWalled != 0u;
    return m;
}

void main() {
    uint i = linearInvocationIndex();
    if (i >= pc.count) return;
    BsdfParams m = probeMaterial();
    vec3 wo = pc.wo.xyz;
    if (pc.mode == kBsdfProbeModeSample) {
        vec3 u = vec3(randomUnit(i, 0u, 0u, pc.seed), randomUnit(i, 0u, 1u, pc.seed),
                      randomUnit(i, 0u, 2u, pc.seed));
        BsdfSample s = bsdfSample(m, wo, u);
        float pdf = 0.0;
        vec3 value = s.valid ? bsdfEvaluate(m, wo, s.wi, pdf) : vec3(0.0);
        BsdfProbeSample record;
        record.wiPdf = vec4(s.wi, s.pdf);
        record.weight = vec4(s.weight, 0.0);
        record.evaluated = vec4(value, pdf);
        record.flags = (s.valid ? kBsdfProbeSampleValid : 0u) | (s.isDelta ? kBsdfProbeSampleDelta : 0u);
        record.pad0 = record.pad1 = record.pad2 = 0u;
        BsdfProbeSamples(pc.results).v[i] = record;
    } else if (pc.mode == kBsdfProbeModeEvaluate) {
        vec3 wi = Vec4Array(pc.directions).v[i].xyz;
        float pdf;
        vec3 value = bsdfEvaluate(m, wo, wi, pdf);
        Vec4Array(pc.results).v[i] = vec4(value, pdf);
    } else {
        vec4 n = Vec4Array(pc.directions).v[2u * i];
        vec4 pdfs = Vec4Array(pc.directions).v[2u * i + 1u];
        vec2 u = vec2(randomUnit(i, 0u, 0u, pc.seed), randomUnit(i, 0u, 1u, pc.seed));
        BsdfProbeHelpers record;
        vec3 t, b;
        orthonormalBasis(n.xyz, t, b);
        record.tangent = vec4(t, 0.0);
        record.bitangent = vec4(b, 0.0);
        vec3 c = sampleCosineHemisphere(u);
        record.cosineSample = vec4(c, cosineHemispherePdf(c.z));
        record.sphereSample = vec4(sampleUniformSphere(u), 0.0);
        record.triangleSample = vec4(sampleUniformTriangle(u), powerHeuristic(pdfs.x, pdfs.y), 0.0);
        record.albedo = vec4(bsdfAlbedo(m), 0.0);
        BsdfProbeHelpersArray(pc.results).v[i] = record;
    }
}
