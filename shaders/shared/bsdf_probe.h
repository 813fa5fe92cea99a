// Layouts of the BSDF probe kernel (shaders/test/bsdf_probe.comp, tests/gpu/test_bsdf.cpp), which runs
// lib/bsdf.glsl and lib/sampling.glsl on the device for the statistical tests on the host.
#ifndef RT_SHARED_BSDF_PROBE_H
#define RT_SHARED_BSDF_PROBE_H
#include "prelude.h"

RT_GPU_BEGIN

// What one dispatch computes, per invocation i < count:
RT_GPU_CONST kBsdfProbeModeSample = 0;    // results = BsdfProbeSample from u = randomUnit(i, 0, 0..2, seed)
RT_GPU_CONST kBsdfProbeModeEvaluate = 1;  // results = vec4(bsdfEvaluate(wo, directions[i].xyz), pdf)
RT_GPU_CONST kBsdfProbeModeHelpers = 2;   // results = BsdfProbeHelpers from directions[2i], [2i + 1]

// BsdfProbeSample::flags bits.
RT_GPU_CONST kBsdfProbeSampleValid = 1u;
RT_GPU_CONST kBsdfProbeSampleDelta = 2u;

// BsdfParams spelled out in vec4s (no vec3 or bool in buffers).
struct BsdfProbeMaterial {
    vec4 baseColorMetallic;         // rgb baseColor, a metallic
    vec4 specularColorSpecular;     // rgb specularColor, a specular
    vec4 roughnessTransmissionIor;  // x roughness, y transmission, z ior, w unused
    uint thinWalled;                // 0 or 1
    uint pad0, pad1, pad2;
};

struct BsdfProbePush {
    BsdfProbeMaterial material;
    vec4 wo;                     // xyz: unit direction towards the viewer, local frame
    RtDeviceAddress directions;  // vec4 array read by the evaluate and helpers modes; 0 for sampling
    RtDeviceAddress results;     // written: `count` records of the mode's type
    uint count;
    uint mode;  // kBsdfProbeMode*
    uint seed;
    uint pad0;
};

struct BsdfProbeSample {
    vec4 wiPdf;      // xyz bsdfSample's wi, w its pdf
    vec4 weight;     // rgb its weight, w 0
    vec4 evaluated;  // rgb bsdfEvaluate(wo, wi), w its pdf
    uint flags;      // kBsdfProbeSample* bits: valid, isDelta
    uint pad0, pad1, pad2;
};

// directions[2i] = a unit normal for the basis, directions[2i + 1] = (fPdf, gPdf, -, -) for the heuristic;
// the sampling helpers take u = randomUnit(i, 0, 0..1, seed).
struct BsdfProbeHelpers {
    vec4 tangent;         // xyz orthonormalBasis t
    vec4 bitangent;       // xyz orthonormalBasis b
    vec4 cosineSample;    // xyz sampleCosineHemisphere(u), w cosineHemispherePdf(z)
    vec4 sphereSample;    // xyz sampleUniformSphere(u)
    vec4 triangleSample;  // xy sampleUniformTriangle(u), z powerHeuristic(fPdf, gPdf), w 0
    vec4 albedo;          // rgb bsdfAlbedo(material), w 0
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::BsdfProbeMaterial) == 64);
static_assert(sizeof(rt::gpu::BsdfProbePush) == 112);
static_assert(sizeof(rt::gpu::BsdfProbeSample) == 64);
static_assert(sizeof(rt::gpu::BsdfProbeHelpers) == 96);
#endif
#endif
