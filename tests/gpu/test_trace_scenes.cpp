// Traversal on the shared scenes (../shared/scenes) against brute force over every triangle: random rays
// inside each scene's bounds and primary rays from its camera, through the GPU LBVH (built, laid out and
// gathered without leaving the GPU) and through the CPU binned-SAH tree; any hit against closest hit.
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/bvh/cpu_lbvh.h"
#include "engine/bvh/cpu_sah_builder.h"
#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/bvh/lbvh_builder.h"
#include "engine/passes/trace_gather_pass.h"
#include "engine/scene/gltf_loader.h"
#include "engine/trace/ray_sets.h"
#include "engine/vk/command_recorder.h"
#include "tests/support/gpu_test_env.h"
#include "tests/support/trace_test_gpu.h"

namespace rt {
namespace {

class TraceScenesTest : public test::GpuTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(TraceScenesTest, ClosestAndAnyHitEqualBruteForce) {
    scene::LoadOptions load;
    load.aspect = 1.0f;
    scene::Scene s = scene::loadScene(GetParam(), load);
    test::TestMesh mesh{s.positions, s.triangles};

    GpuSceneGeometry gpuScene = GpuSceneGeometry::upload(ctx(), s);
    LbvhBuilder builder(ctx(), BuildOptions{});
    TraceGatherPass gather(ctx());
    CommandRecorder rec(ctx());
    builder.record(rec, gpuScene);
    rec.barrier();
    TraceGeometry lbvh(ctx(), rec, gather, traceGpuBvh(builder.bvh(), gpuScene));
    rec.submitAndWait();
    BvhHost sahTree = buildBinnedSahCpu(triangleBoxes(s.positions, s.triangles));
    TraceGeometry sah(ctx(), s.positions, s.triangles, TraceHostBvh{sahTree.nodes, sahTree.primIndices});

    // Random rays from inside the (slightly grown) bounds, and a 24 x 24 image from the camera.
    glm::vec3 pad = 0.05f * (s.boundsMax - s.boundsMin);
    std::vector<gpu::Ray> rays = test::makeRandomRays(800, s.boundsMin - pad, s.boundsMax + pad, 77);
    std::vector<gpu::Ray> primary = trace::makePrimaryRays(s.camera, 24, 24);
    rays.insert(rays.end(), primary.begin(), primary.end());
    std::vector<gpu::Hit> want = test::bruteForceClosestAll(mesh, rays);
    uint32_t hits = 0;
    for (const gpu::Hit& h : want) hits += h.triangle != gpu::kHitMiss;
    EXPECT_GT(hits, rays.size() / 10) << "too few hits for a meaningful comparison";

    for (const TraceGeometry* g : {&lbvh, &sah}) {
        const char* tree = g == &lbvh ? "GPU LBVH" : "CPU SAH";
        TracePassOptions options;
        options.stackEntries = std::max(kDefaultTraceStackEntries, g->stackEntries());
        test::GpuTraceResult got = test::traceClosestOnGpu(ctx(), *g, rays, options);
        EXPECT_EQ(got.truncated, 0u) << tree;
        EXPECT_EQ(test::describeHitMismatches(got.hits, want, rays), "") << tree;
        // Any hit within the closest hit's distance (or unbounded): hit exactly when closest hit hits.
        test::GpuTraceResult any = test::traceAnyOnGpu(ctx(), *g, rays, options);
        for (size_t i = 0; i < rays.size(); ++i)
            ASSERT_EQ(any.occluders[i] != gpu::kHitMiss, want[i].triangle != gpu::kHitMiss)
                << tree << ", ray " << i;
    }
}

std::string sceneName(const ::testing::TestParamInfo<std::string>& info) {
    return std::filesystem::path(info.param).parent_path().filename().string();
}

INSTANTIATE_TEST_SUITE_P(Shared, TraceScenesTest, ::testing::ValuesIn(test::sharedScenePaths()), sceneName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(TraceScenesTest);

}  // namespace
}  // namespace rt
