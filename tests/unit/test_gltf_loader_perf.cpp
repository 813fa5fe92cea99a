// Load time of a 1M-triangle .glb (printed; asserted only against pathological slowness) and the
// large-scene generator tools/make_scene.py.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "engine/scene/gltf_loader.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

using rt::test::GltfBuilder;

// A 1000 x 500 grid of quads: 1,000,000 triangles over 501,501 shared vertices, with normals and UVs.
GltfBuilder millionTriangleGrid() {
    constexpr uint32_t kColumns = 1000, kRows = 500;
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    for (uint32_t r = 0; r <= kRows; ++r) {
        for (uint32_t c = 0; c <= kColumns; ++c) {
            positions.push_back({c * 0.01f, r * 0.01f, 0.001f * static_cast<float>((c * 7 + r * 3) % 11)});
            normals.push_back({0, 0, 1});
            uvs.push_back({c / float(kColumns), r / float(kRows)});
        }
    }
    std::vector<uint32_t> indices;
    indices.reserve(size_t{kColumns} * kRows * 6);
    for (uint32_t r = 0; r < kRows; ++r) {
        for (uint32_t c = 0; c < kColumns; ++c) {
            const uint32_t v = r * (kColumns + 1) + c;
            indices.insert(indices.end(),
                           {v, v + 1, v + kColumns + 2, v, v + kColumns + 2, v + kColumns + 1});
        }
    }
    GltfBuilder b;
    const int mesh = b.addMesh({GltfBuilder::primitive({{"POSITION", b.addVec3(positions, true)},
                                                        {"NORMAL", b.addVec3(normals)},
                                                        {"TEXCOORD_0", b.addVec2(uvs)}},
                                                       b.addIndices(indices))});
    b.addScene({b.addNode({{"mesh", mesh}})});
    return b;
}

TEST(GltfLoaderPerf, AMillionTriangleGlbLoadsQuickly) {
    rt::test::TempDir dir;
    millionTriangleGrid().writeGlb(dir / "grid.glb");
    const Scene scene = loadScene(dir / "grid.glb");
    ASSERT_EQ(scene.triangles.size(), 1000000u);
    const LoadPhaseTimes& t = scene.stats.times;
    std::printf("[ timing   ] 1M-triangle glb: %.1f ms (read %.1f, parse %.1f, geometry %.1f, finish %.1f)\n",
                t.totalMs, t.readMs, t.parseMs, t.geometryMs, t.finishMs);
    EXPECT_LT(t.totalMs, 5000.0) << "pathologically slow; the target is well under a second in Release";
}

// Runs make_scene.py and returns the triangle count it printed, or -1.
long long runMakeScene(const std::string& arguments, const std::filesystem::path& output) {
    const std::string command = "python3 '" + rt::test::sourcePath("tools/make_scene.py").string() + "' " +
                                arguments + " '" + output.string() + "'";
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    if (!pipe) return -1;
    char line[512] = {};
    if (!std::fgets(line, sizeof line, pipe.get())) return -1;
    const std::string text(line);
    const size_t colon = text.rfind(": ");
    return colon == std::string::npos ? -1 : std::atoll(text.c_str() + colon + 2);
}

TEST(GltfLoaderPerf, TheSceneGeneratorWritesWhatItCounts) {
    if (std::system("python3 --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "python3 not found";
    rt::test::TempDir dir;
    struct Case {
        std::string arguments;
        const char* file;
        uint64_t triangles;
    };
    const Case cases[] = {{"--dragons 2x1", "dragons.glb", 2 * 100960},
                          {"--spheres 3 --subdiv 2", "spheres.gltf", 3 * 320},
                          {"--random-triangles 1000 --seed 7", "random.glb", 1000}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.arguments);
        EXPECT_EQ(runMakeScene(c.arguments, dir / c.file), static_cast<long long>(c.triangles));
        const Scene scene = loadScene(dir / c.file);
        EXPECT_EQ(scene.stats.sourceTriangleCount, c.triangles);
    }
    const Scene dragons = loadScene(dir / "dragons.glb");
    EXPECT_EQ(dragons.stats.meshCount, 2u) << "instances share the dragon's meshes";
    EXPECT_EQ(dragons.stats.meshInstanceCount, 4u);
}

}  // namespace
}  // namespace rt::scene
