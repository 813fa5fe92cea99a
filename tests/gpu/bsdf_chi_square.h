#pragma once
// The statistics of tests/gpu/test_bsdf.cpp: chi-square p-values (regularized incomplete gamma), the Sidak
// threshold over a file's tests, the chi-square of binned counts with pooling of bins under 5 expected, and
// the (cos theta, phi) sphere bins with their quadrature grid, in the style of Mitsuba 3's chi2 test.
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

#include <glm/glm.hpp>

namespace rt::bsdftest {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSignificance = 0.01;
constexpr uint32_t kSampleCount = 1u << 18;

// ---------------------------------------------------------------------------------------------------------
// Statistics

// Q(a, x) = Gamma(a, x) / Gamma(a), so that the chi-square survival function with k degrees of freedom is
// Q(k / 2, stat / 2). Below x = a + 1 the power series of P = 1 - Q converges fast (Abramowitz and Stegun
// 6.5.29), above it the continued fraction of Q (6.5.31), evaluated by the modified Lentz method.
inline double regularizedGammaQ(double a, double x) {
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

inline double chi2PValue(double stat, int dof) {
    return regularizedGammaQ(0.5 * dof, 0.5 * stat);
}

// Every chi-square test below is one of this many (the BSDF cases plus the three helper tests); each rejects
// at the Sidak-corrected level, so that the whole file wrongly rejects a correct sampler with probability
// kSignificance.
inline double sidakThreshold(size_t testCount) {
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
inline Chi2Result chiSquare(const std::vector<double>& observed, const std::vector<double>& expected,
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
inline const SphereBins::Quadrature& levelZeroQuadrature() {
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

}  // namespace rt::bsdftest
