// A scene too large for the device is refused up front, naming its size and the device's limit.
#include <gtest/gtest.h>

#include <algorithm>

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

DeviceInfo lavapipe() {
    DeviceInfo d = device(2ull << 30, 2ull << 30);  // lavapipe reports a 2 GiB heap and allocation limit
    d.name = "llvmpipe";
    d.type = "CPU";
    d.maxTexelBufferElements = 128u << 20;
    return d;
}

TEST(SceneFit, ACpuDeviceIsBudgetedByAvailableHostMemoryNotItsHeapSize) {
    const scene::Scene s = gridScene(20000);  // about 7 MiB of device buffers
    DeviceInfo d = lavapipe();
    d.heaps = {{1 << 20, true}};              // a heap far too small, as a fixed report
    EXPECT_EQ(sceneFitProblem(s, 0, d, MemoryBudget{64ull << 20, "available host memory (MemAvailable)"}), "");
    const std::string problem = sceneFitProblem(s, 0, d, MemoryBudget{4ull << 20, "available host memory (MemAvailable)"});
    EXPECT_NE(problem.find("needs about"), std::string::npos) << problem;
    EXPECT_NE(problem.find("has 4.00 MiB (available host memory (MemAvailable))"), std::string::npos) << problem;
    // The default budget of a CPU device is read from /proc/meminfo, never the heap size.
    const MemoryBudget live = deviceMemoryBudget(d);
    EXPECT_EQ(live.source, "available host memory (MemAvailable)");
    EXPECT_GT(live.bytes, uint64_t{1} << 20);
}

TEST(SceneFit, AGpuWithTheMemoryBudgetExtensionIsBudgetedByIt) {
    DeviceInfo d = device(8ull << 30, 4ull << 30);
    d.deviceLocalBudgetBytes = 1 << 20;  // most of the heap used by other processes
    const MemoryBudget budget = deviceMemoryBudget(d);
    EXPECT_EQ(budget.bytes, 1u << 20);
    EXPECT_NE(sceneFitProblem(gridScene(20000), 0, d).find("VK_EXT_memory_budget"), std::string::npos);
    d.deviceLocalBudgetBytes = 0;  // no extension: the heap size
    EXPECT_EQ(deviceMemoryBudget(d).bytes, 8ull << 30);
}

TEST(SceneFit, EachBufferIsCheckedAgainstAllocationAndTexelLimits) {
    const DeviceInfo d = lavapipe();
    // tools/make_scene.py --dragons 10x20: 20,192,000 triangles, 10,111,800 vertices, within every
    // limit of lavapipe buffer by buffer.
    const std::vector<SceneBuffer> dragons = sceneBuffers(10'111'800, 20'192'000);
    EXPECT_EQ(bufferLimitProblem("dragons20m.glb", dragons, d), "");
    auto named = [&](const std::string& name) {
        return *std::find_if(dragons.begin(), dragons.end(), [&](const SceneBuffer& b) { return b.name == name; });
    };
    EXPECT_EQ(named("bvh/nodes").bytes, (20'192'000ull - 1) * 64) << "N - 1 nodes of both children's boxes";
    EXPECT_EQ(named("bvh/nodes").texels, (20'192'000ull - 1) * 4);
    EXPECT_EQ(named("trace/triangles").texels, 20'192'000ull * 3);
    EXPECT_EQ(named("scene/positions").texels, 10'111'800u);
    // 40 M triangles: the node array outgrows both a 2 GiB allocation and a 128 M texel view.
    const std::vector<SceneBuffer> huge = sceneBuffers(3, 40'000'000);
    EXPECT_EQ(bufferLimitProblem("huge.glb", huge, d),
              "huge.glb needs a 2.38 GiB buffer (bvh/nodes), but llvmpipe allocates at most 2.00 GiB at once");
    DeviceInfo larger = d;
    larger.maxMemoryAllocationSize = 4ull << 30;
    EXPECT_EQ(bufferLimitProblem("huge.glb", huge, larger),
              "huge.glb needs 159,999,996 texels in bvh/nodes, but llvmpipe binds at most 134,217,728 in a texel "
              "buffer (maxTexelBufferElements)");
    // The whole check runs them too, after the total.
    DeviceInfo fewTexels = d;
    fewTexels.maxTexelBufferElements = 1000;
    EXPECT_NE(sceneFitProblem(gridScene(2000), 0, fewTexels, MemoryBudget{1ull << 30, "test"})
                  .find("big.glb needs 6,000 texels in scene/positions"),
              std::string::npos);
}

TEST(SceneFit, MemAvailableIsReadFromMeminfo) {
    EXPECT_EQ(memAvailableBytes("MemTotal:       24563872 kB\nMemFree:  1 kB\nMemAvailable:   22301120 kB\n"),
              22301120ull * 1024);
    EXPECT_EQ(memAvailableBytes("MemTotal:       24563872 kB\n"), std::nullopt);
    EXPECT_EQ(memAvailableBytes("MemAvailable: kB\n"), std::nullopt);
}

}  // namespace
}  // namespace rt
