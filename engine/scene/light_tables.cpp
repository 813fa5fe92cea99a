#include "engine/scene/light_tables.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rt::scene {
namespace {

constexpr double kPi = std::numbers::pi;

double meanRgb(glm::vec3 c) { return (static_cast<double>(c.r) + c.g + c.b) / 3.0; }

double punctualPower(const PunctualLight& light, double sceneRadius) {
    const double intensity = meanRgb(light.intensity);
    switch (light.type) {
        case LightType::Point:
            return 4.0 * kPi * intensity;
        case LightType::Spot: {
            const double mid = 0.5 * (static_cast<double>(light.innerConeAngle) + light.outerConeAngle);
            return 2.0 * kPi * intensity * (1.0 - std::cos(mid));
        }
        case LightType::Directional:
            return intensity * kPi * sceneRadius * sceneRadius;
    }
    return 0.0;
}

}  // namespace

AliasTable buildAliasTable(std::span<const double> weights) {
    const size_t n = weights.size();
    if (n == 0) throw std::invalid_argument("an alias table needs at least one weight");
    double sum = 0.0;
    for (double w : weights) {
        if (!(w >= 0.0) || !std::isfinite(w))
            throw std::invalid_argument("alias table weight " + std::to_string(w) + " is negative or not finite");
        sum += w;
    }
    if (!(sum > 0.0)) throw std::invalid_argument("alias table weights sum to zero");

    AliasTable table;
    table.probability.assign(n, 1.0f);
    table.alias.resize(n);
    table.pmf.resize(n);
    std::vector<double> scaled(n);
    std::vector<uint32_t> small, large;
    for (size_t i = 0; i < n; ++i) {
        table.pmf[i] = static_cast<float>(weights[i] / sum);
        table.alias[i] = static_cast<uint32_t>(i);
        scaled[i] = weights[i] / sum * static_cast<double>(n);
        (scaled[i] < 1.0 ? small : large).push_back(static_cast<uint32_t>(i));
    }
    // Vose: pair each under-full entry with an over-full one, which gives it the rest of its column.
    while (!small.empty() && !large.empty()) {
        const uint32_t s = small.back(), l = large.back();
        small.pop_back();
        table.probability[s] = static_cast<float>(scaled[s]);
        table.alias[s] = l;
        scaled[l] = (scaled[l] + scaled[s]) - 1.0;
        if (scaled[l] < 1.0) {
            large.pop_back();
            small.push_back(l);
        }
    }
    // What is left is full up to rounding.
    for (uint32_t i : small) table.probability[i] = 1.0f;
    for (uint32_t i : large) table.probability[i] = 1.0f;
    return table;
}

BoundingSphere boundingSphere(const Scene& scene) {
    BoundingSphere sphere;
    sphere.centre = 0.5f * (scene.boundsMin + scene.boundsMax);
    sphere.radius = 0.5f * glm::length(scene.boundsMax - scene.boundsMin);
    if (!(sphere.radius > 0.0f)) sphere.radius = 1.0f;
    return sphere;
}

LightList buildLightList(const Scene& scene, double environmentMeanRadiance) {
    LightList list;
    const double radius = boundingSphere(scene).radius;
    for (const Emitter& e : scene.emitters)
        if (e.power > 0.0f) list.lights.push_back({LightKind::Triangle, e.triangle, e.power});
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const PunctualLight& light = scene.lights[i];
        const double power = punctualPower(light, radius);
        if (!(power > 0.0)) continue;
        const LightKind kind = light.type == LightType::Point  ? LightKind::Point
                               : light.type == LightType::Spot ? LightKind::Spot
                                                               : LightKind::Directional;
        list.lights.push_back({kind, static_cast<uint32_t>(i), power});
    }
    if (environmentMeanRadiance > 0.0) {
        list.environmentLight = static_cast<int32_t>(list.lights.size());
        list.lights.push_back({LightKind::Environment, 0, 4.0 * kPi * kPi * radius * radius * environmentMeanRadiance});
    }
    if (list.lights.empty()) return list;

    std::vector<double> weights;
    weights.reserve(list.lights.size());
    for (const LightEntry& light : list.lights) {
        weights.push_back(light.power);
        list.totalPower += light.power;
    }
    list.table = buildAliasTable(weights);
    if (!scene.emitters.empty()) {
        list.triangleLightPmf.assign(scene.triangles.size(), 0.0f);
        for (size_t i = 0; i < list.lights.size(); ++i) {
            if (list.lights[i].kind == LightKind::Triangle) list.triangleLightPmf[list.lights[i].index] = list.table.pmf[i];
        }
    }
    return list;
}

EnvironmentDistribution buildEnvironmentDistribution(std::span<const float> rgba, uint32_t width, uint32_t height,
                                                     glm::vec3 scale) {
    if (width == 0 || height == 0 || rgba.size() < size_t{width} * height * 4)
        throw std::invalid_argument("the environment map is empty or smaller than its size");
    EnvironmentDistribution d;
    d.width = width;
    d.height = height;
    d.conditionalCdf.resize(size_t{height} * (width + 1));
    d.marginalCdf.resize(size_t{height} + 1);
    std::vector<double> rowSums(height);
    double weightedRadiance = 0.0, solidAngle = 0.0;
    for (uint32_t y = 0; y < height; ++y) {
        const double sinTheta = std::sin(kPi * (y + 0.5) / height);
        float* cdf = &d.conditionalCdf[size_t{y} * (width + 1)];
        double sum = 0.0;
        std::vector<double> running(width + 1, 0.0);
        for (uint32_t x = 0; x < width; ++x) {
            const float* texel = &rgba[(size_t{y} * width + x) * 4];
            for (int c = 0; c < 3; ++c) {
                if (!(texel[c] >= 0.0f) || !std::isfinite(texel[c]))
                    throw std::invalid_argument("environment map texel (" + std::to_string(x) + ", " +
                                                std::to_string(y) + ") is negative or not finite");
            }
            const double value = meanRgb(glm::vec3(texel[0], texel[1], texel[2]) * scale);
            sum += value * sinTheta;
            running[x + 1] = sum;
            weightedRadiance += value * sinTheta;
            solidAngle += sinTheta;
        }
        for (uint32_t x = 0; x <= width; ++x)
            cdf[x] = sum > 0.0 ? static_cast<float>(running[x] / sum) : static_cast<float>(x) / width;
        cdf[width] = 1.0f;
        rowSums[y] = sum;
    }
    double total = 0.0;
    d.marginalCdf[0] = 0.0f;
    for (uint32_t y = 0; y < height; ++y) {
        total += rowSums[y];
        d.marginalCdf[y + 1] = static_cast<float>(total);
    }
    for (uint32_t y = 0; y <= height; ++y)
        d.marginalCdf[y] = total > 0.0 ? static_cast<float>(d.marginalCdf[y] / total) : static_cast<float>(y) / height;
    d.marginalCdf[height] = 1.0f;
    d.integral = total / (static_cast<double>(width) * height);
    d.meanRadiance = solidAngle > 0.0 ? weightedRadiance / solidAngle : 0.0;
    return d;
}

}  // namespace rt::scene
