#pragma once

// The path tracer's light choice, built on the host at load: one list of every light (emissive triangles,
// punctual lights, the environment), each chosen in proportion to its emitted power through Walker's alias
// table (Walker 1977; Vose 1991's construction, which is exact and O(n)), and the environment map's
// piecewise-constant distribution for importance sampling (Pharr, Jakob and Humphreys, "Physically Based
// Rendering", 4th ed., section A.5: a marginal CDF over rows and a conditional CDF per row, each texel
// weighted by sin(theta) so that the density is uniform over solid angle where the map is).
//
// Power is in the units the renderer takes glTF's for (watts): an emissive triangle's from Scene::emitters;
// a point light 4 pi I; a spot light 2 pi I (1 - cos((inner + outer) / 2)); a directional light E pi r^2
// over the scene's bounding disc; the environment 4 pi^2 r^2 times its mean radiance (the power it sends
// through the scene's bounding sphere). Colours count as the mean of R, G and B.

#include <cstdint>
#include <span>
#include <vector>

#include "engine/scene/scene.h"

namespace rt::scene {

struct AliasTable {
    std::vector<float> probability;  // keep entry i with this probability, else take alias[i]
    std::vector<uint32_t> alias;
    std::vector<float> pmf;          // the probability of choosing entry i, weights[i] / sum
};

// weights: non-negative and finite with a positive sum; throws std::invalid_argument otherwise.
AliasTable buildAliasTable(std::span<const double> weights);

enum class LightKind : uint32_t { Triangle = 0, Point = 1, Spot = 2, Directional = 3, Environment = 4 };

struct LightEntry {
    LightKind kind = LightKind::Triangle;
    uint32_t index = 0;  // triangle id, index into Scene::lights, or 0 for the environment
    double power = 0.0;
};

struct LightList {
    std::vector<LightEntry> lights;  // emitters (triangle order), punctual lights, the environment last
    AliasTable table;                // over lights[].power; empty when there are no lights
    // Per scene triangle: its probability in the light choice (0 for triangles that are not lights), what a
    // BSDF-sampled ray that hits the triangle weighs against. Empty when the scene has no emitters.
    std::vector<float> triangleLightPmf;
    int32_t environmentLight = -1;  // index in lights, or -1 when the environment is black or not a light
    double totalPower = 0.0;
};

// The centre and radius of a sphere around the scene's bounds.
struct BoundingSphere {
    glm::vec3 centre{0.0f};
    float radius = 0.0f;
};
BoundingSphere boundingSphere(const Scene& scene);

// `environmentMeanRadiance`: the mean over all directions of the environment's radiance (mean of R, G, B),
// 0 for a black environment (then it is not a light).
LightList buildLightList(const Scene& scene, double environmentMeanRadiance);

// An equirectangular map's sampling distribution. Direction convention (glTF's +Y up): a texel's
// (u, v) in [0, 1]^2 maps to phi = 2 pi u - pi, theta = pi v, direction = (sin theta sin phi, cos theta,
// -sin theta cos phi): v = 0 is straight up, u = 0.5 looks down -Z (shaders/lib/pt_scene.glsl has the
// same mapping).
struct EnvironmentDistribution {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<float> marginalCdf;     // height + 1 entries, 0 ... 1
    std::vector<float> conditionalCdf;  // height rows of width + 1 entries, each 0 ... 1
    // The mean of f(u, v) = mean(R, G, B) * sin(theta) over [0, 1]^2: the texel's density in (u, v) is
    // f / integral, and in solid angle f / (integral * 2 pi^2 sin theta).
    double integral = 0.0;
    // The mean of mean(R, G, B) over the sphere (solid angle), times `scale`.
    double meanRadiance = 0.0;
};

// rgba: width * height RGBA floats, top row first; scale multiplies every texel (the --env colour).
// Throws std::invalid_argument for an empty map or a non-finite or negative texel.
EnvironmentDistribution buildEnvironmentDistribution(std::span<const float> rgba, uint32_t width, uint32_t height,
                                                     glm::vec3 scale);

}  // namespace rt::scene
