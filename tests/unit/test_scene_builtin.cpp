// The built-in scenes in scenes/: the Cornell box (the default scene) and the furnace, checked against
// the numbers scenes/README.md states, and kept in step with tools/make_builtin_scenes.py.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>

#include "engine/scene/gltf_loader.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

using rt::test::sourcePath;

const Material* materialNamed(const Scene& s, const std::string& name) {
    for (const Material& m : s.materials) {
        if (m.name == name) return &m;
    }
    return nullptr;
}

glm::vec3 centroid(const Scene& s, size_t t) {
    return (s.positions[s.triangles[t].x] + s.positions[s.triangles[t].y] + s.positions[s.triangles[t].z]) /
           3.0f;
}

void expectNear(const glm::vec3& got, const glm::vec3& want, float tolerance) {
    EXPECT_NEAR(got.x, want.x, tolerance);
    EXPECT_NEAR(got.y, want.y, tolerance);
    EXPECT_NEAR(got.z, want.z, tolerance);
}

TEST(SceneBuiltin, CornellBoxHasTheClassicDimensionsMaterialsAndCamera) {
    const Scene s = loadScene(sourcePath("scenes/cornell_box.gltf"));
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    EXPECT_EQ(s.triangles.size(), 32u);
    expectNear(s.boundsMin, {0, 0, 0}, 1e-6f);
    expectNear(s.boundsMax, {5.56f, 5.488f, 5.592f}, 1e-5f);
    ASSERT_NE(materialNamed(s, "white"), nullptr);
    EXPECT_EQ(glm::vec3(materialNamed(s, "white")->baseColorFactor), glm::vec3(0.73f));
    EXPECT_EQ(glm::vec3(materialNamed(s, "red")->baseColorFactor), glm::vec3(0.63f, 0.065f, 0.05f));
    EXPECT_EQ(glm::vec3(materialNamed(s, "green")->baseColorFactor), glm::vec3(0.14f, 0.45f, 0.091f));
    for (const Material& m : s.materials) {
        if (!m.isDefault) {
            // Exactly Lambertian (KHR_materials_specular's factor 0 leaves no specular layer), as other
            // renderers' diffuse material, so their images of the box compare with ours.
            EXPECT_EQ(m.metallic, 0.0f) << m.name;
            EXPECT_EQ(m.roughness, 1.0f) << m.name;
            EXPECT_EQ(m.specularFactor, 0.0f) << m.name;
            EXPECT_EQ(m.transmission, 0.0f) << m.name;
        }
    }
    const Material* light = materialNamed(s, "light");
    ASSERT_NE(light, nullptr);
    expectNear(light->emissive, {17.0f, 12.0f, 4.0f}, 1e-5f);
    const std::vector<uint32_t> emitters = emissiveTriangles(s);
    ASSERT_EQ(emitters.size(), 2u);
    float area = 0.0f;
    for (uint32_t t : emitters) {
        const glm::vec3 a = s.positions[s.triangles[t].x], b = s.positions[s.triangles[t].y],
                        c = s.positions[s.triangles[t].z];
        area += 0.5f * glm::length(glm::cross(b - a, c - a));
        EXPECT_LT(glm::cross(b - a, c - a).y, 0.0f) << "the light faces down";
        EXPECT_NEAR(a.y, 5.487f, 1e-5f) << "just below the ceiling";
    }
    EXPECT_NEAR(area, 1.30f * 1.05f, 1e-4f);
    // Each emitter's power: area x pi x the mean of (17, 12, 4).
    for (const Emitter& e : s.emitters) {
        const glm::uvec3 t = s.triangles[e.triangle];
        const glm::vec3 a = s.positions[t.x];
        const float triangleArea = 0.5f * glm::length(glm::cross(s.positions[t.y] - a, s.positions[t.z] - a));
        EXPECT_NEAR(e.power, triangleArea * 3.14159265f * 11.0f, 1e-4f);
    }
    EXPECT_FALSE(s.environment.isDefault);
    EXPECT_EQ(s.environment.radiance, glm::vec3(0.0f));
    // The default-environment rule: the light gives the box's surfaces 0.084 of the default
    // environment's irradiance, eight times the threshold (gltf_scene_parts.cpp, chooseEnvironment).
    EXPECT_EQ(s.environment.decision,
              "the scene is lit by its emitters: 2 emissive triangles emit 47.2 W and give the surfaces a "
              "mean irradiance 0.0843 times the default environment's (threshold 0.04); no environment "
              "(--env adds one)");
}

TEST(SceneBuiltin, CornellBoxIsSeenThroughItsOpenSideWithRedOnTheLeft) {
    const Scene s = loadScene(sourcePath("scenes/cornell_box.gltf"));
    const Camera& c = s.camera;
    EXPECT_TRUE(c.fromFile);
    expectNear(c.position, {2.78f, 2.73f, -8.0f}, 1e-5f);
    const glm::vec3 forward = glm::normalize(c.target - c.position);
    expectNear(forward, {0, 0, 1}, 1e-6f);
    EXPECT_NEAR(c.fovYRadians, 2.0 * std::atan(12.5 / 35.0), 1e-6);
    const glm::vec3 right = glm::cross(forward, c.up);
    const Material* red = materialNamed(s, "red");
    for (size_t t = 0; t < s.triangles.size(); ++t) {
        const glm::vec3 n = s.normals[s.triangles[t].x];
        if (&s.materials[s.triangleMaterials[t]] == red) {
            EXPECT_LT(glm::dot(centroid(s, t) - c.target, right), 0.0f) << "red wall on the left";
        }
        // Every face is visible from inside the box or from outside a block: its shading normal and its
        // winding agree.
        const glm::vec3 a = s.positions[s.triangles[t].x];
        const glm::vec3 g = glm::cross(s.positions[s.triangles[t].y] - a, s.positions[s.triangles[t].z] - a);
        EXPECT_GT(glm::dot(g, n), 0.0f) << "triangle " << t;
    }
}

TEST(SceneBuiltin, TheFurnaceIsAClosedInwardFacingSphereWithAKnownAnswer) {
    const Scene s = loadScene(sourcePath("scenes/furnace.gltf"));
    EXPECT_TRUE(s.warnings.empty());
    EXPECT_EQ(s.triangles.size(), 1280u);
    // Closed and consistently wound: every directed edge once, its reverse once.
    std::map<std::pair<uint64_t, uint64_t>, int> edges;
    auto key = [&](uint32_t v) {
        const glm::vec3 p = s.positions[v] * 1e5f;
        return (static_cast<uint64_t>(std::lround(p.x) + 200000) << 40) ^
               (static_cast<uint64_t>(std::lround(p.y) + 200000) << 20) ^
               static_cast<uint64_t>(std::lround(p.z) + 200000);
    };
    for (const glm::uvec3& t : s.triangles) {
        for (int e = 0; e < 3; ++e) ++edges[{key(t[e]), key(t[(e + 1) % 3])}];
    }
    for (const auto& [edge, count] : edges) {
        EXPECT_EQ(count, 1);
        EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
    }
    for (size_t t = 0; t < s.triangles.size(); ++t) {
        const glm::vec3 n = s.normals[s.triangles[t].x];
        EXPECT_LT(glm::dot(n, centroid(s, t)), 0.0f) << "normals face the centre";
    }
    ASSERT_EQ(emissiveTriangles(s).size(), 1280u);
    const Material& m = s.materials[s.triangleMaterials[0]];
    const float albedo = m.baseColorFactor.r;
    EXPECT_EQ(albedo, 0.5f);
    EXPECT_EQ(m.emissive, glm::vec3(1.0f));
    EXPECT_EQ(m.metallic, 0.0f);
    EXPECT_FLOAT_EQ(m.emissive.r / (1.0f - albedo), 2.0f) << "the radiance scenes/README.md states";
    EXPECT_TRUE(s.camera.fromFile);
    EXPECT_LT(glm::length(s.camera.position), 0.5f);
}

std::string readText(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(SceneBuiltin, CommittedFilesMatchTheirGenerator) {
    if (std::system("python3 --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "python3 not found";
    rt::test::TempDir dir;
    const std::string command = "python3 '" + sourcePath("tools/make_builtin_scenes.py").string() +
                                "' --out-dir '" + dir.path().string() + "' > /dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0);
    for (const char* name : {"cornell_box.gltf", "furnace.gltf"}) {
        EXPECT_EQ(readText(dir / name), readText(sourcePath(std::string("scenes/") + name)))
            << name << " is stale: run python3 tools/make_builtin_scenes.py";
    }
}

}  // namespace
}  // namespace rt::scene
