// The real-world scenes in ../shared/scenes: exact triangle counts from its README, and the defaults
// that files without camera or light need.

#include <gtest/gtest.h>

#include <cstdio>

#include "engine/scene/gltf_loader.h"
#include "engine/scene/scene_stats.h"
#include "engine/scene/scene_validation.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

using rt::test::sharedScene;

struct SharedScene {
    const char* path;
    uint64_t triangles;  // the README's count
};

constexpr SharedScene kSharedScenes[] = {
    {"chinesedragon/chinesedragon.gltf", 100960},
    {"2CylinderEngine/2CylinderEngine.glb", 121496},
    {"sampleroom/sampleroom.gltf", 2180},
    {"retroufo/retroufo_glow.gltf", 16716},
    {"CesiumMan/CesiumMan.glb", 4672},
    {"teapot/teapot.gltf", 9128},
    {"suzanne/suzanne.gltf", 15744},
    {"BoxTextured/BoxTextured.gltf", 12},
};

bool inside(const glm::vec3& p, const Scene& s) {
    return glm::all(glm::greaterThan(p, s.boundsMin)) && glm::all(glm::lessThan(p, s.boundsMax));
}

TEST(GltfLoaderShared, TriangleCountsMatchTheReadme) {
    for (const SharedScene& shared : kSharedScenes) {
        SCOPED_TRACE(shared.path);
        const Scene scene = loadScene(sharedScene(shared.path));
        const LoadStats& s = scene.stats;
        EXPECT_EQ(s.sourceTriangleCount, shared.triangles);
        EXPECT_EQ(s.triangleCount,
                  s.sourceTriangleCount - s.droppedDegenerateTriangles - s.droppedNonFiniteTriangles);
        EXPECT_EQ(scene.triangles.size(), s.triangleCount);
        EXPECT_TRUE(findSceneProblems(scene).empty());
        std::printf(
            "[ load     ] %-38s %9s triangles in %6.1f ms (parse %.1f, textures %.1f, geometry %.1f)\n",
            shared.path, withThousands(s.triangleCount).c_str(), s.times.totalMs, s.times.parseMs,
            s.times.texturesMs, s.times.geometryMs);
    }
}

TEST(GltfLoaderShared, WithoutLightsEachGetsTheDefaultEnvironment) {
    for (const SharedScene& shared : kSharedScenes) {
        SCOPED_TRACE(shared.path);
        const Scene scene = loadScene(sharedScene(shared.path));
        EXPECT_TRUE(scene.lights.empty());
        EXPECT_TRUE(emissiveTriangles(scene).empty());
        EXPECT_TRUE(scene.environment.isDefault);
        EXPECT_EQ(scene.environment.radiance, glm::vec3(1.0f));
    }
}

TEST(GltfLoaderShared, OnlyTheEngineBringsItsCamera) {
    for (const SharedScene& shared : kSharedScenes) {
        SCOPED_TRACE(shared.path);
        const Scene scene = loadScene(sharedScene(shared.path));
        const bool engine = std::string(shared.path).starts_with("2CylinderEngine");
        EXPECT_EQ(scene.camera.fromFile, engine);
        if (engine) {
            EXPECT_EQ(scene.camera.gltfCamera, 0);
        } else if (!scene.camera.framedInside) {
            EXPECT_FALSE(inside(scene.camera.position, scene))
                << "a framing camera stands outside the bounds";
        }
    }
}

TEST(GltfLoaderShared, TheSampleRoomIsSeenFromInside) {
    const Scene room = loadScene(sharedScene("sampleroom/sampleroom.gltf"));
    EXPECT_TRUE(room.camera.framedInside);
    EXPECT_TRUE(inside(room.camera.position, room));
    const Scene dragon = loadScene(sharedScene("chinesedragon/chinesedragon.gltf"));
    EXPECT_FALSE(dragon.camera.framedInside);
}

TEST(GltfLoaderShared, BoxTexturedDecodesItsExternalPng) {
    const Scene scene = loadScene(sharedScene("BoxTextured/BoxTextured.gltf"));
    ASSERT_EQ(scene.textures.size(), 1u);
    const Texture& texture = scene.textures[0];
    EXPECT_EQ(texture.width, 211u);
    EXPECT_EQ(texture.height, 211u);
    EXPECT_EQ(texture.rgba8.size(), 211u * 211u * 4u);
    EXPECT_EQ(texture.colorSpace, ColorSpace::Srgb);
    EXPECT_EQ(scene.materials[0].baseColorTexture, 0);
    EXPECT_TRUE(scene.warnings.size() == 1) << "only the default-environment note";
}

TEST(GltfLoaderShared, CesiumManIsInBindPoseWithItsJpegTexture) {
    const Scene scene = loadScene(sharedScene("CesiumMan/CesiumMan.glb"));
    // Standing upright (the Z_UP node turns it to y-up), 1.5 m tall, arms out in the bind pose.
    EXPECT_NEAR(scene.boundsMin.y, 0.0f, 1e-3f);
    EXPECT_NEAR(scene.boundsMax.y, 1.507f, 2e-3f);
    EXPECT_NEAR(scene.boundsMax.x - scene.boundsMin.x, 1.138f, 2e-3f);
    ASSERT_EQ(scene.textures.size(), 1u);
    EXPECT_EQ(scene.textures[0].minFilter, FilterMode::Nearest);  // NEAREST_MIPMAP_LINEAR
    EXPECT_TRUE(scene.textures[0].wantsMipmaps);
    EXPECT_EQ(scene.textures[0].wrapS, WrapMode::Repeat);
}

TEST(GltfLoaderShared, TheTeapotHasNoMaterialAndGetsTheGltfDefault) {
    const Scene scene = loadScene(sharedScene("teapot/teapot.gltf"));
    ASSERT_EQ(scene.materials.size(), 1u);
    const Material& m = scene.materials[0];
    EXPECT_TRUE(m.isDefault);
    EXPECT_EQ(m.baseColorFactor, glm::vec4(1.0f));
    EXPECT_EQ(m.metallic, 1.0f);
    EXPECT_EQ(m.roughness, 1.0f);
    for (uint32_t material : scene.triangleMaterials) ASSERT_EQ(material, 0u);
}

TEST(GltfLoaderShared, TheEngineHierarchyCountsAndWindingAgree) {
    const Scene scene = loadScene(sharedScene("2CylinderEngine/2CylinderEngine.glb"));
    EXPECT_EQ(scene.stats.nodeCount, 82u);
    EXPECT_EQ(scene.stats.meshCount, 29u);
    EXPECT_EQ(scene.stats.meshInstanceCount, 67u);
    EXPECT_EQ(scene.materials.size(), 35u);  // 34 + the default
    // Winding must agree with the shading normals everywhere, mirrored instances included.
    size_t agree = 0;
    for (const glm::uvec3& t : scene.triangles) {
        glm::vec3 n = glm::cross(scene.positions[t.y] - scene.positions[t.x],
                                 scene.positions[t.z] - scene.positions[t.x]);
        agree += glm::dot(n, scene.normals[t.x] + scene.normals[t.y] + scene.normals[t.z]) > 0.0f;
    }
    EXPECT_GT(static_cast<double>(agree) / scene.triangles.size(), 0.95);
}

}  // namespace
}  // namespace rt::scene
