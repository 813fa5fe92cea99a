// End to end through the rendertool binary: a real render to EXR with metadata and JSON timings under the
// validation layer, and the no-device error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include "engine/io/exr_image.h"
#include "tests/support/run_command.h"

namespace rt {
namespace {

test::RunResult run(const std::string& environment, const std::string& args) {
    return test::runRendertool(args, environment);
}

std::filesystem::path tempDir(const char* tag) {
    auto dir = std::filesystem::temp_directory_path() / (std::string("rt-run-") + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

TEST(RendertoolRun, RendersTheDefaultJobWithMetadataAndTimings) {
    auto dir = tempDir("default");
    auto exr = dir / "out.exr";
    auto json = dir / "timings.json";
    auto r = run("XDG_CACHE_HOME=" + dir.string(), "--validation --width 40 --height 24 --spp 2 -o " + exr.string() +
                                                       " --timings-json " + json.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(r.output.find("validation:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("frame/"), std::string::npos) << "stage table printed:\n" << r.output;

    ExrMetadata meta;
    RgbaImage image = readExr(exr, &meta);
    EXPECT_EQ(image.width, 40);
    EXPECT_EQ(image.height, 24);
    std::map<std::string, std::string> attributes(meta.begin(), meta.end());
    EXPECT_NE(attributes["rendertool/version"].find("commit"), std::string::npos);
    EXPECT_FALSE(attributes["rendertool/device"].empty());
    EXPECT_EQ(attributes["rendertool/option/spp"], "2");

    std::ifstream in(json);
    nlohmann::json report = nlohmann::json::parse(in);
    EXPECT_EQ(report["tool"], "rendertool");
    EXPECT_FALSE(report["device"]["name"].get<std::string>().empty());
    EXPECT_EQ(report["options"]["width"], "40");
    bool sawGpuStage = false, sawPipelines = false;
    for (const auto& stage : report["stages"]) {
        sawGpuStage |= stage["source"] == "gpu" && stage["total_ms"].get<double>() > 0;
        sawPipelines |= stage["name"] == "setup/pipelines";
    }
    EXPECT_TRUE(sawGpuStage && sawPipelines) << report.dump(1);
    // The default job is the Cornell box through the GPU BVH build: every build stage is in the report.
    std::set<std::string> names;
    for (const auto& stage : report["stages"]) names.insert(stage["name"].get<std::string>());
    for (const char* stage : {"bvh/bounds", "bvh/morton", "bvh/sort", "bvh/hierarchy", "bvh/layout", "bvh/boxes",
                              "frame/camera_rays", "frame/trace/closest", "frame/shade", "setup/first-use"})
        EXPECT_TRUE(names.count(stage)) << stage << " missing from\n" << report.dump(1);
    EXPECT_EQ(report["counters"]["scene/triangles"].get<double>(), 32.0);
    // The pipeline cache landed in the user cache directory, keyed by device and driver.
    bool cacheFile = false;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
        cacheFile |= e.path().filename().string().rfind("pipelines-", 0) == 0;
    EXPECT_TRUE(cacheFile);
    // Only the outputs remain: no temporary siblings.
    for (const auto& e : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
    std::filesystem::remove_all(dir);
}

TEST(RendertoolRun, SameSeedGivesTheSameImage) {
    auto dir = tempDir("seed");
    std::string common = "-q --no-pipeline-cache --width 16 --height 16 --spp 3 ";
    ASSERT_EQ(run("", common + "--seed 5 -o " + (dir / "a.exr").string()).exitCode, 0);
    ASSERT_EQ(run("", common + "--seed 5 -o " + (dir / "b.exr").string()).exitCode, 0);
    ASSERT_EQ(run("", common + "--seed 6 -o " + (dir / "c.exr").string()).exitCode, 0);
    EXPECT_EQ(readExr(dir / "a.exr").rgba, readExr(dir / "b.exr").rgba);
    EXPECT_NE(readExr(dir / "a.exr").rgba, readExr(dir / "c.exr").rgba);
    std::filesystem::remove_all(dir);
}

TEST(RendertoolRun, TestPatternAndEveryBuilderRender) {
    auto dir = tempDir("modes");
    std::string common = "-q --no-pipeline-cache --width 24 --height 16 --spp 1 ";
    EXPECT_EQ(run("", common + "--test-pattern -o " + (dir / "t.exr").string()).exitCode, 0);
    EXPECT_EQ(readExr(dir / "t.exr").width, 24);
    auto karras = run("", common + "--bvh karras -o " + (dir / "k.exr").string());
    auto split = run("", common + "--bvh split-list --morton-bits 63 -o " + (dir / "s.exr").string());
    auto ploc = run("", common + "--bvh ploc -o " + (dir / "p.exr").string());
    auto topDown = run("", common + "--bvh karras-top-down -o " + (dir / "d.exr").string());
    ASSERT_EQ(karras.exitCode, 0) << karras.output;
    ASSERT_EQ(split.exitCode, 0) << split.output;
    ASSERT_EQ(ploc.exitCode, 0) << ploc.output;
    ASSERT_EQ(topDown.exitCode, 0) << topDown.output;
    // Every builder makes a tree over the same triangles, and the closest hit does not depend on the tree
    // (ties go to the smallest triangle id), so the primary hits and the image agree.
    EXPECT_EQ(readExr(dir / "k.exr").rgba, readExr(dir / "s.exr").rgba);
    EXPECT_EQ(readExr(dir / "k.exr").rgba, readExr(dir / "p.exr").rgba);
    EXPECT_EQ(readExr(dir / "k.exr").rgba, readExr(dir / "d.exr").rgba);
    auto badScene = dir / "bad.gltf";
    std::ofstream(badScene) << "{ not json";
    auto r = run("", common + badScene.string() + " -o " + (dir / "b.exr").string());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.output.find("bad.gltf"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "b.exr"));
    std::filesystem::remove_all(dir);
}

// 16384 x 16384 is more primary rays than one batch's texel view holds on lavapipe (2^27 texels, two per
// ray): refused with the limit and what to do, before any device memory is asked for.
TEST(RendertoolRun, AFrameAboveTheBatchLimitIsRefusedWithTheLimit) {
    auto dir = tempDir("bigframe");
    auto r = run("", "-q --width 16384 --height 16384 -o " + (dir / "x.exr").string());
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("maxTexelBufferElements"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("render a smaller image"), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::is_empty(dir));
    std::filesystem::remove_all(dir);
}

TEST(RendertoolRun, NoVulkanDriverIsOneSentenceWithTheFix) {
    auto dir = tempDir("nodriver");
    auto r = run("VK_DRIVER_FILES=/nonexistent/icd.json VK_ICD_FILENAMES=/nonexistent/icd.json",
                 "-q -o " + (dir / "x.exr").string());
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("mesa-vulkan-drivers"), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::is_empty(dir));
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rt
