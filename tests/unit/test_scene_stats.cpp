// The statistics text the app prints and the GPU footprint used to refuse oversized scenes.

#include <gtest/gtest.h>

#include "engine/scene/gltf_loader.h"
#include "engine/scene/scene_stats.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

TEST(SceneStats, NumbersAreGroupedAndSized) {
    EXPECT_EQ(withThousands(0), "0");
    EXPECT_EQ(withThousands(999), "999");
    EXPECT_EQ(withThousands(1000), "1,000");
    EXPECT_EQ(withThousands(10096000), "10,096,000");
    EXPECT_EQ(humanBytes(512), "512 B");
    EXPECT_EQ(humanBytes(3u << 20), "3.00 MiB");
}

TEST(SceneStats, TheTextNamesEveryCountBoundsAndPhase) {
    const Scene scene = loadScene(rt::test::sharedScene("2CylinderEngine/2CylinderEngine.glb"));
    const std::string text = formatLoadStats(scene);
    for (const char* part :
         {"triangles  110,336 of 121,496", "zero-area", "meshes     29 (67 instances), nodes 82",
          "materials 35", "textures 0", "0 punctual", "environment default constant (1, 1, 1)",
          "bounds     (-371.7,", "glTF camera 0 (node 81)", "gpu size", "load time", "parse", "textures",
          "geometry", "finish"}) {
        EXPECT_NE(text.find(part), std::string::npos) << "missing \"" << part << "\" in:\n" << text;
    }
    EXPECT_NE(text.back(), '\n');
}

TEST(SceneStats, GpuFootprintFollowsTheDocumentedSizes) {
    Scene s;
    s.positions.resize(10);
    s.normals.resize(10);
    s.texcoords.resize(10);
    s.triangles.resize(4);
    s.triangleMaterials.resize(4);
    s.materials.resize(2);
    Texture t;
    t.width = 4;
    t.height = 2;
    t.wantsMipmaps = false;
    s.textures.push_back(t);
    const GpuFootprint f = gpuFootprint(s);
    EXPECT_EQ(f.vertexBytes, 10u * (16 + 16 + 8));
    EXPECT_EQ(f.triangleBytes, 4u * (16 + 4 + 48));
    EXPECT_EQ(f.bvhBytes, 7u * 64 + 4u * 32 + 4u * 24);
    EXPECT_EQ(f.textureBytes, 32u);
    EXPECT_EQ(f.otherBytes, 2u * 96);
    EXPECT_EQ(sceneGpuBytes(s), f.totalBytes());
    EXPECT_EQ(f.largestBufferBytes, 7u * 64);
    s.tangents.resize(10);
    EXPECT_EQ(gpuFootprint(s).vertexBytes, 10u * (16 + 16 + 8 + 16));
}

}  // namespace
}  // namespace rt::scene
