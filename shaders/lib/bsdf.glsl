// The glTF 2.0 metallic-roughness BSDF (the specification's Appendix B, "BRDF implementation") with
// KHR_materials_specular, KHR_materials_ior and KHR_materials_transmission, for the path tracer:
//
//   dielectric = fresnel_mix(F0 = min(((ior - 1) / (ior + 1))^2 * specularColor, 1) * specular,
//                            F90 = specular,
//                            base  = mix(Lambert(baseColor), baseColor * specular BTDF, transmission),
//                            layer = GGX specular BRDF)
//   metal      = GGX specular BRDF * Schlick(F0 = baseColor, F90 = 1)
//   material   = mix(dielectric, metal, metallic)
//
// fresnel_mix(F, base, layer) = F * layer + (1 - max(F.r, F.g, F.b)) * base, with Schlick's Fresnel F at the
// microfacet normal (KHR_materials_specular, "Implementation"). The microfacet lobes follow it: the layer's
// reflection and the base's transmission share each microfacet, F to one and 1 - F to the other, so they
// never sum past 1. The Lambertian base does not: weighted by 1 - F(wo.h), as the text has it, it gains
// energy at grazing wo, where the layer reflects much while the half vectors of most diffuse directions see
// little Fresnel (a white base's directional albedo reaches 1.29 at 85 degrees and 1.35 at 89 for
// roughness 0.3, by host quadrature). Here the Lambertian is seen through the layer on both sides,
// (1 - max F(wo.z)) (1 - max F(wi.z)), the coupling of Shirley et al. 1997, "A Practitioners' Assessment of
// Light Reflection Models", with Schlick's F and without their renormalization of the wi side (21/20
// there): renormalized, the sum with the layer still gains up to 0.13% (roughness 0.3, wo at 53 degrees),
// because the layer's reflectance averaged over a lobe exceeds F(wo.z). The white base's albedo is then
// 0.92 at normal incidence and 0.68 at 85 degrees (roughness 0.3); its diffuse part at normal incidence is
// (1 - F0) (1 - F0 - (1 - F0) / 21) = 0.88 of the base colour for F0 = 0.04, where glTF's form gives 0.96.
// specular = 0 leaves an exact Lambertian.
//
// The microfacet lobes use GGX (Walter et al. 2007, "Microfacet Models for Refraction through Rough
// Surfaces") with Smith's height-correlated masking-shadowing G2 = 1 / (1 + Lambda(wo) + Lambda(wi)) (Heitz
// 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs"; used for transmission as
// well, as pbrt-v4 does), sampled through their visible normals (Dupuy and Benyoub 2023, "Sampling Visible
// GGX Normals with Spherical Caps"), so a sample's weight is G2 / G1(wo) times its colour over its choice
// probability.
//
// The specular BTDF is, for a thin-walled surface (no KHR_materials_volume), the GGX lobe mirrored through
// the surface plane (KHR_materials_transmission's BTDF: light passes without bending); otherwise Walter et
// al.'s rough dielectric BTDF with refraction by ior, in its radiance form (divided by eta^2, Veach 1997,
// section 5.2): radiance entering glass grows by ior^2 and shrinks by as much on the way out.
//
// Conventions. Directions are unit vectors in the local shading frame (z = shading normal): wo towards the
// viewer, wi towards the light. wo.z < 0 means the viewer is behind the surface: for a non-thin-walled
// material that is inside the volume, so the relative ior inverts; every other material is mirrored through
// its plane, which equals the caller flipping the frame (opaque materials are flipped by the caller).
// Reflection has wo.z and wi.z on the same side, transmission on opposite sides; directions in the plane
// (z = 0) scatter nothing.
//
// Choices that the glTF text leaves open:
// - alpha = roughness^2 below kBsdfSmoothAlpha is perfectly smooth: the microfacet lobes become delta
//   lobes (pbrt-v4's threshold for "effectively smooth"), which bsdfEvaluate does not see.
// - Schlick's approximation holds for the cosine in the rarer medium. Seen from inside a refractive
//   volume, the Fresnel term therefore uses the cosine of the refracted direction outside, and is 1 past
//   the critical angle (total internal reflection). The base's share of the energy, 1 - specular at total
//   internal reflection, has no direction to go and is absorbed.
// - An ior within 1e-3 of 1 bends nothing measurable, and a rough BTDF there has no generalized half vector;
//   such a volume transmits like a thin wall.
#ifndef RT_LIB_BSDF_GLSL
#define RT_LIB_BSDF_GLSL

#include "lib/sampling.glsl"

// Compile-time lobe switches. A pass whose scene has no material with a microfacet lobe (every material
// Lambertian: specular 0, not metallic) or none that transmits defines these false (or as a specialization
// constant expression) before including this file, and those lobes compile away: on lavapipe code that no
// lane takes still costs its masked instructions.
#ifndef BSDF_MICROFACET
#define BSDF_MICROFACET true
#endif
#ifndef BSDF_TRANSMISSION
#define BSDF_TRANSMISSION true
#endif

struct BsdfParams {
    vec3 baseColor;      // linear, already times textures and vertex colour
    float metallic;      // [0, 1]
    float roughness;     // perceptual, [0, 1]; alpha = roughness^2
    float specular;      // KHR_materials_specular specularFactor (x texture A); 0 = purely Lambertian
                         // dielectric
    vec3 specularColor;  // KHR_materials_specular specularColorFactor (x texture); may exceed 1
    float transmission;  // KHR_materials_transmission, [0, 1]
    float ior;           // KHR_materials_ior, default 1.5
    bool thinWalled;     // true: no KHR_materials_volume, light passes without bending
};

struct BsdfSample {
    vec3 wi;        // unit, local frame
    vec3 weight;    // f * |wi.z| / pdf (for a delta lobe: its reflectance or transmittance / its choice
                    // probability)
    float pdf;      // solid angle; for a delta lobe, the lobe's choice probability, and isDelta = true
    bool isDelta;
    bool valid;     // false: absorbed / no direction (the path ends)
};

// Below this alpha the microfacet lobes are delta lobes. 1e-3 is pbrt-v4's "effectively smooth" bound; the
// GGX density there peaks at 1 / (pi alpha^2) = 3e5, well inside float range.
const float kBsdfSmoothAlpha = 1e-3;
// A refractive ior closer to 1 than this transmits like a thin wall (see the header).
const float kBsdfMinRefractiveIorStep = 1e-3;

float bsdfMaxComponent(vec3 c) { return max(c.r, max(c.g, c.b)); }
float bsdfAverage(vec3 c) { return (c.r + c.g + c.b) * (1.0 / 3.0); }

// (1 - c)^5 of Schlick's approximation.
float schlickWeight(float cosTheta) {
    float m = clamp(1.0 - cosTheta, 0.0, 1.0);
    float m2 = m * m;
    return m2 * m2 * m;
}

// GGX normal distribution D(m) for a microfacet normal m with m.z > 0, written as 1 / (pi a^2 d^2) with
// d = (x^2 + y^2) / a^2 + z^2, which loses nothing near the peak of a nearly smooth surface.
float ggxD(vec3 m, float alpha) {
    float a2 = alpha * alpha;
    float d = (m.x * m.x + m.y * m.y) / a2 + m.z * m.z;
    return 1.0 / (kSamplingPi * a2 * d * d);
}

// sqrt(a^2 + (1 - a^2) cos^2): with it Smith's Lambda for GGX is (s / |cos| - 1) / 2 (Heitz 2014), and
// G1 = 2 |cos| / (|cos| + s) and G2 below need no division by a cosine that may be 0.
float ggxSmithTerm(float absCos, float alpha) {
    float a2 = alpha * alpha;
    return sqrt(a2 + (1.0 - a2) * absCos * absCos);
}

// A microfacet normal distributed as the visible normals seen from wo (wo.z > 0), D_wo(m) =
// G1(wo) max(0, wo.m) D(m) / wo.z: Dupuy and Benyoub 2023 (in the stretched configuration, a spherical cap
// replaces Heitz 2018's projected half disk; same distribution, fewer operations).
vec3 sampleGgxVisibleNormal(vec3 wo, float alpha, vec2 u) {
    vec3 woStd = normalize(vec3(alpha * wo.xy, wo.z));
    float phi = 2.0 * kSamplingPi * u.x;
    float z = (1.0 - u.y) * (1.0 + woStd.z) - woStd.z;
    float sinTheta = sqrt(clamp(1.0 - z * z, 0.0, 1.0));
    vec3 hStd = vec3(sinTheta * cos(phi), sinTheta * sin(phi), z) + woStd;
    return normalize(vec3(alpha * hStd.xy, max(hStd.z, 0.0)));
}

// The material at one shading point, reduced to what every direction needs. The frame is flipped so that
// wo.z > 0; `eta` is n(wi's side) / n(wo's side) for transmission (1 without bending).
struct BsdfSetup {
    vec3 baseColor;
    float metallic;
    float alpha;
    bool isSmooth;             // alpha < kBsdfSmoothAlpha: delta lobes
    bool refracts;             // the BTDF bends by eta (non-thin-walled, ior not 1)
    float eta;
    vec3 dielectricF0;         // KHR_materials_specular's dielectric_f0
    float dielectricF90;       // ... and dielectric_f90
    float diffuseWeight;       // (1 - metallic) (1 - transmission)
    float transmissionWeight;  // (1 - metallic) transmission
};

BsdfSetup bsdfSetup(BsdfParams m, bool woInFront) {
    BsdfSetup s;
    s.baseColor = clamp(m.baseColor, vec3(0.0), vec3(1.0));
    s.metallic = clamp(m.metallic, 0.0, 1.0);
    float roughness = clamp(m.roughness, 0.0, 1.0);
    s.alpha = roughness * roughness;
    s.isSmooth = s.alpha < kBsdfSmoothAlpha;
    float refractiveIor = max(m.ior, 1.0);
    s.refracts = !m.thinWalled && refractiveIor >= 1.0 + kBsdfMinRefractiveIorStep;
    s.eta = s.refracts ? (woInFront ? refractiveIor : 1.0 / refractiveIor) : 1.0;
    // KHR_materials_ior's F0 with outside_ior = 1 (ior = 0, the specular-glossiness conversion, gives
    // F0 = 1); the product with specularColor is clamped before specular scales it (KHR_materials_specular).
    float iorF0 = (m.ior - 1.0) / (m.ior + 1.0);
    float specular = clamp(m.specular, 0.0, 1.0);
    s.dielectricF0 = min(iorF0 * iorF0 * max(m.specularColor, vec3(0.0)), vec3(1.0)) * specular;
    s.dielectricF90 = specular;
    float transmission = clamp(m.transmission, 0.0, 1.0);
    s.diffuseWeight = (1.0 - s.metallic) * (1.0 - transmission);
    s.transmissionWeight = (1.0 - s.metallic) * transmission;
    return s;
}

// The cosine that Schlick's approximation takes for a microfacet at cosine c to wo: c itself unless wo is
// inside a refractive volume, then the refracted direction's cosine outside, 0 past the critical angle
// (where Schlick's value becomes F90, the limit at the critical angle). `tir` reports the latter.
float fresnelCosine(BsdfSetup s, float c, out bool tir) {
    tir = false;
    if (s.eta >= 1.0) return c;
    float sin2Outside = (1.0 - c * c) / (s.eta * s.eta);
    tir = sin2Outside >= 1.0;
    return tir ? 0.0 : sqrt(1.0 - sin2Outside);
}

// The dielectric layer's Fresnel colour at a microfacet at cosine c to wo.
vec3 dielectricFresnel(BsdfSetup s, float c, out bool tir) {
    float w = schlickWeight(fresnelCosine(s, c, tir));
    return s.dielectricF0 + (s.dielectricF90 - s.dielectricF0) * w;
}

// Colours of the microfacet lobes at a microfacet at cosine c to wo: `reflection` multiplies the GGX BRDF
// (dielectric layer and metal), `transmission` the BTDF (the base's transmitted share, tinted by the base
// colour; 0 at total internal reflection). `pReflect` and `pTransmit` are the probabilities with which
// bsdfSample picks either once it has drawn this microfacet (their colours' averages, normalized).
void microfacetLobes(BsdfSetup s, float c, out vec3 reflection, out vec3 transmission, out float pReflect,
                     out float pTransmit) {
    bool tir;
    vec3 fDielectric = dielectricFresnel(s, c, tir);
    vec3 fConductor = s.baseColor + (1.0 - s.baseColor) * schlickWeight(c);
    reflection = mix(fDielectric, fConductor, s.metallic);
    transmission = tir ? vec3(0.0)
                       : s.transmissionWeight * (1.0 - bsdfMaxComponent(fDielectric)) * s.baseColor;
    float r = bsdfAverage(reflection);
    float t = bsdfAverage(transmission);
    float sum = r + t;
    pReflect = sum > 0.0 ? r / sum : 0.0;
    pTransmit = sum > 0.0 ? t / sum : 0.0;
}

// The diffuse base's share of the light on one side of the surface, at the macro normal's cosine c: it
// passes the dielectric layer with 1 - max(F(c)).
float diffuseTransmittance(BsdfSetup s, float c) {
    bool tir;
    return 1.0 - bsdfMaxComponent(dielectricFresnel(s, c, tir));
}

// The one-sample mixture's first choice, from wo alone: the diffuse lobe with pDiffuse, the microfacet
// lobes with pMicrofacet (both 0 when the material scatters nothing). Weights are the lobes' albedos,
// roughly: Fresnel at the macro normal, and for the diffuse lobe Schlick's hemispherical average of the
// wi side, F0 + (F90 - F0) / 21. Past the critical angle the transmitted weight keeps 1 - F90, since rough
// microfacets still transmit there.
void lobeChoice(BsdfSetup s, float cosWo, out float pDiffuse, out float pMicrofacet) {
    bool tir;
    vec3 fDielectric = dielectricFresnel(s, cosWo, tir);
    float base = (1.0 - bsdfMaxComponent(fDielectric)) * bsdfAverage(s.baseColor);
    vec3 fConductor = s.baseColor + (1.0 - s.baseColor) * schlickWeight(cosWo);
    vec3 fAverage = s.dielectricF0 + (s.dielectricF90 - s.dielectricF0) * (1.0 / 21.0);
    float diffuse = s.diffuseWeight * base * (1.0 - bsdfMaxComponent(fAverage));
    float microfacet = bsdfAverage(mix(fDielectric, fConductor, s.metallic)) + s.transmissionWeight * base;
    float sum = diffuse + microfacet;
    pDiffuse = sum > 0.0 ? diffuse / sum : 0.0;
    pMicrofacet = sum > 0.0 ? microfacet / sum : 0.0;
}

// bsdfEvaluate in the flipped frame (wo.z > 0).
vec3 bsdfEvaluateFront(BsdfSetup s, vec3 wo, vec3 wi, out float pdf) {
    pdf = 0.0;
    if (!(wo.z > 0.0) || wi.z == 0.0) return vec3(0.0);
    float pDiffuse, pMicrofacet;
    lobeChoice(s, wo.z, pDiffuse, pMicrofacet);
    float absCosWi = abs(wi.z);
    float smithWo = ggxSmithTerm(wo.z, s.alpha);
    float smithWi = ggxSmithTerm(absCosWi, s.alpha);
    // f |cos wi| = colour D G2 / (4 cos wo) = colour D |cos wi| / (2 (smithWo |cos wi| + smithWi cos wo)),
    // and the visible-normal pdf of the reflected direction is G1(wo) D / (4 cos wo)
    // = D / (2 (cos wo + smithWo)).
    float g2Term = 0.5 * absCosWi / (smithWo * absCosWi + smithWi * wo.z);
    float vndfTerm = 0.5 / (wo.z + smithWo);
    vec3 reflection, transmission;
    float pReflect, pTransmit;
    if (wi.z > 0.0) {
        float base = diffuseTransmittance(s, wo.z) * diffuseTransmittance(s, wi.z);
        vec3 value = s.diffuseWeight * base * s.baseColor * (wi.z / kSamplingPi);
        pdf = pDiffuse * cosineHemispherePdf(wi.z);
        if (BSDF_MICROFACET && !s.isSmooth) {
            vec3 h = normalize(wo + wi);
            microfacetLobes(s, dot(wo, h), reflection, transmission, pReflect, pTransmit);
            float d = ggxD(h, s.alpha);
            value += reflection * (d * g2Term);
            pdf += pMicrofacet * pReflect * d * vndfTerm;
        }
        return value;
    }
    if (!BSDF_TRANSMISSION || !BSDF_MICROFACET || s.isSmooth) return vec3(0.0);
    if (!s.refracts) {
        // Thin wall: the reflection lobe of the mirrored direction.
        vec3 h = normalize(wo + vec3(wi.xy, -wi.z));
        microfacetLobes(s, dot(wo, h), reflection, transmission, pReflect, pTransmit);
        float d = ggxD(h, s.alpha);
        pdf = pMicrofacet * pTransmit * d * vndfTerm;
        return transmission * (d * g2Term);
    }
    // Refraction (Walter et al. 2007's BTDF with its generalized half vector h ~ wo + eta wi, in the form of
    // pbrt-v4's DielectricBxDF):
    //   f |cos wi| = colour D G2 |wi.h| (wo.h) / (cos wo (wi.h + wo.h / eta)^2) / eta^2,
    //   pdf = D_wo(h) |dh/dwi| = D_wo(h) |wi.h| / (wi.h + wo.h / eta)^2.
    vec3 h = wo + s.eta * wi;
    if (dot(h, h) == 0.0) return vec3(0.0);
    h = normalize(h);
    if (h.z < 0.0) h = -h;
    float cosWoH = dot(wo, h);
    float cosWiH = dot(wi, h);
    if (!(cosWoH > 0.0) || !(cosWiH < 0.0)) return vec3(0.0);  // the microfacet faces away from one side
    microfacetLobes(s, cosWoH, reflection, transmission, pReflect, pTransmit);
    float denom = cosWiH + cosWoH / s.eta;
    float jacobian = -cosWiH / (denom * denom);
    float d = ggxD(h, s.alpha);
    // D_wo(h) = G1(wo) (wo.h) D / cos wo = 4 (wo.h) D vndfTerm, and G2 / cos wo = 4 g2Term.
    pdf = pMicrofacet * pTransmit * (4.0 * cosWoH * d * vndfTerm) * jacobian;
    return transmission * (4.0 * d * g2Term * cosWoH * jacobian / (s.eta * s.eta));
}

// f(wo, wi) * |wi.z| of the non-delta lobes; pdf = the solid-angle pdf with which bsdfSample returns wi
// (0 where it never does). Delta lobes evaluate to 0.
vec3 bsdfEvaluate(BsdfParams m, vec3 wo, vec3 wi, out float pdf) {
    float side = wo.z < 0.0 ? -1.0 : 1.0;
    BsdfSetup s = bsdfSetup(m, side > 0.0);
    return bsdfEvaluateFront(s, vec3(wo.xy, side * wo.z), vec3(wi.xy, side * wi.z), pdf);
}

// One direction from the one-sample mixture: u.z picks the diffuse lobe or the microfacet lobes (lobeChoice);
// for the latter, u.xy draws a visible normal and the rest of u.z picks reflection or transmission through
// it (microfacetLobes). A non-delta sample's weight and pdf come from bsdfEvaluate, so both are those of the
// whole mixture and agree with it exactly.
BsdfSample bsdfSample(BsdfParams m, vec3 wo, vec3 u) {
    BsdfSample result;
    result.wi = vec3(0.0, 0.0, 1.0);
    result.weight = vec3(0.0);
    result.pdf = 0.0;
    result.isDelta = false;
    result.valid = false;
    float side = wo.z < 0.0 ? -1.0 : 1.0;
    vec3 o = vec3(wo.xy, side * wo.z);
    if (!(o.z > 0.0)) return result;
    BsdfSetup s = bsdfSetup(m, side > 0.0);
    float pDiffuse, pMicrofacet;
    lobeChoice(s, o.z, pDiffuse, pMicrofacet);
    vec3 wi;
    // A lobe whose probability is 0 is never chosen, even where pDiffuse = d / (d + 0) comes out a rounding
    // below 1 (a fast division) and u.z lands above it.
    bool diffuse = !BSDF_MICROFACET || (pDiffuse > 0.0 && (u.z < pDiffuse || !(pMicrofacet > 0.0)));
    if (diffuse) {
        wi = sampleCosineHemisphere(u.xy);
        if (!BSDF_MICROFACET && !(pDiffuse > 0.0)) return result;
    } else {
        if (!(pMicrofacet > 0.0)) return result;
        float uLobe = (u.z - pDiffuse) / pMicrofacet;
        vec3 h = s.isSmooth ? vec3(0.0, 0.0, 1.0) : sampleGgxVisibleNormal(o, s.alpha, u.xy);
        float c = dot(o, h);
        if (!(c > 0.0)) return result;
        vec3 reflection, transmission;
        float pReflect, pTransmit;
        microfacetLobes(s, c, reflection, transmission, pReflect, pTransmit);
        // Transmission takes the rest of [0, 1), pTransmit = 1 - pReflect up to rounding.
        bool reflects = uLobe < pReflect || !(pTransmit > 0.0);
        if (!((reflects ? pReflect : pTransmit) > 0.0)) return result;
        float choice = pMicrofacet * (reflects ? pReflect : pTransmit);
        wi = reflect(-o, h);
        if (!BSDF_TRANSMISSION && !reflects) return result;
        if (!reflects) wi = s.refracts ? refract(-o, h, 1.0 / s.eta) : vec3(wi.xy, -wi.z);
        if (reflects ? !(wi.z > 0.0) : !(wi.z < 0.0)) return result;  // below the horizon, or no refraction
        if (s.isSmooth) {
            result.wi = vec3(wi.xy, side * wi.z);
            result.weight = (reflects ? reflection : transmission / (s.eta * s.eta)) / choice;
            result.pdf = choice;
            result.isDelta = true;
            result.valid = true;
            return result;
        }
    }
    float pdf;
    vec3 value = bsdfEvaluateFront(s, o, wi, pdf);
    if (!(pdf > 0.0)) return result;
    result.wi = vec3(wi.xy, side * wi.z);
    result.weight = value / pdf;
    result.pdf = pdf;
    result.valid = true;
    return result;
}

// The colour a denoiser's albedo feature expects at a first hit (Intel Open Image Denoise: the diffuse
// colour of matte surfaces, the reflectance of metals, the tint of glass): the material at normal
// incidence, the dielectric layer's F0 over the base colour it lets through, blended with the metal's F0,
// which is the base colour. Lambertian gives its base colour, clear glass white.
vec3 bsdfAlbedo(BsdfParams m) {
    BsdfSetup s = bsdfSetup(m, true);
    vec3 dielectric = s.dielectricF0 + (1.0 - bsdfMaxComponent(s.dielectricF0)) * s.baseColor;
    return mix(dielectric, s.baseColor, s.metallic);
}

#endif
