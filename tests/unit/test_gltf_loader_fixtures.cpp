// The committed fixtures in tests/fixtures/gltf (also the fuzzer's seeds) load as described.

#include <gtest/gtest.h>

#include "engine/scene/gltf_loader.h"
#include "engine/scene/scene_validation.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

std::filesystem::path fixture(const char* name) {
    return rt::test::sourcePath(std::string("tests/fixtures/gltf/") + name);
}

TEST(GltfLoaderFixtures, TheSmallestFileIsOneTriangle) {
    const Scene s = loadScene(fixture("triangle.gltf"));
    EXPECT_EQ(s.triangles.size(), 1u);
    EXPECT_TRUE(s.environment.isDefault);
    EXPECT_TRUE(s.environment.decision.starts_with("no emissive triangle and no punctual light"));
}

TEST(GltfLoaderFixtures, TheTexturedQuadUsesEveryTextureSlot) {
    const Scene s = loadScene(fixture("textured_quad.glb"));
    EXPECT_TRUE(findSceneProblems(s).empty());
    ASSERT_EQ(s.textures.size(), 2u);  // sRGB base colour; linear metallic-roughness and normal share one
    const Material& m = s.materials[0];
    EXPECT_EQ(s.textures[static_cast<size_t>(m.baseColorTexture)].colorSpace, ColorSpace::Srgb);
    EXPECT_EQ(m.metallicRoughnessTexture, m.normalTexture);
    EXPECT_EQ(s.textures[0].rgba8,
              (std::vector<uint8_t>{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128}));
    EXPECT_EQ(s.tangents.size(), s.positions.size());
    EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
    EXPECT_TRUE(s.camera.fromFile);
}

TEST(GltfLoaderFixtures, TheKitchenSinkHasEverythingAtOnce) {
    const Scene s = loadScene(fixture("kitchen_sink.gltf"));
    EXPECT_TRUE(findSceneProblems(s).empty());
    EXPECT_EQ(s.triangles.size(), 13u);  // (strip 3 + fan 3) x 2 instances + the morphed triangle
    EXPECT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(emissiveTriangles(s).size(), 6u);
    EXPECT_EQ(s.materials[0].emissive, glm::vec3(8.0f, 4.0f, 2.0f));
    EXPECT_EQ(s.materials[1].alphaMode, AlphaMode::Blend);
    ASSERT_EQ(s.warnings.size(), 2u);
    EXPECT_NE(s.warnings[0].find("mode POINTS is not rendered"), std::string::npos);
    EXPECT_NE(s.warnings[1].find("node 2, mesh 1: morph targets are shown at the node's weights (1)"),
              std::string::npos)
        << s.warnings[1];
    EXPECT_EQ(s.stats.emissiveTriangleCount, 6u);
    EXPECT_EQ(s.environment.decision, "3 punctual lights light the scene: no environment (--env adds one)");
}

}  // namespace
}  // namespace rt::scene
