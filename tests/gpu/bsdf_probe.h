#pragma once
// tests/gpu/test_bsdf.cpp's device side and its analysis: BsdfProbe runs shaders/test/bsdf_probe.comp
// (bsdfSample, bsdfEvaluate and the sampling helpers on the device), the probe materials, the per-case
// analysis of a run (quadrature albedo, mean sample weight, per-sample consistency), host GGX integrals and
// the chi-square cases.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bsdf_probe.h"
#include "tests/gpu/bsdf_chi_square.h"

namespace rt::bsdftest {

struct Material {
    glm::vec3 baseColor{0.8f};
    float metallic = 0.0f;
    float roughness = 0.5f;
    float specular = 1.0f;
    glm::vec3 specularColor{1.0f};
    float transmission = 0.0f;
    float ior = 1.5f;
    bool thinWalled = false;

    gpu::BsdfProbeMaterial probe() const {
        gpu::BsdfProbeMaterial p{};
        p.baseColorMetallic = glm::vec4(baseColor, metallic);
        p.specularColorSpecular = glm::vec4(specularColor, specular);
        p.roughnessTransmissionIor = glm::vec4(roughness, transmission, ior, 0.0f);
        p.thinWalled = thinWalled ? 1u : 0u;
        return p;
    }
    // (n on wi's side / n on wo's side)^2 for refracted light: the radiance BTDF divides by it (Veach 1997,
    // section 5.2), so reflected + transmitted * this is the energy returned, at most 1 from either side.
    double transmittedEnergyScale(bool woInside) const {
        bool refracts = !thinWalled && ior >= 1.001f;
        double eta = refracts ? (woInside ? 1.0 / ior : double(ior)) : 1.0;
        return eta * eta;
    }
};

inline Material lambertian(glm::vec3 color) {
    Material m;
    m.baseColor = color;
    m.specular = 0.0f;
    return m;
}
inline Material dielectric(glm::vec3 color, float roughness) {
    Material m;
    m.baseColor = color;
    m.roughness = roughness;
    return m;
}
inline Material conductor(glm::vec3 color, float roughness) {
    Material m;
    m.baseColor = color;
    m.metallic = 1.0f;
    m.roughness = roughness;
    return m;
}
inline Material glass(float roughness, bool thinWalled, float ior = 1.5f) {
    Material m;
    m.baseColor = glm::vec3(1.0f);
    m.roughness = roughness;
    m.transmission = 1.0f;
    m.thinWalled = thinWalled;
    m.ior = ior;
    return m;
}

// The probe's seed for case i. lib/rng.glsl hashes (seed, i) from seed ^ (i + (seed << 6) + ...), so seeds
// that differ in low bits give the invocations 0..n of two cases nearly the same set of keys, only
// permuted: the same samples. Spreading the case number over all 32 bits keeps the cases independent.
inline uint32_t caseSeed(uint32_t i) {
    return (i + 1u) * 0x9E3779B9u;
}

// wo at `thetaDeg` from the normal (from below when `inside`), at an azimuth off every bin edge.
inline glm::vec3 viewDirection(double thetaDeg, bool inside) {
    double theta = thetaDeg * kPi / 180.0, phi = 0.6;
    return glm::vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                     (inside ? -1.0 : 1.0) * std::cos(theta));
}

class BsdfProbe {
public:
    explicit BsdfProbe(const Context& ctx)
        : ctx_(ctx),
          pipeline_(ctx, PipelineDesc{"test/bsdf_probe", 64, sizeof(gpu::BsdfProbePush)}),
          levelZero_(ctx, levelZeroQuadrature().directions.size() * sizeof(glm::vec4),
                     MemoryUsage::DeviceLocal, "test/bsdf-level0-directions") {
        levelZero_.upload(levelZeroQuadrature().directions);
    }

    // Integrals over each SphereBins bin of bsdfEvaluate's pdf and of its value f |cos wi|.
    struct BinIntegrals {
        std::vector<double> pdf;
        std::vector<glm::dvec3> value;
        int refinedBins = 0;  // bins integrated past level 0
    };
    struct Run {
        std::vector<gpu::BsdfProbeSample> samples;
        BinIntegrals bins;
    };

    // `sampleCount` samples and, if asked, the bin integrals: level 0 in the samples' submit, then one
    // submit per level of refinement.
    Run run(const Material& m, glm::vec3 wo, uint32_t sampleCount, uint32_t seed, bool integrate) {
        const SphereBins::Quadrature& zero = levelZeroQuadrature();
        uint32_t zeroCount = integrate ? uint32_t(zero.directions.size()) : 0u;
        Buffer samples(ctx_, std::max<uint64_t>(sampleCount, 1) * sizeof(gpu::BsdfProbeSample),
                       MemoryUsage::DeviceLocal, "test/bsdf-samples");
        Buffer values(ctx_, std::max<uint64_t>(zeroCount, 1) * sizeof(glm::vec4), MemoryUsage::DeviceLocal,
                      "test/bsdf-values");
        CommandRecorder rec(ctx_);
        rec.bind(pipeline_);
        if (sampleCount > 0)
            recordDispatch(rec, m, wo, gpu::kBsdfProbeModeSample, 0, samples, sampleCount, seed);
        if (zeroCount > 0)
            recordDispatch(rec, m, wo, gpu::kBsdfProbeModeEvaluate, levelZero_.address(), values, zeroCount,
                           seed);
        rec.submitAndWait();
        Run r;
        r.samples = samples.download<gpu::BsdfProbeSample>(sampleCount);
        if (!integrate) return r;

        r.bins.pdf.assign(SphereBins::kBinCount, 0.0);
        r.bins.value.assign(SphereBins::kBinCount, glm::dvec3(0.0));
        std::vector<glm::vec4> zeroValues = values.download<glm::vec4>(zeroCount);
        size_t perBin = zero.directions.size() / SphereBins::kBinCount;
        std::vector<int> refine;
        for (int bin = 0; bin < SphereBins::kBinCount; ++bin)
            if (!accept(r.bins, bin, zeroValues.data() + bin * perBin, zero.weights.data() + bin * perBin,
                        zero.coarseWeights.data() + bin * perBin, perBin))
                refine.push_back(bin);
        for (int level = 1; level <= SphereBins::kMaxLevel && !refine.empty(); ++level) {
            r.bins.refinedBins += level == 1 ? int(refine.size()) : 0;
            std::vector<SphereBins::Quadrature> quads;
            std::vector<glm::vec4> directions;
            for (int bin : refine) {
                quads.push_back(SphereBins::quadrature(bin, level));
                directions.insert(directions.end(), quads.back().directions.begin(),
                                  quads.back().directions.end());
            }
            std::vector<glm::vec4> got = evaluate(m, wo, directions);
            std::vector<int> still;
            size_t offset = 0;
            for (size_t i = 0; i < refine.size(); ++i) {
                const SphereBins::Quadrature& q = quads[i];
                size_t count = q.directions.size();
                bool last = level == SphereBins::kMaxLevel;
                if (!accept(r.bins, refine[i], got.data() + offset, q.weights.data(), q.coarseWeights.data(),
                            count) &&
                    !last)
                    still.push_back(refine[i]);
                offset += count;
            }
            refine = std::move(still);
        }
        return r;
    }

    std::vector<gpu::BsdfProbeHelpers> helpers(const Material& m, const std::vector<glm::vec4>& inputs,
                                               uint32_t seed) {
        uint32_t count = uint32_t(inputs.size() / 2);
        Buffer in(ctx_, inputs.size() * sizeof(glm::vec4), MemoryUsage::DeviceLocal,
                  "test/bsdf-helper-inputs");
        in.upload(inputs);
        Buffer out(ctx_, count * sizeof(gpu::BsdfProbeHelpers), MemoryUsage::DeviceLocal,
                   "test/bsdf-helpers");
        CommandRecorder rec(ctx_);
        rec.bind(pipeline_);
        recordDispatch(rec, m, glm::vec3(0.0f, 0.0f, 1.0f), gpu::kBsdfProbeModeHelpers, in.address(), out,
                       count, seed);
        rec.submitAndWait();
        return out.download<gpu::BsdfProbeHelpers>(count);
    }

private:
    // A bin's integrals from its nodes' values; true when the half grid agrees within the tolerance: 1e-6 in
    // probability (a quarter of a sample at 2^18 samples, for the half grid's error, which is about 16 times
    // the full grid's on a smooth integrand) and in f |cos| on every channel.
    static bool accept(BinIntegrals& out, int bin, const glm::vec4* values, const double* weights,
                       const double* coarseWeights, size_t count) {
        double pdf = 0.0, pdfCoarse = 0.0;
        glm::dvec3 value(0.0), valueCoarse(0.0);
        for (size_t i = 0; i < count; ++i) {
            pdf += weights[i] * values[i].w;
            pdfCoarse += coarseWeights[i] * values[i].w;
            value += weights[i] * glm::dvec3(glm::vec3(values[i]));
            valueCoarse += coarseWeights[i] * glm::dvec3(glm::vec3(values[i]));
        }
        out.pdf[bin] = pdf;
        out.value[bin] = value;
        glm::dvec3 valueError = glm::abs(value - valueCoarse);
        return std::abs(pdf - pdfCoarse) <= 1e-6 &&
               std::max({valueError.r, valueError.g, valueError.b}) <= 1e-6;
    }

    void recordDispatch(CommandRecorder& rec, const Material& m, glm::vec3 wo, uint32_t mode,
                        VkDeviceAddress directions, const Buffer& results, uint32_t count, uint32_t seed) {
        gpu::BsdfProbePush push{};
        push.material = m.probe();
        push.wo = glm::vec4(wo, 0.0f);
        push.directions = directions;
        push.results = results.address();
        push.count = count;
        push.mode = mode;
        push.seed = seed;
        rec.push(push);
        rec.dispatchThreads(count);
    }

    std::vector<glm::vec4> evaluate(const Material& m, glm::vec3 wo,
                                    const std::vector<glm::vec4>& directions) {
        uint32_t count = uint32_t(directions.size());
        Buffer in(ctx_, count * sizeof(glm::vec4), MemoryUsage::DeviceLocal, "test/bsdf-refined-directions");
        in.upload(directions);
        Buffer out(ctx_, count * sizeof(glm::vec4), MemoryUsage::DeviceLocal, "test/bsdf-refined-values");
        CommandRecorder rec(ctx_);
        rec.bind(pipeline_);
        recordDispatch(rec, m, wo, gpu::kBsdfProbeModeEvaluate, in.address(), out, count, 0);
        rec.submitAndWait();
        return out.download<glm::vec4>(count);
    }

    const Context& ctx_;
    ComputePipeline pipeline_;
    Buffer levelZero_;
};

// ---------------------------------------------------------------------------------------------------------
// One case: chi-square, sample consistency, albedo

inline bool isValid(const gpu::BsdfProbeSample& s) {
    return (s.flags & gpu::kBsdfProbeSampleValid) != 0;
}
inline bool isDelta(const gpu::BsdfProbeSample& s) {
    return (s.flags & gpu::kBsdfProbeSampleDelta) != 0;
}
inline double average(glm::dvec3 c) {
    return (c.r + c.g + c.b) / 3.0;
}

inline std::string formatColor(glm::dvec3 c) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.4f, %.4f, %.4f)", c.r, c.g, c.b);
    return text;
}

// Mean sample weight (weight times the indicator of the samples it counts) with its standard error.
struct WeightMean {
    glm::dvec3 sum{0.0}, sumSquares{0.0};
    void add(glm::dvec3 w) {
        sum += w;
        sumSquares += w * w;
    }
    glm::dvec3 mean(size_t n) const { return sum / double(n); }
    glm::dvec3 stdError(size_t n) const {
        glm::dvec3 m = mean(n);
        return glm::sqrt(glm::max(sumSquares / double(n) - m * m, glm::dvec3(0.0)) / double(n));
    }
};

struct CaseAnalysis {
    Chi2Result chi2;
    size_t sampleCount = 0;
    double pdfIntegral = 0.0;       // quadrature of the reported pdf over the sphere
    double nonDeltaFraction = 0.0;  // valid non-delta samples / all samples
    // Split by side of the surface (reflected = wi on wo's side): the non-delta lobes' f |cos| integrated
    // over the sphere, and the mean weights of non-delta and of delta samples.
    glm::dvec3 quadratureReflected{0.0}, quadratureTransmitted{0.0};
    WeightMean reflected, transmitted, deltaReflected, deltaTransmitted;
    int refinedBins = 0;      // bins the quadrature integrated past level 0
    size_t inconsistent = 0;  // non-delta samples whose weight or pdf disagree with bsdfEvaluate
    std::string firstInconsistent;

    glm::dvec3 quadrature() const { return quadratureReflected + quadratureTransmitted; }
    glm::dvec3 mean() const { return reflected.mean(sampleCount) + transmitted.mean(sampleCount); }
    glm::dvec3 stdError() const {
        glm::dvec3 r = reflected.stdError(sampleCount), t = transmitted.stdError(sampleCount);
        return glm::sqrt(r * r + t * t);
    }
    // Energy returned, delta lobes included: transmitted radiance counts times `transmittedScale`
    // (Material::transmittedEnergyScale). Non-delta lobes by quadrature, delta lobes by their mean weight.
    glm::dvec3 energy(double transmittedScale) const {
        return quadratureReflected + deltaReflected.mean(sampleCount) +
               (quadratureTransmitted + deltaTransmitted.mean(sampleCount)) * transmittedScale;
    }
    // The standard error of energy(): the delta lobes' means'.
    glm::dvec3 energyStdError(double transmittedScale) const {
        glm::dvec3 r = deltaReflected.stdError(sampleCount);
        glm::dvec3 t = deltaTransmitted.stdError(sampleCount) * transmittedScale;
        return glm::sqrt(r * r + t * t);
    }
};

inline CaseAnalysis analyze(const BsdfProbe::Run& run, glm::vec3 wo) {
    CaseAnalysis a;
    size_t n = run.samples.size();
    a.sampleCount = n;
    std::vector<double> observed(SphereBins::kBinCount, 0.0);
    size_t nonDelta = 0;
    for (size_t i = 0; i < n; ++i) {
        const gpu::BsdfProbeSample& s = run.samples[i];
        if (!isValid(s)) continue;
        glm::vec3 wi(s.wiPdf);
        glm::dvec3 weight(glm::vec3(s.weight));
        bool transmits = wi.z * wo.z < 0.0f;
        if (isDelta(s)) {
            (transmits ? a.deltaTransmitted : a.deltaReflected).add(weight);
            continue;
        }
        ++nonDelta;
        observed[SphereBins::binOf(wi)] += 1.0;
        (transmits ? a.transmitted : a.reflected).add(weight);
        // The weight is f |cos| / pdf of the whole mixture, and the pdf is what bsdfEvaluate reports.
        float pdf = s.wiPdf.w, evalPdf = s.evaluated.w;
        glm::vec3 value(s.evaluated), predicted = glm::vec3(s.weight) * pdf;
        float valueScale = std::max({value.r, value.g, value.b, 1e-6f});
        bool consistent =
            std::isfinite(pdf) && pdf > 0.0f && std::abs(pdf - evalPdf) <= 1e-4f * evalPdf &&
            std::abs(glm::length(wi) - 1.0f) < 1e-4f &&
            glm::all(glm::greaterThanEqual(glm::vec3(s.weight), glm::vec3(0.0f))) &&
            glm::all(glm::lessThanEqual(glm::abs(predicted - value), glm::vec3(2e-4f * valueScale)));
        if (!consistent && a.inconsistent++ == 0) {
            std::ostringstream text;
            text << "sample " << i << ": wi (" << wi.x << ", " << wi.y << ", " << wi.z << ") pdf " << pdf
                 << " weight " << formatColor(glm::dvec3(glm::vec3(s.weight))) << ", but bsdfEvaluate gives "
                 << formatColor(glm::dvec3(value)) << " with pdf " << evalPdf;
            a.firstInconsistent = text.str();
        }
    }
    a.nonDeltaFraction = double(nonDelta) / double(n);

    std::vector<double> expected(SphereBins::kBinCount, 0.0);
    for (int bin = 0; bin < SphereBins::kBinCount; ++bin) {
        expected[bin] = run.bins.pdf[bin] * double(n);
        a.pdfIntegral += run.bins.pdf[bin];
        bool transmitted = SphereBins::belowPlane(bin) != (wo.z < 0.0f);
        (transmitted ? a.quadratureTransmitted : a.quadratureReflected) += run.bins.value[bin];
    }
    a.refinedBins = run.bins.refinedBins;
    a.chi2 = chiSquare(observed, expected, SphereBins::describe);
    return a;
}

// ---------------------------------------------------------------------------------------------------------
// Host reference: GGX single scattering

// Smith's Lambda for GGX (Heitz 2014, eq. 72), mu > 0.
inline double ggxLambda(double mu, double alpha) {
    double tan2 = (1.0 - mu * mu) / (mu * mu);
    return 0.5 * (std::sqrt(1.0 + alpha * alpha * tan2) - 1.0);
}
inline double ggxD(double cosThetaM, double alpha) {
    double c2 = cosThetaM * cosThetaM, a2 = alpha * alpha;
    double d = c2 * (a2 - 1.0) + 1.0;
    return a2 / (kPi * d * d);
}

// The directional albedo of a GGX conductor with F = 1 for wo at cosine mu, i.e. 1 minus GGX's
// single-scattering energy loss (Heitz et al. 2016, "Multiple-Scattering Microfacet BSDFs with the Smith
// Model", fig. 1): the integral over microfacet normals m of D(m) G2(wo, wi) (wo.m) / mu, wi the mirror of
// wo about m (d wi = 4 (wo.m) d m), with the height-correlated G2. Simpson in (theta_m, phi_m) in double:
// another domain, another grid and another precision than the device's quadrature in wi. With
// `normalizationOnly` it integrates D(m) cos(theta_m) instead, which is 1 for any alpha.
inline double ggxHostIntegral(double mu, double alpha, bool normalizationOnly = false) {
    constexpr int kThetaSteps = 2048, kPhiSteps = 256;  // phi over [0, pi], mirrored: wo lies in phi = 0
    glm::dvec3 wo(std::sqrt(1.0 - mu * mu), 0.0, mu);
    double hTheta = 0.5 * kPi / kThetaSteps, hPhi = kPi / kPhiSteps;
    auto simpson = [](int i, int steps) { return (i == 0 || i == steps) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0); };
    double total = 0.0;
    for (int j = 0; j <= kThetaSteps; ++j) {
        double theta = j * hTheta;
        double rowWeight = simpson(j, kThetaSteps) * std::sin(theta);
        if (rowWeight == 0.0) continue;
        double d = ggxD(std::cos(theta), alpha);
        double row = 0.0;
        for (int k = 0; k <= kPhiSteps; ++k) {
            double phi = k * hPhi;
            glm::dvec3 m(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
            double value;
            if (normalizationOnly) {
                value = d * m.z;
            } else {
                double cosWoM = glm::dot(wo, m);
                glm::dvec3 wi = 2.0 * cosWoM * m - wo;
                if (cosWoM <= 0.0 || wi.z <= 0.0) continue;
                double g2 = 1.0 / (1.0 + ggxLambda(mu, alpha) + ggxLambda(wi.z, alpha));
                value = d * g2 * cosWoM / mu;
            }
            row += simpson(k, kPhiSteps) * value;
        }
        total += rowWeight * row;
    }
    return 2.0 * total * (hTheta / 3.0) * (hPhi / 3.0);
}

// Schlick's Fresnel of KHR_materials_specular's dielectric layer at the cosine `cosOutside` in the rarer
// medium: F0 = min(((ior - 1) / (ior + 1))^2 specularColor, 1) specular, F90 = specular.
inline glm::dvec3 dielectricFresnel(const Material& m, double cosOutside) {
    double r = (m.ior - 1.0) / (m.ior + 1.0);
    glm::dvec3 f0 = glm::min(r * r * glm::dvec3(m.specularColor), glm::dvec3(1.0)) * double(m.specular);
    return f0 + (double(m.specular) - f0) * std::pow(1.0 - cosOutside, 5.0);
}

// ---------------------------------------------------------------------------------------------------------
// Cases

struct BsdfCase {
    std::string name;
    Material material;
    double thetaDeg;
    bool inside = false;  // wo below the surface (inside a refractive volume, or the back of a thin wall)
};

inline std::string describe(const BsdfCase& c) {
    char text[160];
    std::snprintf(text, sizeof text, "%s, wo at %.0f deg %s", c.name.c_str(), c.thetaDeg,
                  c.inside ? "from inside" : "from outside");
    return text;
}

// Every lobe and mixture the chi-square test covers, each at several wo including grazing ones.
inline std::vector<BsdfCase> chiSquareCases() {
    std::vector<BsdfCase> cases;
    auto add = [&](const std::string& name, const Material& m, std::initializer_list<double> angles,
                   bool inside = false) {
        for (double a : angles) cases.push_back({name, m, a, inside});
    };
    add("lambertian (specular 0)", lambertian({0.8f, 0.6f, 0.4f}), {10, 50, 85});
    add("rough dielectric r=0.3", dielectric({0.5f, 0.3f, 0.2f}, 0.3f), {10, 50, 85});
    add("rough dielectric r=0.7", dielectric({0.5f, 0.3f, 0.2f}, 0.7f), {10, 50, 85});
    add("rough conductor r=0.3", conductor({0.95f, 0.64f, 0.54f}, 0.3f), {10, 50, 85, 88});
    add("rough conductor r=0.6", conductor({0.95f, 0.64f, 0.54f}, 0.6f), {10, 50, 85});
    add("rough conductor r=1.0", conductor({0.95f, 0.64f, 0.54f}, 1.0f), {10, 50, 85});
    Material blend = conductor({0.9f, 0.8f, 0.3f}, 0.5f);
    blend.metallic = 0.5f;
    add("metallic 0.5 blend r=0.5", blend, {10, 50, 85});
    Material tinted = dielectric({0.2f, 0.4f, 0.6f}, 0.5f);
    tinted.specular = 0.7f;
    tinted.specularColor = {1.0f, 0.5f, 2.0f};
    tinted.ior = 1.8f;
    add("specular 0.7, specularColor (1, 0.5, 2), ior 1.8", tinted, {50});
    Material smoothDielectric = dielectric({0.5f, 0.3f, 0.2f}, 0.0f);
    add("smooth dielectric (delta layer over diffuse)", smoothDielectric, {50});
    Material thin = glass(0.4f, /*thinWalled=*/true);
    thin.baseColor = {0.9f, 0.9f, 0.7f};
    add("rough thin-walled transmission r=0.4", thin, {10, 50, 85});
    add("rough thin-walled transmission r=0.4", thin, {50}, /*inside=*/true);
    add("rough refraction r=0.4", glass(0.4f, false), {10, 50, 85});
    // 35 deg is inside the critical cone (41.8 deg), 60 deg past it.
    add("rough refraction r=0.4", glass(0.4f, false), {10, 35, 60}, /*inside=*/true);
    add("rough refraction r=0.8", glass(0.8f, false), {50});
    add("rough refraction r=0.8", glass(0.8f, false), {50}, /*inside=*/true);
    Material half = glass(0.5f, false, 1.33f);
    half.baseColor = {0.7f, 0.9f, 0.8f};
    half.transmission = 0.5f;
    half.specularColor = {1.0f, 0.9f, 0.8f};
    add("transmission 0.5 over diffuse, ior 1.33, r=0.5", half, {50});
    add("transmission 0.5 over diffuse, ior 1.33, r=0.5", half, {50}, /*inside=*/true);
    Material halfThinSmooth = glass(0.0f, true);
    halfThinSmooth.transmission = 0.5f;
    add("smooth thin-walled transmission 0.5 over diffuse", halfThinSmooth, {50});
    return cases;
}

constexpr size_t kHelperChi2Tests = 3;  // cosine hemisphere, uniform sphere, uniform triangle

}  // namespace rt::bsdftest
