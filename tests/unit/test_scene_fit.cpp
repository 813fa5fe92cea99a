// A scene too large for the device is refused up front, naming its size and the device's limit.
#include <gtest/gtest.h>

#include "engine/render/scene_fit.h"
#include "engine/scene/scene.h"
#include "engine/vk/context.h"

namespace rt {
namespace {

scene::Scene gridScene(uint32_t triangles) {
    scene::Scene s;
    s.sourcePath = "big.glb";
    for (uint32_t i = 0; i < triangles; ++i) {
        float x = static_cast<float>(i);
        uint32_t b = static_cast<uint32_t>(s.positions.size());
        s.positions.insert(s.positions.end(), {{x, 0, 0}, {x + 1, 0, 0}, {x, 1, 0}});
        s.normals.insert(s.normals.end(), 3, {0, 0, 1});
        s.texcoords.insert(s.texcoords.end(), 3, {0, 0});
        s.triangles.push_back({b, b + 1, b + 2});
        s.triangleMaterials.push_back(0);
    }
    s.materials.emplace_back();
    return s;
}

DeviceInfo device(uint64_t heapBytes, uint64_t maxAllocation) {
    DeviceInfo d;
    d.name = "tiny GPU";
    d.heaps = {{heapBytes, true}, {heapBytes * 4, false}};
    d.maxMemoryAllocationSize = maxAllocation;
    return d;
}

TEST(SceneFit, FitsWhenTheDeviceIsLargeEnough) {
    EXPECT_EQ(sceneFitProblem(gridScene(1000), 1 << 20, device(1ull << 30, 1ull << 30)), "");
}

TEST(SceneFit, RefusesAScenePastDeviceMemoryNamingBothSizes) {
    std::string problem = sceneFitProblem(gridScene(20000), 0, device(1 << 20, 1 << 20));
    EXPECT_NE(problem.find("big.glb"), std::string::npos) << problem;
    EXPECT_NE(problem.find("tiny GPU"), std::string::npos) << problem;
    EXPECT_NE(problem.find("1.00 MiB"), std::string::npos) << problem;
}

TEST(SceneFit, FrameBuffersCountToo) {
    scene::Scene s = gridScene(10);
    EXPECT_EQ(sceneFitProblem(s, 0, device(64 << 20, 64 << 20)), "");
    EXPECT_NE(sceneFitProblem(s, 65ull << 20, device(64 << 20, 64 << 20)), "");
}

TEST(SceneFit, RefusesABufferPastTheLargestAllocation) {
    std::string problem = sceneFitProblem(gridScene(20000), 0, device(1ull << 34, 4096));
    EXPECT_NE(problem.find("allocates at most"), std::string::npos) << problem;
}

}  // namespace
}  // namespace rt
