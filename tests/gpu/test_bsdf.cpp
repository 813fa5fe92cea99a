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

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "tests/gpu/bsdf_probe.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

using namespace bsdftest;  // NOLINT: the file's own helpers, split out for size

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
