// The path tracer's material model (shaders/lib/bsdf.glsl) and sampling helpers (shaders/lib/sampling.glsl),
// run on the device by shaders/test/bsdf_probe.comp and judged here:
// - chi-square goodness of fit of bsdfSample's directions against the pdf bsdfEvaluate reports, in the
//   style of Mitsuba 3's chi2 test: bins in (cos theta, phi) over the whole sphere, expected counts by
//   quadrature of the pdf on a fine grid evaluated on the device, bins under 5 expected pooled, and a
//   Sidak-corrected significance of 0.01 over every chi-square test in this file;
// - each sample's weight and pdf against bsdfEvaluate at its own direction;
// - directional albedo <= 1 by quadrature of bsdfEvaluate and by the mean sample weight, which agree within
//   the mean's noise; the white furnace of a rough conductor with F0 = 1 against a host integral of GGX's
//   single-scattering albedo; a Lambertian's exact albedo; smooth glass's Fresnel split.
#include <gtest/gtest.h>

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
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSignificance = 0.01;
constexpr uint32_t kSampleCount = 1u << 18;

// ---------------------------------------------------------------------------------------------------------
// Statistics

// Q(a, x) = Gamma(a, x) / Gamma(a), so that the chi-square survival function with k degrees of freedom is
// Q(k / 2, stat / 2). Below x = a + 1 the power series of P = 1 - Q converges fast (Abramowitz and Stegun
// 6.5.29), above it the continued fraction of Q (6.5.31), evaluated by the modified Lentz method.
double regularizedGammaQ(double a, double x) {
    if (x <= 0.0) return 1.0;
    double logPrefix = a * std::log(x) - x - std::lgamma(a);
    if (x < a + 1.0) {
        double term = 1.0 / a;
        double sum = term;
        for (int n = 1; n < 100000 && term > sum * 1e-16; ++n) {
            term *= x / (a + n);
            sum += term;
        }
        return std::clamp(1.0 - sum * std::exp(logPrefix), 0.0, 1.0);
    }
    constexpr double kTiny = 1e-300;
    double b = x + 1.0 - a;
    double c = 1.0 / kTiny;
    double d = 1.0 / b;
    double h = d;
    for (int i = 1; i < 100000; ++i) {
        double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < kTiny) d = kTiny;
        c = b + an / c;
        if (std::abs(c) < kTiny) c = kTiny;
        d = 1.0 / d;
        double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1.0) < 1e-15) break;
    }
    return std::clamp(std::exp(logPrefix) * h, 0.0, 1.0);
}

double chi2PValue(double stat, int dof) {
    return regularizedGammaQ(0.5 * dof, 0.5 * stat);
}

// Every chi-square test below is one of this many (the BSDF cases plus the three helper tests); each rejects
// at the Sidak-corrected level, so that the whole file wrongly rejects a correct sampler with probability
// kSignificance.
double sidakThreshold(size_t testCount) {
    return 1.0 - std::pow(1.0 - kSignificance, 1.0 / double(testCount));
}

struct Chi2Result {
    double stat = 0.0;
    int dof = 0;
    double pValue = 1.0;
    std::string failure;  // samples in bins the pdf says are empty
    std::string worstBins;
};

// Pearson's statistic over bins with their observed and expected counts, after sorting by expected count
// and pooling bins below 5 expected until the pool reaches 5 (Mitsuba 3's chi2 test does the same).
// `describeBin` names a bin for the report of the worst ones.
template <class Describe>
Chi2Result chiSquare(const std::vector<double>& observed, const std::vector<double>& expected,
                     Describe describeBin) {
    Chi2Result r;
    std::vector<size_t> order(observed.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
    std::vector<std::pair<double, size_t>> contributions;
    double poolObserved = 0.0, poolExpected = 0.0;
    int emptyWithSamples = 0;
    for (size_t i : order) {
        if (expected[i] <= 0.0) {
            if (observed[i] > 0.0 && emptyWithSamples++ < 3)
                r.failure += describeBin(i) + ": " + std::to_string(int64_t(observed[i])) +
                             " samples where the pdf integrates to 0; ";
            continue;
        }
        if (expected[i] < 5.0) {
            poolObserved += observed[i];
            poolExpected += expected[i];
            if (poolExpected >= 5.0) {
                r.stat += (poolObserved - poolExpected) * (poolObserved - poolExpected) / poolExpected;
                ++r.dof;
                poolObserved = poolExpected = 0.0;
            }
            continue;
        }
        double c = (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
        contributions.emplace_back(c, i);
        r.stat += c;
        ++r.dof;
    }
    if (poolExpected > 0.0) {
        r.stat += (poolObserved - poolExpected) * (poolObserved - poolExpected) / poolExpected;
        ++r.dof;
    }
    r.dof -= 1;
    r.pValue = r.dof > 0 ? chi2PValue(r.stat, r.dof) : 1.0;
    std::sort(contributions.rbegin(), contributions.rend());
    std::ostringstream worst;
    for (size_t k = 0; k < std::min<size_t>(5, contributions.size()); ++k) {
        size_t i = contributions[k].second;
        worst << "  " << describeBin(i) << ": observed " << observed[i] << ", expected " << expected[i]
              << " (chi2 term " << contributions[k].first << ")\n";
    }
    r.worstBins = worst.str();
    return r;
}

// ---------------------------------------------------------------------------------------------------------
// Spherical bins and quadrature

// kCosBins x kPhiBins bins in (cos theta, phi) over the sphere (d omega = d cos theta d phi, so a bin's
// probability is the plain integral of the solid-angle pdf over it). Each bin is integrated by Simpson's rule
// on its own grid in (theta, phi): in theta, the integrand pdf sin(theta) stays smooth at the poles, where a
// lobe around the normal is far narrower in cos theta than a bin. Nodes sit 1e-6 rad inside their bin's
// theta edges, so none lies in the plane z = 0, where the BSDF is cut off. Level L has 8 * 2^L x 4 * 2^L
// intervals; a bin whose level-L result differs from the half grid's (the nodes of even index) by more than
// a tolerance is integrated again at level L + 1. The rule matters at grazing wo: the mirror lobe of a
// roughness-0.3 conductor seen at 88 degrees is 0.006 rad wide in phi (h = normalize(wo + wi) turns by
// |dwi| / (2 cos theta) there), and a fixed 16 x 8 grid per bin misses 7% of its probability.
class SphereBins {
public:
    static constexpr int kCosBins = 20;  // even: the plane z = 0 is a bin edge
    static constexpr int kPhiBins = 40;
    static constexpr int kBinCount = kCosBins * kPhiBins;
    static constexpr int kMaxLevel = 5;

    struct Quadrature {
        std::vector<glm::vec4> directions;
        std::vector<double> weights;        // Simpson weight times sin(theta) of each node
        std::vector<double> coarseWeights;  // the same on the half grid, 0 on odd nodes
    };

    static Quadrature quadrature(int bin, int level) {
        int thetaSteps = 8 << level, phiSteps = 4 << level;
        int ic = bin / kPhiBins, ip = bin % kPhiBins;
        double thetaHigh = std::acos(cosEdge(ic));  // the larger theta lies at the lower cos edge
        double thetaLow = std::acos(cosEdge(ic + 1));
        double hTheta = (thetaHigh - thetaLow) / thetaSteps,
               hPhi = (phiEdge(ip + 1) - phiEdge(ip)) / phiSteps;
        Quadrature q;
        for (int j = 0; j <= thetaSteps; ++j) {
            double theta = std::clamp(thetaLow + j * hTheta, thetaLow + 1e-6, thetaHigh - 1e-6);
            for (int k = 0; k <= phiSteps; ++k) {
                double phi = phiEdge(ip) + k * hPhi;
                q.directions.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                          std::cos(theta), 0.0f);
                double w = simpson(j, thetaSteps) * simpson(k, phiSteps) * (hTheta / 3.0) * (hPhi / 3.0);
                bool even = j % 2 == 0 && k % 2 == 0;
                double coarse = even ? simpson(j / 2, thetaSteps / 2) * simpson(k / 2, phiSteps / 2) *
                                           (2.0 * hTheta / 3.0) * (2.0 * hPhi / 3.0)
                                     : 0.0;
                q.weights.push_back(w * std::sin(theta));
                q.coarseWeights.push_back(coarse * std::sin(theta));
            }
        }
        return q;
    }

    static double cosEdge(int i) { return -1.0 + 2.0 * i / kCosBins; }
    static double phiEdge(int i) { return -kPi + 2.0 * kPi * i / kPhiBins; }
    static bool belowPlane(int bin) { return bin / kPhiBins < kCosBins / 2; }
    static int binOf(glm::vec3 w) {
        int ic = std::clamp(int(std::floor((double(w.z) + 1.0) * 0.5 * kCosBins)), 0, kCosBins - 1);
        double phi = std::atan2(double(w.y), double(w.x));
        int ip = std::clamp(int(std::floor((phi + kPi) / (2.0 * kPi) * kPhiBins)), 0, kPhiBins - 1);
        return ic * kPhiBins + ip;
    }
    static std::string describe(size_t bin) {
        int ic = int(bin) / kPhiBins, ip = int(bin) % kPhiBins;
        char text[128];
        std::snprintf(text, sizeof text, "bin cos [%.2f, %.2f] phi [%.0f, %.0f] deg", cosEdge(ic),
                      cosEdge(ic + 1), phiEdge(ip) * 180.0 / kPi, phiEdge(ip + 1) * 180.0 / kPi);
        return text;
    }

private:
    static double simpson(int i, int n) { return (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0); }
};

// Level 0 of every bin, bin after bin: the same for every case, uploaded once.
const SphereBins::Quadrature& levelZeroQuadrature() {
    static const SphereBins::Quadrature all = [] {
        SphereBins::Quadrature q;
        for (int bin = 0; bin < SphereBins::kBinCount; ++bin) {
            SphereBins::Quadrature b = SphereBins::quadrature(bin, 0);
            q.directions.insert(q.directions.end(), b.directions.begin(), b.directions.end());
            q.weights.insert(q.weights.end(), b.weights.begin(), b.weights.end());
            q.coarseWeights.insert(q.coarseWeights.end(), b.coarseWeights.begin(), b.coarseWeights.end());
        }
        return q;
    }();
    return all;
}

// ---------------------------------------------------------------------------------------------------------
// Materials and the probe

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

Material lambertian(glm::vec3 color) {
    Material m;
    m.baseColor = color;
    m.specular = 0.0f;
    return m;
}
Material dielectric(glm::vec3 color, float roughness) {
    Material m;
    m.baseColor = color;
    m.roughness = roughness;
    return m;
}
Material conductor(glm::vec3 color, float roughness) {
    Material m;
    m.baseColor = color;
    m.metallic = 1.0f;
    m.roughness = roughness;
    return m;
}
Material glass(float roughness, bool thinWalled, float ior = 1.5f) {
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
uint32_t caseSeed(uint32_t i) {
    return (i + 1u) * 0x9E3779B9u;
}

// wo at `thetaDeg` from the normal (from below when `inside`), at an azimuth off every bin edge.
glm::vec3 viewDirection(double thetaDeg, bool inside) {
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

bool isValid(const gpu::BsdfProbeSample& s) {
    return (s.flags & gpu::kBsdfProbeSampleValid) != 0;
}
bool isDelta(const gpu::BsdfProbeSample& s) {
    return (s.flags & gpu::kBsdfProbeSampleDelta) != 0;
}
double average(glm::dvec3 c) {
    return (c.r + c.g + c.b) / 3.0;
}

std::string formatColor(glm::dvec3 c) {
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

CaseAnalysis analyze(const BsdfProbe::Run& run, glm::vec3 wo) {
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
double ggxLambda(double mu, double alpha) {
    double tan2 = (1.0 - mu * mu) / (mu * mu);
    return 0.5 * (std::sqrt(1.0 + alpha * alpha * tan2) - 1.0);
}
double ggxD(double cosThetaM, double alpha) {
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
double ggxHostIntegral(double mu, double alpha, bool normalizationOnly = false) {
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
glm::dvec3 dielectricFresnel(const Material& m, double cosOutside) {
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

std::string describe(const BsdfCase& c) {
    char text[160];
    std::snprintf(text, sizeof text, "%s, wo at %.0f deg %s", c.name.c_str(), c.thetaDeg,
                  c.inside ? "from inside" : "from outside");
    return text;
}

// Every lobe and mixture the chi-square test covers, each at several wo including grazing ones.
std::vector<BsdfCase> chiSquareCases() {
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

class BsdfTest : public test::GpuTest {
protected:
    BsdfProbe& probe() {
        if (!probe_) probe_ = std::make_unique<BsdfProbe>(ctx());
        return *probe_;
    }
    static double threshold() { return sidakThreshold(chiSquareCases().size() + kHelperChi2Tests); }

private:
    std::unique_ptr<BsdfProbe> probe_;
};

TEST(BsdfStatistics, ChiSquarePValuesMatchTables) {
    // Critical values from standard chi-square tables, and the closed form Q = exp(-x / 2) at 2 dof.
    EXPECT_NEAR(chi2PValue(3.841459, 1), 0.05, 1e-6);
    EXPECT_NEAR(chi2PValue(23.209251, 10), 0.01, 1e-6);
    EXPECT_NEAR(chi2PValue(124.342113, 100), 0.05, 1e-6);
    EXPECT_NEAR(chi2PValue(5.0, 2), std::exp(-2.5), 1e-12);
    EXPECT_NEAR(chi2PValue(0.5, 30), 1.0, 1e-12);
    EXPECT_NEAR(chi2PValue(2000.0, 800), 0.0, 1e-12);
}

TEST(BsdfStatistics, HostGgxIntegralIsNormalized) {
    // The host reference integrates D(m) cos(theta_m) to 1, and a nearly smooth white conductor loses
    // (almost) nothing: checks of the integrator behind the furnace test.
    for (double alpha : {0.09, 0.36, 1.0}) EXPECT_NEAR(ggxHostIntegral(0.5, alpha, true), 1.0, 1e-6) << alpha;
    EXPECT_NEAR(ggxHostIntegral(0.7, 0.01), 1.0, 1e-3);
    // A closed form: at alpha = 1, D = 1 / pi and Lambda(mu) = (1 / mu - 1) / 2, so at normal incidence
    // (wi.z = 2 t^2 - 1 for t = m.z) the albedo is the integral of 2 (2 t^2 - 1) / t over [1 / sqrt(2), 1],
    // which is 1 - ln 2: a single-scattering loss of ln 2 = 69%.
    EXPECT_NEAR(ggxHostIntegral(1.0, 1.0), 1.0 - std::log(2.0), 1e-5);
}

TEST_F(BsdfTest, SamplingMatchesTheReportedPdf) {
    std::vector<BsdfCase> cases = chiSquareCases();
    double threshold = BsdfTest::threshold();
    for (size_t i = 0; i < cases.size(); ++i) {
        const BsdfCase& c = cases[i];
        glm::vec3 wo = viewDirection(c.thetaDeg, c.inside);
        BsdfProbe::Run run = probe().run(c.material, wo, kSampleCount, caseSeed(uint32_t(100 + i)), true);
        CaseAnalysis a = analyze(run, wo);
        std::printf(
            "[bsdf chi2] %-58s chi2 %7.1f dof %3d p %.4f  pdf integral %.4f (non-delta samples %.4f, "
            "%d bins refined)\n",
            describe(c).c_str(), a.chi2.stat, a.chi2.dof, a.chi2.pValue, a.pdfIntegral, a.nonDeltaFraction,
            a.refinedBins);
        EXPECT_EQ(a.chi2.failure, "") << describe(c);
        EXPECT_GT(a.chi2.pValue, threshold)
            << describe(c) << ": chi2 " << a.chi2.stat << " with " << a.chi2.dof << " dof, p-value "
            << a.chi2.pValue << " (rejecting below " << threshold << "); worst bins:\n"
            << a.chi2.worstBins;
        EXPECT_EQ(a.inconsistent, 0u)
            << describe(c) << ": " << a.inconsistent << " samples, e.g. " << a.firstInconsistent;
        // The pdf integrates to the share of non-delta samples (the rest are delta or absorbed).
        EXPECT_NEAR(a.pdfIntegral, a.nonDeltaFraction, 4e-3) << describe(c);
        double scale = c.material.transmittedEnergyScale(c.inside);
        glm::dvec3 energy = a.energy(scale), noise = 4.0 * a.energyStdError(scale);
        for (int ch = 0; ch < 3; ++ch) EXPECT_LE(energy[ch], 1.0 + 2e-3 + noise[ch]) << describe(c);
    }
}

TEST_F(BsdfTest, DirectionalAlbedoIsAtMostOne) {
    // A white base colour and full specular, from smooth (delta lobes, counted by their mean sample weight)
    // to fully rough: the most light any of these materials can return. Energy
    // counts transmitted radiance times (n(wi side) / n(wo side))^2, which undoes the radiance BTDF's
    // 1 / eta^2: from inside glass the radiance albedo alone may exceed 1 (radiance grows leaving it).
    struct Variant {
        const char* name;
        float transmission;
        bool thinWalled;
        bool inside;
    };
    const Variant variants[] = {{"opaque", 0.0f, false, false},
                                {"thin-walled transmission", 1.0f, true, false},
                                {"refraction from outside", 1.0f, false, false},
                                {"refraction from inside", 1.0f, false, true}};
    uint32_t seed = 1000;
    for (float roughness : {0.0f, 0.3f, 0.6f, 1.0f}) {
        for (float metallic : {0.0f, 0.5f, 1.0f}) {
            for (const Variant& v : variants) {
                if (metallic == 1.0f && v.transmission > 0.0f) continue;  // a metal transmits nothing
                for (double theta : {10.0, 60.0, 85.0}) {
                    Material m = dielectric(glm::vec3(1.0f), roughness);
                    m.metallic = metallic;
                    m.transmission = v.transmission;
                    m.thinWalled = v.thinWalled;
                    glm::vec3 wo = viewDirection(theta, v.inside);
                    CaseAnalysis a = analyze(probe().run(m, wo, 1u << 16, caseSeed(seed++), true), wo);
                    double scale = m.transmittedEnergyScale(v.inside);
                    glm::dvec3 energy = a.energy(scale), energyNoise = 4.0 * a.energyStdError(scale);
                    glm::dvec3 albedo = a.energy(1.0), albedoNoise = 4.0 * a.energyStdError(1.0);
                    char name[160];
                    std::snprintf(name, sizeof name, "roughness %.1f metallic %.1f %s, wo at %.0f deg",
                                  roughness, metallic, v.name, theta);
                    std::printf(
                        "[bsdf albedo] %-62s albedo %s energy %.4f; non-delta: quadrature %.4f, "
                        "samples %.4f +- %.4f\n",
                        name, formatColor(albedo).c_str(), average(energy), average(a.quadrature()),
                        average(a.mean()), average(a.stdError()));
                    for (int ch = 0; ch < 3; ++ch) {
                        EXPECT_LE(energy[ch], 1.0 + 2e-3 + energyNoise[ch]) << name << ", channel " << ch;
                        if (scale >= 1.0) {
                            EXPECT_LE(albedo[ch], 1.0 + 2e-3 + albedoNoise[ch]) << name << ", channel " << ch;
                        }
                        EXPECT_NEAR(a.reflected.mean(a.sampleCount)[ch], a.quadratureReflected[ch],
                                    4.0 * a.reflected.stdError(a.sampleCount)[ch] + 2e-3)
                            << name << ", reflected, channel " << ch;
                        EXPECT_NEAR(a.transmitted.mean(a.sampleCount)[ch], a.quadratureTransmitted[ch],
                                    4.0 * a.transmitted.stdError(a.sampleCount)[ch] + 2e-3)
                            << name << ", transmitted, channel " << ch;
                    }
                    EXPECT_EQ(a.inconsistent, 0u) << name << ": " << a.firstInconsistent;
                }
            }
        }
    }
}

TEST_F(BsdfTest, WhiteFurnaceConductorLosesWhatSingleScatteringGgxLoses) {
    // F0 = 1 makes Schlick's Fresnel exactly 1: what is missing from 1 is GGX's single-scattering loss,
    // largest for rough surfaces at grazing angles.
    uint32_t seed = 2000;
    for (float roughness : {0.3f, 0.6f, 1.0f}) {
        for (double theta : {0.0, 45.0, 75.0, 85.0}) {
            Material m = conductor(glm::vec3(1.0f), roughness);
            glm::vec3 wo = viewDirection(theta, false);
            CaseAnalysis a = analyze(probe().run(m, wo, kSampleCount, caseSeed(seed++), true), wo);
            double want = ggxHostIntegral(std::cos(theta * kPi / 180.0), double(roughness) * roughness);
            std::printf(
                "[bsdf furnace] roughness %.1f wo at %2.0f deg: host %.4f (loss %.4f), quadrature %.4f, "
                "samples %.4f +- %.4f\n",
                roughness, theta, want, 1.0 - want, average(a.quadrature()), average(a.mean()),
                average(a.stdError()));
            for (int ch = 0; ch < 3; ++ch) {
                EXPECT_NEAR(a.quadrature()[ch], want, 2e-3)
                    << "roughness " << roughness << " theta " << theta;
                EXPECT_NEAR(a.mean()[ch], want, 4.0 * a.stdError()[ch] + 1e-3)
                    << "roughness " << roughness << " theta " << theta;
            }
            EXPECT_EQ(a.quadratureTransmitted, glm::dvec3(0.0));
        }
    }
}

TEST_F(BsdfTest, LambertianIntegratesToItsBaseColor) {
    const glm::vec3 color(0.8f, 0.5f, 0.2f);
    uint32_t seed = 3000;
    for (double theta : {0.0, 45.0, 85.0}) {
        glm::vec3 wo = viewDirection(theta, false);
        BsdfProbe::Run run = probe().run(lambertian(color), wo, 1u << 16, caseSeed(seed++), true);
        CaseAnalysis a = analyze(run, wo);
        std::printf("[bsdf lambertian] wo at %2.0f deg: quadrature %s, samples %s\n", theta,
                    formatColor(a.quadrature()).c_str(), formatColor(a.mean()).c_str());
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(a.quadrature()[ch], color[ch], 1e-4) << theta;
        // Cosine sampling of a Lambertian: every sample's weight is the base colour itself.
        size_t wrong = 0;
        for (const gpu::BsdfProbeSample& s : run.samples) {
            bool ok = isValid(s) && !isDelta(s) && s.wiPdf.z > 0.0f &&
                      std::abs(s.wiPdf.w - s.wiPdf.z / float(kPi)) <= 1e-5f &&
                      glm::all(glm::lessThanEqual(glm::abs(glm::vec3(s.weight) - color), glm::vec3(1e-5f)));
            if (!ok && wrong++ == 0)
                ADD_FAILURE() << "wo at " << theta << ": sample wi.z " << s.wiPdf.z << " pdf " << s.wiPdf.w
                              << " weight " << formatColor(glm::dvec3(glm::vec3(s.weight))) << " flags "
                              << s.flags;
        }
        EXPECT_EQ(wrong, 0u) << theta;
    }
}

// The refracted direction of wo through the smooth surface (Snell's law in double), eta = n(wi) / n(wo).
glm::dvec3 refracted(glm::dvec3 wo, double eta) {
    double side = wo.z < 0.0 ? -1.0 : 1.0;
    double sin2 = (1.0 - wo.z * wo.z) / (eta * eta);
    return glm::dvec3(-wo.x / eta, -wo.y / eta, -side * std::sqrt(1.0 - sin2));
}

TEST_F(BsdfTest, SmoothGlassSplitsByFresnel) {
    struct GlassCase {
        const char* name;
        Material material;
        double thetaDeg;
        bool inside;
    };
    Material tinted = glass(0.0f, false, 1.7f);
    tinted.baseColor = {0.9f, 0.5f, 0.2f};
    tinted.specular = 0.6f;
    tinted.specularColor = {1.0f, 0.8f, 0.6f};
    std::vector<GlassCase> cases;
    for (double t : {0.0, 30.0, 60.0, 80.0, 89.0}) cases.push_back({"glass", glass(0.0f, false), t, false});
    // The critical angle of ior 1.5 is 41.8 deg: 45 and 70 reflect totally.
    for (double t : {0.0, 20.0, 40.0, 45.0, 70.0}) cases.push_back({"glass", glass(0.0f, false), t, true});
    for (double t : {0.0, 60.0, 85.0}) cases.push_back({"thin glass", glass(0.0f, true), t, false});
    cases.push_back({"tinted glass, specular 0.6", tinted, 50.0, false});
    cases.push_back({"tinted glass, specular 0.6", tinted, 20.0, true});
    const uint32_t n = 1u << 16;
    uint32_t seed = 4000;
    for (const GlassCase& c : cases) {
        const Material& m = c.material;
        glm::dvec3 wo(viewDirection(c.thetaDeg, c.inside));
        double mu = std::abs(wo.z);
        bool refracts = !m.thinWalled;
        double eta = refracts ? (c.inside ? 1.0 / m.ior : double(m.ior)) : 1.0;
        // Schlick at the cosine in the rarer medium; past the critical angle nothing is transmitted.
        double sin2Outside = c.inside ? (1.0 - mu * mu) * m.ior * m.ior : 0.0;
        bool tir = refracts && c.inside && sin2Outside >= 1.0;
        double cosOutside = tir ? 0.0 : (c.inside && refracts ? std::sqrt(1.0 - sin2Outside) : mu);
        glm::dvec3 reflectance = dielectricFresnel(m, cosOutside);
        double base = 1.0 - std::max({reflectance.r, reflectance.g, reflectance.b});
        glm::dvec3 transmittance = tir ? glm::dvec3(0.0) : base * glm::dvec3(m.baseColor) / (eta * eta);
        double pReflect =
            average(reflectance) / (average(reflectance) + average(base * glm::dvec3(m.baseColor)));
        if (tir) pReflect = 1.0;
        glm::dvec3 mirror(-wo.x, -wo.y, wo.z);
        glm::dvec3 through = refracts ? refracted(wo, eta) : -wo;

        std::vector<gpu::BsdfProbeSample> samples =
            probe().run(m, glm::vec3(wo), n, caseSeed(seed++), false).samples;
        size_t reflected = 0, wrong = 0;
        std::string firstWrong;
        for (const gpu::BsdfProbeSample& s : samples) {
            glm::dvec3 wi(glm::vec3(s.wiPdf));
            bool reflects = wi.z * wo.z > 0.0;
            reflected += reflects;
            glm::dvec3 want = reflects ? reflectance : transmittance;
            double wantPdf = reflects ? pReflect : 1.0 - pReflect;
            glm::dvec3 got = glm::dvec3(glm::vec3(s.weight)) * double(s.wiPdf.w);
            bool ok = isValid(s) && isDelta(s) && glm::length(wi - (reflects ? mirror : through)) < 1e-5 &&
                      std::abs(s.wiPdf.w - wantPdf) < 1e-5 && glm::length(got - want) < 1e-5 &&
                      s.evaluated == glm::vec4(0.0f);
            if (!ok && wrong++ == 0) {
                std::ostringstream text;
                text << "wi (" << wi.x << ", " << wi.y << ", " << wi.z << ") pdf " << s.wiPdf.w << " (want "
                     << wantPdf << ") weight * pdf " << formatColor(got) << " (want " << formatColor(want)
                     << "), flags " << s.flags << ", bsdfEvaluate there " << s.evaluated.w;
                firstWrong = text.str();
            }
        }
        double fraction = double(reflected) / n;
        double sigma = std::sqrt(pReflect * (1.0 - pReflect) / n);
        std::printf("[bsdf glass] %-28s wo at %2.0f deg %-12s reflected %.4f, Fresnel choice %.4f, F %s\n",
                    c.name, c.thetaDeg, c.inside ? "from inside" : "from outside", fraction, pReflect,
                    formatColor(reflectance).c_str());
        EXPECT_EQ(wrong, 0u) << c.name << " at " << c.thetaDeg << (c.inside ? " from inside: " : ": ")
                             << firstWrong;
        EXPECT_NEAR(fraction, pReflect, 5.0 * sigma + 1e-9) << c.name << " at " << c.thetaDeg;
    }
}

TEST_F(BsdfTest, SamplingHelpersAreUniformAndOrthonormal) {
    const uint32_t n = 1u << 18;
    std::vector<glm::vec4> inputs(2 * size_t(n), glm::vec4(1.0f));
    std::mt19937 rng(5);
    std::normal_distribution<float> normal;
    const glm::vec3 special[] = {{0, 0, 1},  {0, 0, -1},     {1, 0, 0},
                                 {0, -1, 0}, {1e-4f, 0, -1}, {0, 3e-4f, -1}};
    for (uint32_t i = 0; i < n; ++i) {
        glm::vec3 v = i < std::size(special) ? special[i] : glm::vec3(normal(rng), normal(rng), normal(rng));
        // Many normals just above -z, where Frisvad's basis breaks down.
        if (i >= std::size(special) && i % 4 == 0) v = glm::vec3(v.x * 1e-3f, v.y * 1e-3f, -1.0f);
        inputs[2 * i] = glm::vec4(glm::normalize(v), 0.0f);
    }
    constexpr float kInf = std::numeric_limits<float>::infinity();
    struct HeuristicCase {
        float f, g, want;
    };
    const HeuristicCase heuristic[] = {{1, 1, 0.5f},
                                       {2, 1, 0.8f},
                                       {1, 0, 1},
                                       {0, 1, 0},
                                       {0, 0, 0},
                                       {kInf, 1, 1},
                                       {1, kInf, 0},
                                       {kInf, 0, 1},
                                       {1e30f, 1e30f, 0.5f},
                                       {3e19f, 1, 1},
                                       {1e-30f, 1e-30f, 0.5f},
                                       {1e-30f, 2e-30f, 0.2f},
                                       {std::nanf(""), 1, 0}};
    for (size_t k = 0; k < std::size(heuristic); ++k)
        inputs[2 * k + 1] = glm::vec4(heuristic[k].f, heuristic[k].g, 0.0f, 0.0f);
    std::vector<gpu::BsdfProbeHelpers> got =
        probe().helpers(lambertian(glm::vec3(0.5f)), inputs, caseSeed(5000));

    size_t badBasis = 0, badCosine = 0, badTriangle = 0;
    std::vector<double> cosineCounts(SphereBins::kBinCount, 0.0), sphereCounts(SphereBins::kBinCount, 0.0);
    constexpr int kTriangleCells = 10;
    std::vector<double> triangleCounts(kTriangleCells * kTriangleCells, 0.0);
    for (uint32_t i = 0; i < n; ++i) {
        const gpu::BsdfProbeHelpers& h = got[i];
        glm::vec3 nrm(inputs[2 * i]), t(h.tangent), b(h.bitangent);
        bool basisOk = std::abs(glm::length(t) - 1.0f) < 1e-5f && std::abs(glm::length(b) - 1.0f) < 1e-5f &&
                       std::abs(glm::dot(t, b)) < 1e-5f && std::abs(glm::dot(t, nrm)) < 1e-5f &&
                       std::abs(glm::dot(b, nrm)) < 1e-5f && glm::length(glm::cross(t, b) - nrm) < 1e-5f;
        if (!basisOk && badBasis++ < 3)
            ADD_FAILURE() << "basis of (" << nrm.x << ", " << nrm.y << ", " << nrm.z << "): t (" << t.x
                          << ", " << t.y << ", " << t.z << ") b (" << b.x << ", " << b.y << ", " << b.z
                          << ")";
        glm::vec3 c(h.cosineSample);
        if (!(c.z >= 0.0f && std::abs(glm::length(c) - 1.0f) < 1e-5f &&
              std::abs(h.cosineSample.w - c.z / float(kPi)) < 1e-6f))
            ++badCosine;
        cosineCounts[SphereBins::binOf(c)] += 1.0;
        sphereCounts[SphereBins::binOf(glm::vec3(h.sphereSample))] += 1.0;
        float b1 = h.triangleSample.x, b2 = h.triangleSample.y;
        if (!(b1 >= 0.0f && b2 >= 0.0f && b1 + b2 <= 1.0f + 1e-6f)) ++badTriangle;
        int cx = std::clamp(int(b1 * kTriangleCells), 0, kTriangleCells - 1);
        int cy = std::clamp(int(b2 * kTriangleCells), 0, kTriangleCells - 1);
        triangleCounts[cy * kTriangleCells + cx] += 1.0;
    }
    EXPECT_EQ(badBasis, 0u);
    EXPECT_EQ(badCosine, 0u);
    EXPECT_EQ(badTriangle, 0u);
    for (size_t k = 0; k < std::size(heuristic); ++k)
        EXPECT_NEAR(got[k].triangleSample.z, heuristic[k].want, 1e-6f)
            << "powerHeuristic(" << heuristic[k].f << ", " << heuristic[k].g << ")";

    // Expected counts in closed form: cos/pi integrates to (c1^2 - c0^2) / 2 * dphi / pi over a bin, the
    // uniform sphere to dcos dphi / (4 pi), the triangle to a cell's area inside it over 1/2.
    std::vector<double> cosineExpected(SphereBins::kBinCount), sphereExpected(SphereBins::kBinCount);
    for (int bin = 0; bin < SphereBins::kBinCount; ++bin) {
        double c0 = std::max(0.0, SphereBins::cosEdge(bin / SphereBins::kPhiBins));
        double c1 = std::max(0.0, SphereBins::cosEdge(bin / SphereBins::kPhiBins + 1));
        double dPhi = 2.0 * kPi / SphereBins::kPhiBins;
        cosineExpected[bin] = n * 0.5 * (c1 * c1 - c0 * c0) * dPhi / kPi;
        sphereExpected[bin] = n * (2.0 / SphereBins::kCosBins) * dPhi / (4.0 * kPi);
    }
    std::vector<double> triangleExpected(triangleCounts.size());
    for (int cy = 0; cy < kTriangleCells; ++cy)
        for (int cx = 0; cx < kTriangleCells; ++cx) {
            double area = cx + cy < kTriangleCells - 1 ? 1.0 : (cx + cy == kTriangleCells - 1 ? 0.5 : 0.0);
            triangleExpected[cy * kTriangleCells + cx] = n * area / (kTriangleCells * kTriangleCells * 0.5);
        }
    auto describeCell = [](size_t cell) { return "triangle cell " + std::to_string(cell); };
    struct Named {
        const char* name;
        Chi2Result r;
    };
    const Named tests[] = {
        {"sampleCosineHemisphere", chiSquare(cosineCounts, cosineExpected, SphereBins::describe)},
        {"sampleUniformSphere", chiSquare(sphereCounts, sphereExpected, SphereBins::describe)},
        {"sampleUniformTriangle", chiSquare(triangleCounts, triangleExpected, describeCell)}};
    for (const Named& t : tests) {
        std::printf("[bsdf helpers] %-24s chi2 %8.1f dof %3d p %.4f\n", t.name, t.r.stat, t.r.dof,
                    t.r.pValue);
        EXPECT_EQ(t.r.failure, "") << t.name;
        EXPECT_GT(t.r.pValue, threshold())
            << t.name << ": chi2 " << t.r.stat << " with " << t.r.dof << " dof; worst bins:\n"
            << t.r.worstBins;
    }
}

TEST_F(BsdfTest, AlbedoFeatureIsTheBaseColorBlend) {
    std::vector<glm::vec4> one = {glm::vec4(0, 0, 1, 0), glm::vec4(1, 1, 0, 0)};
    auto albedo = [&](const Material& m) { return glm::vec3(probe().helpers(m, one, 1)[0].albedo); };
    const glm::vec3 color(0.7f, 0.4f, 0.1f);
    EXPECT_EQ(albedo(lambertian(color)), color);  // no layer above the base colour
    Material metal = conductor(color, 0.3f);
    EXPECT_EQ(albedo(metal), color);  // the metal's F0
    glm::vec3 clear = albedo(glass(0.0f, false));
    EXPECT_NEAR(clear.r, 1.0f, 1e-6f);  // F0 + (1 - F0) * white
    EXPECT_NEAR(clear.b, 1.0f, 1e-6f);
    glm::vec3 plastic = albedo(dielectric(color, 0.5f));  // F0 = 0.04 over the base colour
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(plastic[ch], 0.04f + 0.96f * color[ch], 1e-6f);
}

}  // namespace
}  // namespace rt
