// Pipelines, the pipeline cache, dispatch folding, device addresses past maxStorageBufferRange, nested
// timestamp scopes and the default job's test image.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/passes/test_pattern_pass.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "engine/vk/gpu_profiler.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/fill_pattern.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

uint32_t pcgHash(uint32_t v) {
    uint32_t state = v * 747796405u + 2891336453u;
    uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}
uint32_t hashCombine(uint32_t a, uint32_t b) { return pcgHash(a ^ (b + 0x9e3779b9u + (a << 6) + (a >> 2))); }

class EngineTest : public test::GpuTest {};

ComputePipeline fillPipeline(const Context& ctx) {
    return ComputePipeline(ctx, PipelineDesc{"test/fill_pattern", 64, sizeof(gpu::FillPatternPush)});
}

TEST_F(EngineTest, LargeDispatchFoldsIntoTwoDimensions) {
    // 2^23 + 5 invocations = 131073 groups of 64: more than maxComputeWorkGroupCount[0] on lavapipe.
    const uint32_t count = (1u << 23) + 5;
    Buffer target(ctx(), uint64_t(count) * 4, MemoryUsage::DeviceLocal, "test/fold");
    ComputePipeline pipeline = fillPipeline(ctx());
    CommandRecorder rec(ctx());
    rec.fill(target, 0);
    rec.barrier();
    rec.bind(pipeline);
    rec.push(gpu::FillPatternPush{target.address(), 0, count, 99});
    rec.dispatchThreads(count);
    rec.submitAndWait();
    auto values = target.download<uint32_t>(count);
    size_t wrong = 0;
    for (uint32_t i = 0; i < count; ++i) wrong += values[i] != hashCombine(i, 99);
    EXPECT_EQ(wrong, 0u);
}

TEST_F(EngineTest, IndirectDispatchReadsGroupCountsWrittenOnTheGpu) {
    const uint32_t count = 1000;
    Buffer target(ctx(), count * 4, MemoryUsage::DeviceLocal, "test/indirect");
    Buffer args(ctx(), 12, MemoryUsage::DeviceLocal, "test/indirect-args");
    Buffer groups(ctx(), 4, MemoryUsage::Upload, "test/indirect-groups");
    uint32_t groupCount = (count + 63) / 64;
    groups.upload(&groupCount, 4);
    ComputePipeline pipeline = fillPipeline(ctx());
    CommandRecorder rec(ctx());
    rec.fill(target, 0);
    rec.fill(args, 1);  // y = z = 1 ...
    rec.barrier();
    rec.copy(groups, args, 4);  // ... and x comes from another buffer, as a GPU-side count would
    rec.barrier();
    rec.bind(pipeline);
    rec.push(gpu::FillPatternPush{target.address(), 0, count, 3});
    rec.dispatchIndirect(args);
    rec.submitAndWait();
    auto values = target.download<uint32_t>(count);
    for (uint32_t i = 0; i < count; ++i) ASSERT_EQ(values[i], hashCombine(i, 3)) << i;
}

TEST_F(EngineTest, ShadersReachPastMaxStorageBufferRange) {
    uint64_t bytes = ctx().info().maxStorageBufferRange + (32ull << 20);
    uint64_t count = bytes / 4;
    Buffer target(ctx(), count * 4, MemoryUsage::DeviceLocal, "test/past-range");
    ComputePipeline pipeline = fillPipeline(ctx());
    CommandRecorder rec(ctx());
    rec.bind(pipeline);
    // Only the slice straddling the range boundary is written by the GPU; the rest is checked untouched.
    uint64_t first = ctx().info().maxStorageBufferRange / 4 - 1000;
    uint32_t sliceCount = 4000000;
    rec.fill(target, 0xdeadbeef);
    rec.barrier();
    rec.push(gpu::FillPatternPush{target.address(), first, sliceCount, 5});
    rec.dispatchThreads(sliceCount);
    rec.submitAndWait();
    auto slice = target.download<uint32_t>(sliceCount + 2, (first - 1) * 4);
    EXPECT_EQ(slice.front(), 0xdeadbeefu);
    EXPECT_EQ(slice.back(), 0xdeadbeefu);
    size_t wrong = 0;
    for (uint32_t i = 0; i < sliceCount; ++i) wrong += slice[i + 1] != hashCombine(uint32_t(first + i), 5);
    EXPECT_EQ(wrong, 0u);
}

TEST_F(EngineTest, PipelineCacheIsWrittenAndReloadedForTheSameDevice) {
    auto dir = test::makeTempDir("cache-reuse");
    ContextOptions options;
    options.pipelineCacheDir = dir;
    std::filesystem::path path;
    {
        Context first(options);
        EXPECT_EQ(first.pipelineCacheBytesLoaded(), 0u);
        ComputePipeline p = fillPipeline(first);
        path = first.pipelineCachePath();
    }  // saved on destruction
    ASSERT_TRUE(std::filesystem::exists(path));
    auto written = std::filesystem::file_size(path);
    EXPECT_GE(written, 32u);  // at least the Vulkan cache header
    EXPECT_NE(path.filename().string().find("pipelines-"), std::string::npos);
    {
        Context second(options);
        EXPECT_EQ(second.pipelineCachePath(), path);
        EXPECT_EQ(second.pipelineCacheBytesLoaded(), written);
        ComputePipeline p = fillPipeline(second);
        EXPECT_NE(p.handle(), VK_NULL_HANDLE);
    }
    // A corrupt cache file is ignored rather than failing the run.
    { std::FILE* f = std::fopen(path.c_str(), "wb"); std::fputs("garbage", f); std::fclose(f); }
    Context third(options);
    EXPECT_EQ(third.pipelineCacheBytesLoaded(), 0u);
    ComputePipeline p = fillPipeline(third);
    EXPECT_NE(p.handle(), VK_NULL_HANDLE);
}

TEST_F(EngineTest, NestedTimestampScopesGetHierarchicalNamesAndConsistentTimes) {
    const uint32_t count = 1u << 20;
    Buffer target(ctx(), count * 4, MemoryUsage::DeviceLocal, "test/scopes");
    ComputePipeline pipeline = fillPipeline(ctx());
    GpuProfiler profiler(ctx());
    CommandRecorder rec(ctx(), &profiler);
    StageTimes times;
    for (int frame = 0; frame < 2; ++frame) {
        {
            auto outer = rec.scope("outer");
            rec.bind(pipeline);
            for (int i = 0; i < 3; ++i) {
                auto inner = rec.scope("inner");
                rec.push(gpu::FillPatternPush{target.address(), 0, count, uint32_t(i)});
                rec.dispatchThreads(count);
                rec.barrier();
            }
            auto deeper = rec.scope("second");
            auto deepest = rec.scope("leaf");
            rec.push(gpu::FillPatternPush{target.address(), 0, count, 7});
            rec.dispatchThreads(count);
        }
        rec.submitAndWait(&times);
    }
    const StageStat* outer = times.find("outer");
    const StageStat* inner = times.find("outer/inner");
    const StageStat* leaf = times.find("outer/second/leaf");
    ASSERT_TRUE(outer && inner && leaf);
    EXPECT_EQ(outer->count, 2u);
    EXPECT_EQ(inner->count, 6u);
    EXPECT_EQ(leaf->count, 2u);
    EXPECT_EQ(inner->depth, 1);
    EXPECT_EQ(leaf->depth, 2);
    EXPECT_GT(inner->minMs, 0.0);
    EXPECT_LE(inner->totalMs + leaf->totalMs, outer->totalMs * 1.001 + 1e-3);
    EXPECT_DOUBLE_EQ(times.topLevelTotalMs("gpu"), outer->totalMs);
}

TEST_F(EngineTest, TestPatternIsDeterministicPerSeedAndShowsSkyAndFloor) {
    TestPatternPass pass(ctx());
    auto render = [&](uint32_t seed) {
        Buffer image(ctx(), 64 * 48 * 16, MemoryUsage::DeviceLocal, "test/pattern");
        CommandRecorder rec(ctx());
        pass.record(rec, image, 64, 48, 4, seed);
        rec.submitAndWait();
        return image.download<float>(64 * 48 * 4);
    };
    auto a = render(1), b = render(1), c = render(2);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    for (float v : a) ASSERT_TRUE(std::isfinite(v));
    // Top-left looks up into the sky: bluish, brighter than 0.3 in blue; bottom row sees the floor, grey.
    const float* sky = &a[0];
    EXPECT_GT(sky[2], sky[0]);
    EXPECT_GT(sky[2], 0.3f);
    const float* floor = &a[(47 * 64 + 2) * 4];
    EXPECT_NEAR(floor[0], floor[2], 1e-4);
    EXPECT_EQ(sky[3], 1.0f);
}

}  // namespace
}  // namespace rt

namespace rt {
namespace {

// The fixture's promise that "any validation message fails the test" is only worth something if the
// layer is really on: provoke one message and consume it.
TEST_F(EngineTest, ValidationLayerIsActiveAndReportsMisuse) {
    ASSERT_TRUE(ctx().validationEnabled());
    Buffer buffer(ctx(), 64, MemoryUsage::DeviceLocal, "test/misuse");
    ctx().submitAndWait([&](VkCommandBuffer cmd) {
        vkCmdFillBuffer(cmd, buffer.handle(), 2, 8, 0);  // offset must be a multiple of 4
    });
    auto messages = test::takeValidationMessages();
    EXPECT_FALSE(messages.empty());
}

}  // namespace
}  // namespace rt

#include "engine/vk/descriptors.h"

namespace rt {
namespace {

TEST_F(EngineTest, TexelBufferViewsAreReadableThroughABindingSet) {
    const uint32_t count = 777;
    std::vector<float> values(count * 4);
    for (size_t i = 0; i < values.size(); ++i) values[i] = float(i) * 0.5f - 3.0f;
    Buffer source(ctx(), values.size() * 4, MemoryUsage::DeviceLocal, "test/texels",
                  VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
    source.upload(values);
    Buffer out(ctx(), values.size() * 4, MemoryUsage::DeviceLocal, "test/texels-out");
    TexelBufferView view(ctx(), source, VK_FORMAT_R32G32B32A32_SFLOAT, 16, "test/texels-view");
    BindingSet set(ctx(), {{0, BindingKind::UniformTexelBuffer}}, "test/texels-set");
    set.writeTexelBuffer(0, view);
    ComputePipeline pipeline(ctx(), PipelineDesc{"test/texel_fetch", 64, sizeof(gpu::FillPatternPush), {}, {set.layout()}});
    CommandRecorder rec(ctx());
    rec.bind(pipeline);
    rec.bindSet(set.set());
    rec.push(gpu::FillPatternPush{out.address(), 0, count, 0});
    rec.dispatchThreads(count);
    rec.submitAndWait();
    EXPECT_EQ(out.download<float>(values.size()), values);
}

}  // namespace
}  // namespace rt
