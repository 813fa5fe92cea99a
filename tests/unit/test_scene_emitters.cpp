// Emitted power per triangle (the emissive texture integrated over each triangle's UV footprint) and
// the emitters' irradiance on the scene's surfaces, on scenes built by hand with known answers; and
// what the integration costs on a million emissive triangles (printed).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/scene/emitters.h"
#include "engine/scene/gltf_loader.h"
#include "engine/scene/scene_validation.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

constexpr float kPi = 3.14159265f;

// A width x height quad in the z = 0 plane facing +z, split along its (0, 0)-(1, 1) diagonal in UV:
// triangle 0 is below it (v < u), triangle 1 above. UV (0, 0) .. (1, 1) unless given.
Scene quad(const Material& material, float width = 1.0f, float height = 1.0f,
           const std::vector<glm::vec2>& uv = {{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
    Scene s;
    s.positions = {{0, 0, 0}, {width, 0, 0}, {width, height, 0}, {0, height, 0}};
    s.normals.assign(4, {0, 0, 1});
    s.texcoords = uv;
    s.triangles = {{0, 1, 2}, {0, 2, 3}};
    s.triangleMaterials = {0, 0};
    s.materials = {material};
    s.boundsMin = glm::vec3(0.0f);
    s.boundsMax = glm::vec3(width, height, 0.0f);
    return s;
}

Texture texture(uint32_t width, uint32_t height, uint8_t fill = 0) {
    Texture t;
    t.width = width;
    t.height = height;
    t.rgba8.assign(size_t{width} * height * 4, fill);
    return t;
}

void setTexel(Texture& t, uint32_t x, uint32_t y, uint8_t value) {
    uint8_t* p = &t.rgba8[(size_t{y} * t.width + x) * 4];
    p[0] = p[1] = p[2] = value;
    p[3] = 255;
}

Material emissiveMaterial(glm::vec3 emissive, int32_t emissiveTexture = kNoTexture) {
    Material m;
    m.emissive = emissive;
    m.emissiveTexture = emissiveTexture;
    return m;
}

TEST(SceneEmitters, AFactorAloneEmitsAreaTimesPiTimesTheMeanOfItsChannels) {
    Scene s = quad(emissiveMaterial({3.0f, 1.5f, 0.0f}), 2.0f, 1.0f);
    s.materials.push_back(Material{});  // a second, dark material on a third triangle
    s.triangles.push_back({1, 2, 3});
    s.triangleMaterials.push_back(1);
    const std::vector<Emitter> emitters = findEmitters(s);
    ASSERT_EQ(emitters.size(), 2u);
    EXPECT_EQ(emitters[0].triangle, 0u);
    EXPECT_EQ(emitters[1].triangle, 1u);
    EXPECT_NEAR(emitters[0].power, 1.0f * kPi * 1.5f, 1e-5f);  // area 1, mean radiance (3 + 1.5 + 0) / 3
    EXPECT_NEAR(emitters[1].power, 1.0f * kPi * 1.5f, 1e-5f);
    EXPECT_TRUE(findEmitters(quad(Material{})).empty());
}

TEST(SceneEmitters, SrgbTexelsAreDecodedBeforeTheyMultiplyTheFactor) {
    Scene s = quad(emissiveMaterial(glm::vec3(2.0f), 0));
    s.textures.push_back(texture(4, 4, 128));
    const std::vector<Emitter> emitters = findEmitters(s);
    ASSERT_EQ(emitters.size(), 2u);
    const float linear = std::pow((128.0f / 255.0f + 0.055f) / 1.055f, 2.4f);  // 0.2158
    EXPECT_NEAR(emitters[0].power, 0.5f * kPi * 2.0f * linear, 1e-5f);
    s.textures[0].colorSpace = ColorSpace::Linear;
    EXPECT_NEAR(findEmitters(s)[0].power, 0.5f * kPi * 2.0f * 128.0f / 255.0f, 1e-5f);
}

// DamagedHelmet's case: an emissive factor of 1 over a texture that is black but for one texel. Only the
// triangle under the texel emits, with the texel's share of the power (the box-filtered texture's, also
// where the sampler filters bilinearly).
TEST(SceneEmitters, ADecalLightsOnlyTheTriangleThatHoldsIt) {
    for (FilterMode filter : {FilterMode::Nearest, FilterMode::Linear}) {
        SCOPED_TRACE(filter == FilterMode::Nearest ? "nearest" : "linear");
        Scene s = quad(emissiveMaterial(glm::vec3(1.0f), 0));
        s.textures.push_back(texture(4, 4));
        s.textures[0].magFilter = filter;
        setTexel(s.textures[0], 3, 0, 255);  // u 0.75..1, v 0..0.25: below the diagonal
        const std::vector<Emitter> emitters = findEmitters(s);
        ASSERT_EQ(emitters.size(), 1u);
        EXPECT_EQ(emitters[0].triangle, 0u);
        // The texel is 1/16 of the texture, 1/8 of the triangle's half.
        EXPECT_NEAR(emitters[0].power, 0.5f * kPi * 0.125f, 1e-4f * 0.5f * kPi * 0.125f);
    }
}

TEST(SceneEmitters, ATriangleOverAFewTexelsSeesTheOneThatIsLit) {
    // A 64 x 64 texture lit at texel (32, 32); the triangle covers texels 31..35 in u and v (area 8).
    const float t = 1.0f / 64.0f;
    Scene s = quad(emissiveMaterial(glm::vec3(1.0f), 0), 1.0f, 1.0f,
                   {{31 * t, 31 * t}, {35 * t, 31 * t}, {31 * t, 35 * t}, {31 * t, 35 * t}});
    s.triangles = {{0, 1, 2}};
    s.triangleMaterials = {0};
    s.textures.push_back(texture(64, 64));
    s.textures[0].magFilter = FilterMode::Nearest;
    setTexel(s.textures[0], 32, 32, 255);
    const std::vector<Emitter> emitters = findEmitters(s);
    ASSERT_EQ(emitters.size(), 1u);
    const float area = 0.5f;  // the triangle (0, 0) (1, 0) (1, 1) in world space
    EXPECT_NEAR(emitters[0].power / (area * kPi), 1.0f / 8.0f, 1e-5f);
}

TEST(SceneEmitters, ALargeTriangleIntegratesAOneTexelDecalThroughTheMipChain) {
    Scene s = quad(emissiveMaterial(glm::vec3(1.0f), 0), 10.0f, 10.0f);
    s.textures.push_back(texture(1024, 1024));
    setTexel(s.textures[0], 920, 100, 255);
    const std::vector<Emitter> emitters = findEmitters(s);
    ASSERT_EQ(emitters.size(), 1u) << "the other triangle's texels are all black";
    EXPECT_EQ(emitters[0].triangle, 0u);
    // One texel of 1024^2 over half of the texture: mean 2 / 1024^2 over 50 m^2.
    const float expected = 50.0f * kPi * 2.0f / (1024.0f * 1024.0f);
    EXPECT_NEAR(emitters[0].power, expected, 1e-4f * expected);
}

TEST(SceneEmitters, TheSlotsTransformAndCoordinateSetPlaceTheDecal) {
    Material material = emissiveMaterial(glm::vec3(1.0f), 0);
    Scene s = quad(material);
    s.textures.push_back(texture(4, 4));
    s.textures[0].magFilter = FilterMode::Nearest;
    setTexel(s.textures[0], 3, 0, 255);
    ASSERT_EQ(findEmitters(s).at(0).triangle, 0u);
    // Rotating by pi about the origin and offsetting by (1, 1) maps uv to 1 - uv: texel (3, 0) now
    // lies above the diagonal, on triangle 1.
    s.materials[0].emissiveUv.rotation = kPi;
    s.materials[0].emissiveUv.offset = {1.0f, 1.0f};
    std::vector<Emitter> emitters = findEmitters(s);
    ASSERT_EQ(emitters.size(), 1u);
    EXPECT_EQ(emitters[0].triangle, 1u);
    // A TEXCOORD_1 set of 1 - uv does the same without a transform; set 0 is then not read.
    s.materials[0].emissiveUv = TextureTransform{};
    s.materials[0].emissiveUv.texCoord = 1;
    s.texcoords1 = {{1, 1}, {0, 1}, {0, 0}, {1, 0}};
    emitters = findEmitters(s);
    ASSERT_EQ(emitters.size(), 1u);
    EXPECT_EQ(emitters[0].triangle, 1u);
}

TEST(SceneEmitters, WrapModesDecideWhatCoordinatesOutsideTheTextureRead) {
    // Left texel black, right texel white; the triangle's UVs all lie in u 1.1 .. 1.4.
    Scene s = quad(emissiveMaterial(glm::vec3(1.0f), 0), 1.0f, 1.0f,
                   {{1.1f, 0.2f}, {1.4f, 0.2f}, {1.4f, 0.8f}, {1.1f, 0.8f}});
    s.textures.push_back(texture(2, 1));
    s.textures[0].magFilter = FilterMode::Nearest;
    setTexel(s.textures[0], 1, 0, 255);
    auto meanRadiance = [&](WrapMode mode) {
        s.textures[0].wrapS = mode;
        const std::vector<Emitter> emitters = findEmitters(s);
        return emitters.empty() ? 0.0f : emitters[0].power / (0.5f * kPi);
    };
    EXPECT_NEAR(meanRadiance(WrapMode::Repeat), 0.0f, 1e-6f) << "u 0.1 .. 0.4: the black texel";
    EXPECT_NEAR(meanRadiance(WrapMode::ClampToEdge), 1.0f, 1e-6f) << "the right edge";
    EXPECT_NEAR(meanRadiance(WrapMode::MirroredRepeat), 1.0f, 1e-6f) << "u 0.9 .. 0.6";
}

// Two unit squares facing each other a unit apart: the emitting one (radiance 1, power pi) puts
// F = 0.19982 of its power on the other (the parallel-rectangle form factor), and none on itself.
TEST(SceneEmitters, ParallelSquaresReceiveTheirFormFactorsShare) {
    Scene s = quad(emissiveMaterial(glm::vec3(1.0f)));
    s.positions.insert(s.positions.end(), {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}});
    s.normals.insert(s.normals.end(), 4, {0, 0, -1});
    s.texcoords.resize(8, glm::vec2(0.0f));
    s.triangles.insert(s.triangles.end(), {{4, 6, 5}, {4, 7, 6}});
    s.materials.push_back(Material{});
    s.triangleMaterials.insert(s.triangleMaterials.end(), {1, 1});
    s.emitters = findEmitters(s);
    const EmitterLighting lighting = estimateEmitterLighting(s);
    EXPECT_NEAR(lighting.powerW, kPi, 1e-5);
    EXPECT_EQ(lighting.receiverSamples, kReceiverSamples);
    EXPECT_EQ(lighting.emitterSamples, kEmitterSamples);
    // Mean over both squares: pi x F on one, 0 on the other.
    EXPECT_NEAR(lighting.meanIrradiance, kPi * 0.19982 / 2.0, 0.03 * kPi * 0.19982 / 2.0);
    EXPECT_NEAR(lighting.ratioToEnvironment * kPi, lighting.meanIrradiance, 1e-6);
}

TEST(SceneEmitters, AClosedSphereOfUnitRadianceGivesWhatTheDefaultEnvironmentWould) {
    const Scene furnace = loadScene(rt::test::sourcePath("scenes/furnace.gltf"));
    EXPECT_NEAR(estimateEmitterLighting(furnace).ratioToEnvironment, 1.0, 0.05);
}

TEST(SceneEmitters, LightFromTheOutsideOfAConvexModelReachesNoneOfItsSurfaces) {
    // A tetrahedron wound outwards, every face emitting.
    Scene s;
    s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    s.normals.assign(4, glm::vec3(0, 0, 1));
    s.texcoords.assign(4, glm::vec2(0));
    s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    s.triangleMaterials.assign(4, 0);
    s.materials = {emissiveMaterial(glm::vec3(1.0f))};
    s.emitters = findEmitters(s);
    ASSERT_EQ(s.emitters.size(), 4u);
    const EmitterLighting lighting = estimateEmitterLighting(s);
    EXPECT_GT(lighting.powerW, 0.0);
    EXPECT_EQ(lighting.meanIrradiance, 0.0);
    EXPECT_EQ(estimateEmitterLighting(quad(Material{})).meanIrradiance, 0.0) << "no emitters";
}

// A grid of 2 x columns x rows triangles over [0, 1]^2 in UV (or, with `wholeTexturePerTriangle`, each
// triangle spanning the whole texture), emitting through a 1024 x 1024 texture lit in one texel of 64,
// or with `noise`, one in which neighbouring texels differ (no box under a triangle is uniform, so every
// triangle is clipped texel by texel: the integration's worst case).
Scene emissiveGrid(uint32_t columns, uint32_t rows, bool textured, bool wholeTexturePerTriangle,
                   bool noise = false) {
    Scene s;
    for (uint32_t r = 0; r <= rows; ++r) {
        for (uint32_t c = 0; c <= columns; ++c) {
            s.positions.push_back({c * 0.01f, r * 0.01f, 0.0f});
            s.texcoords.push_back(wholeTexturePerTriangle
                                      ? glm::vec2(static_cast<float>(c % 2), static_cast<float>(r % 2))
                                      : glm::vec2(c / float(columns), r / float(rows)));
        }
    }
    s.normals.assign(s.positions.size(), {0, 0, 1});
    for (uint32_t r = 0; r < rows; ++r) {
        for (uint32_t c = 0; c < columns; ++c) {
            const uint32_t v = r * (columns + 1) + c;
            s.triangles.push_back({v, v + 1, v + columns + 2});
            s.triangles.push_back({v, v + columns + 2, v + columns + 1});
        }
    }
    s.triangleMaterials.assign(s.triangles.size(), 0);
    s.materials = {emissiveMaterial(glm::vec3(1.0f), textured ? 0 : kNoTexture)};
    if (textured) {
        s.textures.push_back(texture(1024, 1024));
        for (uint32_t y = 0; y < 1024; ++y) {
            for (uint32_t x = 0; x < 1024; ++x) {
                if (noise) {
                    setTexel(s.textures[0], x, y, static_cast<uint8_t>(1 + (x * 7 + y * 13) % 255));
                } else if (x % 8 == 0 && y % 8 == 0) {
                    setTexel(s.textures[0], x, y, 255);
                }
            }
        }
    }
    s.boundsMin = glm::vec3(0.0f);
    s.boundsMax = glm::vec3(columns * 0.01f, rows * 0.01f, 0.0f);
    return s;
}

TEST(SceneEmitters, AMillionEmissiveTrianglesIntegrateQuickly) {
    struct Case {
        const char* name;
        bool textured;
        bool wholeTexture;
        bool noise;
    };
    for (const Case& c : {Case{"factor only", false, false, false},
                          Case{"about 2 texels each", true, false, false},
                          Case{"2 texels each, no two alike", true, false, true},
                          Case{"the whole texture each", true, true, false}}) {
        SCOPED_TRACE(c.name);
        Scene s = emissiveGrid(1000, 500, c.textured, c.wholeTexture, c.noise);
        const auto start = std::chrono::steady_clock::now();
        s.emitters = findEmitters(s);
        const auto integrated = std::chrono::steady_clock::now();
        const EmitterLighting lighting = estimateEmitterLighting(s);
        const auto estimated = std::chrono::steady_clock::now();
        const double integrateMs = std::chrono::duration<double, std::milli>(integrated - start).count();
        const double estimateMs = std::chrono::duration<double, std::milli>(estimated - integrated).count();
        std::printf("[ timing   ] 1M emissive triangles, %s: power %.1f ms, irradiance estimate %.1f ms\n",
                    c.name, integrateMs, estimateMs);
        EXPECT_GT(s.emitters.size(), 0u);
        EXPECT_EQ(lighting.meanIrradiance, 0.0) << "a flat grid does not light itself";
        // The grid's power is its area x pi x the texture's mean (one lit texel in 64, exactly so once
        // every triangle sees the whole texture); a factor alone gives area x pi.
        double power = 0.0;
        for (const Emitter& e : s.emitters) power += e.power;
        double textureMean = 1.0;
        if (c.textured) {
            textureMean = 0.0;
            for (size_t i = 0; i < s.textures[0].rgba8.size(); i += 4) {
                const float v = s.textures[0].rgba8[i] / 255.0f;
                textureMean += v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
            }
            textureMean /= 1024.0 * 1024.0;
        }
        const double expected = 10.0 * 5.0 * kPi * textureMean;
        EXPECT_NEAR(power, expected, 1e-3 * expected);
        EXPECT_LT(integrateMs, 10000.0) << "pathologically slow; see the printed figure for the real cost";
    }
}

TEST(SceneEmitters, TheLoaderFillsTheEmittersAndCountsThem) {
    rt::test::GltfBuilder b;
    const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, true);
    const int uv = b.addVec2({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    std::vector<uint8_t> texels(4 * 4 * 4, 0);
    texels[(0 * 4 + 3) * 4 + 0] = texels[(0 * 4 + 3) * 4 + 1] = texels[(0 * 4 + 3) * 4 + 2] = 255;
    const int tex = b.addTexture(rt::test::encodePng(4, 4, texels), {{"magFilter", 9728}});
    b.addMaterial({{"emissiveFactor", {1, 1, 1}}, {"emissiveTexture", {{"index", tex}}}});
    const int mesh = b.addMesh({rt::test::GltfBuilder::primitive({{"POSITION", pos}, {"TEXCOORD_0", uv}},
                                                                  b.addIndices({0, 1, 2, 0, 2, 3}), 0)});
    b.addScene({b.addNode({{"mesh", mesh}})});
    const Scene s = rt::test::loadBuilt(b);
    ASSERT_EQ(s.emitters.size(), 1u) << "the decal's triangle only";
    EXPECT_EQ(s.stats.emissiveTriangleCount, 1u);
    EXPECT_EQ(emissiveTriangles(s), std::vector<uint32_t>{s.emitters[0].triangle});
    EXPECT_TRUE(findSceneProblems(s).empty());
}

}  // namespace
}  // namespace rt::scene
