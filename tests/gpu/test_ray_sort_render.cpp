// Ray sorting never changes a pixel: the wavefront path tracer (engine/render/wavefront_renderer.h) with
// every --sort mode and way of using the order gives exactly the image of no sorting with the same seed,
// over several batches (so that `auto` tries both and decides), on the Cornell box with its area light
// (extension and shadow queues) and on a glTF scene with alpha-masked and transmissive materials.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "engine/bvh/build_options.h"
#include "engine/raysort/ray_sorter.h"
#include "engine/render/wavefront_renderer.h"
#include "engine/scene/gltf_loader.h"
#include "engine/scene/scene.h"
#include "engine/stats/stage_times.h"
#include "engine/vk/gpu_profiler.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

class RaySortRenderTest : public test::GpuTest {
protected:
    RgbaImage render(const scene::Scene& s, const PathTracerSettings& settings, RaySorter* sorter,
                     StageTimes* times = nullptr) {
        if (!renderer_) renderer_ = std::make_unique<WavefrontRenderer>(ctx(), BuildOptions{});
        renderer_->setRayReorder(sorter);
        GpuProfiler profiler(ctx());
        StageTimes local;
        RgbaImage image = renderer_->render(s, {}, settings, &profiler, times ? times : &local).beauty;
        renderer_->setRayReorder(nullptr);
        return image;
    }

private:
    std::unique_ptr<WavefrontRenderer> renderer_;
};

scene::Scene load(const std::filesystem::path& path) {
    scene::LoadOptions load;
    load.aspect = 1.0f;
    return scene::loadScene(path, load);
}

struct Variant {
    const char* name;
    RaySortMode mode;
    uint32_t packetSize;
    RayOrderUse use;
};

void expectSamePixels(const RgbaImage& a, const RgbaImage& b, const std::string& what) {
    ASSERT_EQ(a.rgba.size(), b.rgba.size()) << what;
    size_t differ = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        differ += std::memcmp(&a.rgba[i], &b.rgba[i], sizeof(float)) != 0 ? 1 : 0;
    EXPECT_EQ(differ, 0u) << what << ": channels that differ from --sort off";
}

TEST_F(RaySortRenderTest, EveryModeGivesTheImageOfNoSorting) {
    const scene::Scene s = load(std::filesystem::path(RT_SOURCE_DIR) / "scenes" / "cornell_box.gltf");
    PathTracerSettings settings;
    settings.width = settings.height = 24;
    settings.samplesPerPixel = 4;
    settings.maxDepth = 4;
    settings.seed = 7;
    settings.batchPaths = 24 * 12;  // 8 batches: auto traces unsorted, then tries sorting, then decides
    const RgbaImage reference = render(s, settings, nullptr);

    const Variant variants[] = {
        {"gl", RaySortMode::Gl, 0, RayOrderUse::Permutation},
        {"gl packets", RaySortMode::Gl, 16, RayOrderUse::Permutation},
        {"gl gathered", RaySortMode::Gl, 0, RayOrderUse::Gather},
        {"gl gathered packets", RaySortMode::Gl, 64, RayOrderUse::Gather},
        {"direct packets", RaySortMode::Direct, 8, RayOrderUse::Permutation},
        {"morton", RaySortMode::Morton, 0, RayOrderUse::Permutation},
        {"auto", RaySortMode::Auto, 0, RayOrderUse::Permutation},
    };
    for (const Variant& v : variants) {
        RaySortSettings rs;
        rs.mode = v.mode;
        rs.packetSize = v.packetSize;
        rs.orderUse = v.use;
        rs.fromBounce = 0;
        RaySorter sorter(ctx(), rs);
        StageTimes times;
        const RgbaImage image = render(s, settings, &sorter, &times);
        expectSamePixels(image, reference, v.name);
        // The sort ran: every queue of every bounce was sorted; auto traced each unsorted first, then
        // decided every queue, with a sorted trial at least for the one that traced longest.
        uint32_t queues = 0, triedQueues = 0;
        for (const RaySortQueueReport& r : sorter.reports()) {
            if (r.rays == 0) continue;
            ++queues;
            if (v.mode == RaySortMode::Auto) {
                EXPECT_TRUE(r.decided) << v.name << ": bounce " << r.bounce << (r.shadow ? " shadow" : "");
                EXPECT_GT(r.timedUnsortedRays, 0u);
                EXPECT_LT(r.sortedBatches, 8u);
                if (r.sortedBatches > 0) {
                    EXPECT_GT(r.timedSortedRays, 0u);
                    ++triedQueues;
                }
            } else {
                EXPECT_EQ(r.sortedBatches, 8u) << v.name << ": bounce " << r.bounce << (r.shadow ? " shadow" : "");
            }
        }
        EXPECT_GE(queues, 8u) << v.name << ": extension and shadow queues of bounces 0-3";
        if (v.mode == RaySortMode::Auto) {
            EXPECT_GE(triedQueues, 1u);
            bool hashed = false;
            for (const StageStat& stage : times.stages())
                hashed = hashed || stage.name.ends_with("sort/hash");
            EXPECT_TRUE(hashed) << "auto's trials show their steps in the stage times";
        } else {
            EXPECT_NE(times.find("pt/bounce1/sort/hash"), nullptr) << v.name;
            EXPECT_NE(times.find("pt/bounce1/shadow_sort/hash"), nullptr) << v.name;
        }
    }
}

// A render of fewer batches than kAutoSortMinBatches cannot amortize a sorted trial: auto traces every
// queue unsorted and keeps it so, which is --sort off's work.
TEST_F(RaySortRenderTest, AutoMakesNoTrialInAShortRender) {
    const scene::Scene s = load(std::filesystem::path(RT_SOURCE_DIR) / "scenes" / "cornell_box.gltf");
    PathTracerSettings settings;
    settings.width = settings.height = 24;
    settings.samplesPerPixel = 4;
    settings.maxDepth = 3;
    settings.batchPaths = 24 * 24;  // 4 batches
    RaySortSettings rs;
    rs.mode = RaySortMode::Auto;
    RaySorter sorter(ctx(), rs);
    StageTimes times;
    render(s, settings, &sorter, &times);
    uint32_t queues = 0;
    for (const RaySortQueueReport& r : sorter.reports()) {
        if (r.rays == 0 || r.bounce < rs.fromBounce) continue;
        ++queues;
        EXPECT_TRUE(r.decided) << "bounce " << r.bounce << (r.shadow ? " shadow" : "");
        EXPECT_FALSE(r.decision);
        EXPECT_EQ(r.sortedBatches, 0u);
    }
    EXPECT_GE(queues, 4u);
    for (const StageStat& stage : times.stages()) EXPECT_FALSE(stage.name.ends_with("sort/hash")) << stage.name;
}

// Alpha-masked and transmissive materials take other paths through the trace kernels (the alpha hook) and
// shade (refraction); the queues shrink unevenly. Sorted from bounce 1, the default.
TEST_F(RaySortRenderTest, AlphaAndTransmissionScenesKeepTheirPixels) {
    for (const char* name : {"AlphaBlendModeTest", "TransmissionTest"}) {
        const std::filesystem::path dir = std::filesystem::path(RT_SHARED_SCENES_DIR) / "khronos" / name;
        std::filesystem::path file;
        for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
            if (entry.path().extension() == ".gltf" || entry.path().extension() == ".glb")
                file = entry.path();
        ASSERT_FALSE(file.empty()) << dir;
        const scene::Scene s = load(file);
        PathTracerSettings settings;
        settings.width = settings.height = 20;
        settings.samplesPerPixel = 2;
        settings.maxDepth = 5;
        settings.batchPaths = 400;
        const RgbaImage reference = render(s, settings, nullptr);
        RaySortSettings rs;
        rs.mode = RaySortMode::Gl;
        rs.packetSize = 32;
        RaySorter sorter(ctx(), rs);
        expectSamePixels(render(s, settings, &sorter), reference, name);
    }
}

}  // namespace
}  // namespace rt
