// The wavefront path tracer against known answers and against itself (engine/render/wavefront_renderer.h):
//  - the furnace (a closed emitting diffuse sphere seen from inside) converges to its closed form;
//  - a point and a directional light over a diffuse plane give the irradiance of their definitions;
//  - light sampling with MIS and pure BSDF sampling converge to the same image (a z-test on the mean
//    difference, with the noise estimated from the images themselves);
//  - an equirectangular map of constant radiance, importance-sampled, renders as the constant environment;
//  - alpha MASK cuts holes that both ray kinds see through; single-sided backs emit and reflect nothing;
//  - the AOVs are the first hit's albedo, normal and depth; the same seed gives identical pixels.
// Scenes are built in code (plain scene::Scene arrays) so each test states its whole input.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/bvh/build_options.h"
#include "engine/io/image_compare.h"
#include "engine/render/wavefront_renderer.h"
#include "engine/scene/gltf_loader.h"
#include "engine/scene/scene.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// A scene of quads (two triangles each) with per-quad materials; emitters get their power as the loader
// computes it for an untextured emitter (area x pi x mean emission).
struct SceneMaker {
    scene::Scene s;

    uint32_t material(const scene::Material& m) {
        s.materials.push_back(m);
        return static_cast<uint32_t>(s.materials.size() - 1);
    }
    // Corner, two edges; the front side (counter-clockwise) is along cross(u, v).
    void quad(glm::vec3 corner, glm::vec3 u, glm::vec3 v, uint32_t mat) {
        const auto base = static_cast<uint32_t>(s.positions.size());
        const glm::vec3 n = glm::normalize(glm::cross(u, v));
        for (glm::vec3 p : {corner, corner + u, corner + u + v, corner + v}) {
            s.positions.push_back(p);
            s.normals.push_back(n);
        }
        s.texcoords.insert(s.texcoords.end(), {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
        for (glm::uvec3 t : {glm::uvec3(base, base + 1, base + 2), glm::uvec3(base, base + 2, base + 3)}) {
            s.triangles.push_back(t);
            s.triangleMaterials.push_back(mat);
            const scene::Material& m = s.materials[mat];
            if (scene::isEmissive(m)) {
                const float area = 0.5f * glm::length(glm::cross(u, v));
                const float mean = (m.emissive.r + m.emissive.g + m.emissive.b) / 3.0f;
                s.emitters.push_back({static_cast<uint32_t>(s.triangles.size() - 1), area * kPi * mean});
            }
        }
    }
    scene::Scene finish(glm::vec3 eye, glm::vec3 target, float fovDegrees) {
        s.boundsMin = glm::vec3(1e30f);
        s.boundsMax = glm::vec3(-1e30f);
        for (glm::vec3 p : s.positions) {
            s.boundsMin = glm::min(s.boundsMin, p);
            s.boundsMax = glm::max(s.boundsMax, p);
        }
        s.camera.position = eye;
        s.camera.target = target;
        s.camera.up = std::abs(glm::normalize(target - eye).y) > 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
        s.camera.fovYRadians = glm::radians(fovDegrees);
        s.sourcePath = "built-in-test-scene";
        return s;
    }
};

scene::Material lambert(glm::vec3 color, bool doubleSided = true) {
    scene::Material m;
    m.baseColorFactor = glm::vec4(color, 1.0f);
    m.metallic = 0.0f;
    m.roughness = 1.0f;
    m.specularFactor = 0.0f;  // KHR_materials_specular 0: exactly Lambertian
    m.doubleSided = doubleSided;
    return m;
}

double meanOf(const RgbaImage& image, int channel) {
    double sum = 0;
    const size_t pixels = static_cast<size_t>(image.width) * image.height;
    for (size_t p = 0; p < pixels; ++p) sum += image.rgba[p * 4 + channel];
    return sum / static_cast<double>(pixels);
}

class PathTracerTest : public test::GpuTest {
protected:
    PathTracerOutput render(const scene::Scene& s, PathTracerSettings settings, const RgbaImage& envMap = {}) {
        if (!renderer_) renderer_ = std::make_unique<WavefrontRenderer>(ctx(), BuildOptions{});
        return renderer_->render(s, envMap, settings, nullptr, nullptr, &stats_);
    }
    PathTracerStats stats_;

private:
    std::unique_ptr<WavefrontRenderer> renderer_;
};

scene::Scene furnace() {
    scene::LoadOptions load;
    load.aspect = 1.0f;
    scene::Scene s = scene::loadScene(std::filesystem::path(RT_SOURCE_DIR) / "scenes" / "furnace.gltf", load);
    EXPECT_EQ(s.materials[0].specularFactor, 0.0f) << "the furnace is exactly Lambertian (scenes/README.md)";
    return s;
}

// Inside a closed sphere of emission Le and reflectance rho, every path sees Le at each of its vertices:
// L = Le * sum_{k=0}^{D} rho^k for D bounces. Russian roulette keeps the estimate unbiased.
TEST_F(PathTracerTest, FurnaceConvergesToItsClosedForm) {
    const scene::Scene s = furnace();
    const float rho = s.materials[0].baseColorFactor.r, le = s.materials[0].emissive.r;
    for (bool nee : {true, false}) {
        for (uint32_t depth : {0u, 1u, 8u}) {
            PathTracerSettings settings;
            settings.width = settings.height = 16;
            settings.samplesPerPixel = 128;
            settings.maxDepth = depth;
            settings.nextEventEstimation = nee;
            const double expected = le * (1.0 - std::pow(rho, depth + 1.0)) / (1.0 - rho);
            RgbaImage image = render(s, settings).beauty;
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(meanOf(image, c), expected, 0.01 * expected)
                    << "channel " << c << ", max depth " << depth << (nee ? ", NEE" : ", BSDF sampling only");
        }
    }
}

// A point light of intensity I at height h over a white Lambertian plane: at the foot of the light the
// plane's radiance is rho / pi * I / h^2; a directional light of irradiance E at angle theta gives
// rho / pi * E cos(theta). One bounce, the camera looking straight down at a small patch.
TEST_F(PathTracerTest, PunctualLightsGiveTheIrradianceOfTheirDefinition) {
    const float rho = 0.8f, h = 2.0f;
    for (scene::LightType type : {scene::LightType::Point, scene::LightType::Directional}) {
        SceneMaker maker;
        const uint32_t white = maker.material(lambert(glm::vec3(rho)));
        maker.quad({-50, 0, 50}, {100, 0, 0}, {0, 0, -100}, white);  // y = 0, facing +y
        scene::PunctualLight light;
        light.type = type;
        light.position = {0, h, 0};
        const float theta = glm::radians(30.0f);
        light.direction = glm::normalize(glm::vec3(std::sin(theta), -std::cos(theta), 0));
        light.intensity = glm::vec3(3.0f);
        maker.s.lights.push_back(light);
        scene::Scene s = maker.finish({0, 0.5f, 0}, {0, 0, 0}, 2.0f);  // a tiny patch around the foot
        PathTracerSettings settings;
        settings.width = settings.height = 4;
        settings.samplesPerPixel = 4;
        settings.maxDepth = 1;
        RgbaImage image = render(s, settings).beauty;
        const double expected = type == scene::LightType::Point ? rho / kPi * 3.0 / (h * h)
                                                                : rho / kPi * 3.0 * std::cos(theta);
        EXPECT_NEAR(meanOf(image, 1), expected, 0.01 * expected)
            << (type == scene::LightType::Point ? "point" : "directional");
    }
}

// Light sampling with MIS must converge to what BSDF sampling alone finds, on a scene with every kind of
// MIS term: an area light seen by diffuse and by rough-metal surfaces, and the environment. Any missing or
// double-counted term (a wrong MIS weight, a pdf in the wrong measure) shifts the mean far beyond the
// noise; the noise is the images' own, so the test has no tolerance picked to pass.
TEST_F(PathTracerTest, LightSamplingAndBsdfSamplingAgreeWithinTheNoise) {
    SceneMaker maker;
    const uint32_t white = maker.material(lambert(glm::vec3(0.8f, 0.7f, 0.6f)));
    scene::Material metal = lambert(glm::vec3(0.9f, 0.6f, 0.3f));
    metal.metallic = 1.0f;
    metal.roughness = 0.4f;
    const uint32_t rough = maker.material(metal);
    scene::Material glow = lambert(glm::vec3(0.0f), /*doubleSided=*/false);
    glow.emissive = glm::vec3(3.0f, 2.5f, 2.0f);
    const uint32_t light = maker.material(glow);
    maker.quad({-2, 0, 2}, {4, 0, 0}, {0, 0, -4}, white);              // floor, facing +y
    maker.quad({-1.5f, 0, -0.5f}, {1.2f, 0, -0.6f}, {0, 1.2f, 0}, rough);  // an upright metal panel
    maker.quad({-0.5f, 1.5f, -0.5f}, {0, 0, 1}, {1, 0, 0}, light);     // facing -y
    scene::Scene s = maker.finish({0.3f, 1.2f, 3}, {0, 0.4f, 0}, 45.0f);
    s.environment.radiance = glm::vec3(0.3f, 0.4f, 0.5f);
    PathTracerSettings settings;
    settings.width = settings.height = 24;
    settings.samplesPerPixel = 256;
    settings.maxDepth = 3;
    RgbaImage withNee = render(s, settings).beauty;
    settings.nextEventEstimation = false;
    settings.seed = 7;
    RgbaImage bsdfOnly = render(s, settings).beauty;
    EXPECT_LT(meanDifferenceZ(withNee, bsdfOnly), 4.0);
    EXPECT_GT(meanOf(withNee, 0), 0.1);  // the scene is lit at all
    // And the test can see a bias: 3 % more light is outside the noise.
    RgbaImage brighter = withNee;
    for (float& v : brighter.rgba) v *= 1.03f;
    EXPECT_GT(meanDifferenceZ(brighter, bsdfOnly), 4.0);
}

// An equirectangular map whose texels are all one radiance, importance-sampled through its CDFs, must
// render what the constant environment of that radiance renders: a white diffuse floor and a sphere-less
// sky, by light sampling.
TEST_F(PathTracerTest, AConstantMapRendersAsTheConstantEnvironment) {
    SceneMaker maker;
    const uint32_t white = maker.material(lambert(glm::vec3(0.7f)));
    maker.quad({-1, 0, 1}, {2, 0, 0}, {0, 0, -2}, white);
    maker.quad({-0.3f, 0.2f, 0.3f}, {0.6f, 0, 0}, {0, 0, -0.6f}, white);  // a slab that shadows the floor
    scene::Scene s = maker.finish({0, 2, 2.5f}, {0, 0, 0}, 40.0f);
    s.environment.radiance = glm::vec3(1.0f);
    PathTracerSettings settings;
    settings.width = settings.height = 24;
    settings.samplesPerPixel = 64;
    settings.maxDepth = 2;
    RgbaImage constant = render(s, settings).beauty;
    RgbaImage map;
    map.width = 32;
    map.height = 16;
    map.rgba.assign(32 * 16 * 4, 1.0f);
    settings.seed = 3;
    RgbaImage sampled = render(s, settings, map).beauty;
    EXPECT_LT(meanDifferenceZ(constant, sampled), 4.0);
    EXPECT_NEAR(meanOf(constant, 1), meanOf(sampled, 1), 0.02 * meanOf(constant, 1));
}

// An alpha-masked quad between the camera and an emitter: below the cutoff it is a hole for camera and
// shadow rays alike, above it an occluder.
TEST_F(PathTracerTest, AlphaMaskCutsHolesForEveryRay) {
    for (float alpha : {0.2f, 0.8f}) {
        SceneMaker maker;
        scene::Material glow = lambert(glm::vec3(0.0f));
        glow.emissive = glm::vec3(2.0f);
        const uint32_t emitter = maker.material(glow);
        scene::Material masked = lambert(glm::vec3(0.5f));
        masked.alphaMode = scene::AlphaMode::Mask;
        masked.alphaCutoff = 0.5f;
        masked.baseColorFactor.a = alpha;
        const uint32_t cutout = maker.material(masked);
        maker.quad({-5, -5, -1}, {10, 0, 0}, {0, 10, 0}, emitter);  // z = -1, facing +z
        maker.quad({-5, -5, 0}, {10, 0, 0}, {0, 10, 0}, cutout);
        scene::Scene s = maker.finish({0, 0, 3}, {0, 0, 0}, 20.0f);
        PathTracerSettings settings;
        settings.width = settings.height = 8;
        settings.samplesPerPixel = 2;
        settings.maxDepth = 1;
        RgbaImage image = render(s, settings).beauty;
        if (alpha < 0.5f)
            EXPECT_NEAR(meanOf(image, 0), 2.0, 1e-4) << "the camera sees the emitter through the hole";
        else
            EXPECT_LT(meanOf(image, 0), 1.0) << "the opaque quad hides the emitter";
    }
}

// The back of a single-sided emitter neither emits nor reflects; a double-sided one shades both sides.
TEST_F(PathTracerTest, SingleSidedBacksAreBlack) {
    for (bool doubleSided : {false, true}) {
        SceneMaker maker;
        scene::Material glow = lambert(glm::vec3(0.5f), doubleSided);
        glow.emissive = glm::vec3(1.0f);
        maker.quad({-5, -5, 0}, {10, 0, 0}, {0, 10, 0}, maker.material(glow));  // facing +z
        scene::Scene s = maker.finish({0, 0, -3}, {0, 0, 0}, 20.0f);              // seen from behind
        s.environment.radiance = glm::vec3(1.0f);
        PathTracerSettings settings;
        settings.width = settings.height = 8;
        settings.samplesPerPixel = 16;
        settings.maxDepth = 2;
        RgbaImage image = render(s, settings).beauty;
        if (doubleSided)
            EXPECT_GT(meanOf(image, 0), 1.0) << "emission plus the reflected sky";
        else
            EXPECT_EQ(meanOf(image, 0), 0.0) << "the back of a one-sided surface is black";
    }
}

TEST_F(PathTracerTest, AovsAreTheFirstHitsAlbedoNormalAndDepth) {
    SceneMaker maker;
    const glm::vec3 color(0.2f, 0.4f, 0.6f);
    maker.quad({-5, -5, 0}, {10, 0, 0}, {0, 10, 0}, maker.material(lambert(color)));
    scene::Scene s = maker.finish({0, 0, 4}, {0, 0, 0}, 30.0f);
    s.environment.radiance = glm::vec3(0.5f);
    PathTracerSettings settings;
    settings.width = settings.height = 8;
    settings.samplesPerPixel = 4;
    settings.aovs = true;
    PathTracerOutput out = render(s, settings);
    ASSERT_EQ(out.albedo.size(), 64u * 3);
    for (size_t p = 0; p < 64; ++p) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(out.albedo[p * 3 + c], color[c], 1e-5f);
        EXPECT_NEAR(out.normal[p * 3 + 2], 1.0f, 1e-5f);
        EXPECT_NEAR(out.depth[p], 4.0f, 1e-4f);  // camera-space z of the plane
    }
}

TEST_F(PathTracerTest, TheSameSeedGivesIdenticalPixels) {
    scene::LoadOptions load;
    load.aspect = 1.0f;
    const scene::Scene s =
        scene::loadScene(std::filesystem::path(RT_SOURCE_DIR) / "scenes" / "cornell_box.gltf", load);
    PathTracerSettings settings;
    settings.width = settings.height = 16;
    settings.samplesPerPixel = 4;
    RgbaImage a = render(s, settings).beauty;
    RgbaImage b = render(s, settings).beauty;
    settings.seed = 2;
    RgbaImage c = render(s, settings).beauty;
    EXPECT_EQ(a.rgba, b.rgba);
    EXPECT_NE(a.rgba, c.rgba);
    EXPECT_EQ(stats_.truncatedRays, 0u);
    EXPECT_EQ(stats_.nonFiniteSamples, 0u);
    EXPECT_EQ(stats_.extensionRays[0], 16u * 16 * 4);
}

}  // namespace
}  // namespace rt
