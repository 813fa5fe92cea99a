// End to end through the rendertool binary: a real render to EXR with metadata and JSON timings under the
// validation layer, and the no-device error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include "engine/io/exr_image.h"
#include "tests/support/gltf_builder.h"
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
    EXPECT_NE(r.output.find("pt/bounce0/extend"), std::string::npos) << "stage table printed:\n" << r.output;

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
    // The default job is the Cornell box through the GPU BVH build and the path tracer: every build stage
    // and every wavefront stage is in the report, per bounce and in total.
    std::set<std::string> names;
    for (const auto& stage : report["stages"]) names.insert(stage["name"].get<std::string>());
    for (const char* stage : {"bvh/bounds", "bvh/morton", "bvh/sort", "bvh/hierarchy", "bvh/layout", "bvh/boxes",
                              "pt/generate", "pt/bounce0/extend", "pt/bounce0/shade", "pt/bounce0/shadow",
                              "pt/bounce2/extend", "pt/accumulate", "pt/resolve", "pt/total/extend",
                              "pt/total/shade", "pt/total/shadow", "setup/first-use"})
        EXPECT_TRUE(names.count(stage)) << stage << " missing from\n" << report.dump(1);
    // Trace stages carry their rays: the camera rays are one per pixel sample.
    for (const auto& stage : report["stages"])
        if (stage["name"] == "pt/bounce0/extend") {
            EXPECT_EQ(stage["rays"].get<double>(), 40.0 * 24 * 2);
        }
    EXPECT_EQ(report["counters"]["pt/bounce0/extension_rays"].get<double>(), 40.0 * 24 * 2);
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

// A frame in many batches (--batch-paths) is the same frame: every path's random numbers are keyed by its
// pixel and sample, so only the order of the film's float sums changes. The stage table counts the batches.
TEST(RendertoolRun, BatchingAFrameDifferentlyKeepsItsPixels) {
    auto dir = tempDir("batches");
    std::string common = "-q --no-pipeline-cache --width 16 --height 16 --spp 3 ";
    ASSERT_EQ(run("", common + "-o " + (dir / "a.exr").string()).exitCode, 0);
    auto r = run("", common + "--batch-paths 100 --timings-json " + (dir / "t.json").string() + " -o " +
                         (dir / "b.exr").string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    RgbaImage a = readExr(dir / "a.exr"), b = readExr(dir / "b.exr");
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    for (size_t i = 0; i < a.rgba.size(); ++i)
        ASSERT_NEAR(a.rgba[i], b.rgba[i], 1e-5f * (1.0f + std::abs(a.rgba[i]))) << "value " << i;
    std::ifstream json(dir / "t.json");
    auto report = nlohmann::json::parse(json);
    EXPECT_EQ(report["counters"]["pt/batches"].get<double>(), 8.0);  // ceil(16 * 16 * 3 / 100)
    EXPECT_EQ(report["counters"]["pt/batch_paths"].get<double>(), 100.0);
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

// The preview renderer traces a whole frame at once: 16384 x 16384 is more primary rays than one texel
// view holds on lavapipe (2^27 texels, two per ray), refused with the limit and what to do, before any
// device memory is asked for. (The path tracer renders any size in batches.)
TEST(RendertoolRun, APreviewFrameAboveTheBatchLimitIsRefusedWithTheLimit) {
    auto dir = tempDir("bigframe");
    auto r = run("", "-q --renderer preview --width 16384 --height 16384 -o " + (dir / "x.exr").string());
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

// The output side: the --preview PNG, its checks before any GPU work, and Ctrl-C (SIGINT) during a render.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <optional>
#include <thread>
#include <vector>

#include "engine/io/png_preview.h"
#include "engine/scene/image_decode.h"

namespace rt {
namespace {

std::vector<uint8_t> fileBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RendertoolRun, PreviewPngIsTheExrToneMapped) {
    auto dir = tempDir("preview");
    auto r = run("", "-q --no-pipeline-cache --width 24 --height 16 --spp 1 -o " + (dir / "o.exr").string() +
                         " --preview " + (dir / "p.png").string() + " --exposure 1");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    RgbaImage exr = readExr(dir / "o.exr");
    std::vector<uint8_t> png = fileBytes(dir / "p.png");
    std::string why;
    auto decoded = scene::decodeImage(png.data(), png.size(), 1 << 20, &why);
    ASSERT_TRUE(decoded) << why;
    ASSERT_EQ(decoded->width, 24u);
    ASSERT_EQ(decoded->height, 16u);
    // Every byte is the EXR's float pixel through the preview's own mapping at 2^1: same image, same rows.
    size_t mismatches = 0, lit = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 24; ++x) {
            std::array<uint8_t, 3> expected = previewPixel(exr.pixel(x, y), 2.0f);
            const uint8_t* got = &decoded->rgba8[(static_cast<size_t>(y) * 24 + x) * 4];
            for (int c = 0; c < 3; ++c) mismatches += got[c] != expected[c];
            lit += got[0] + got[1] + got[2] > 0;
        }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_GT(lit, 24u * 16u / 2);  // the Cornell box fills the frame: not a black image
    std::map<std::string, std::string> attributes;
    ExrMetadata meta;
    readExr(dir / "o.exr", &meta);
    attributes.insert(meta.begin(), meta.end());
    EXPECT_EQ(attributes["rendertool/option/preview"], (dir / "p.png").string());
    EXPECT_EQ(attributes["rendertool/option/exposure"], "1");
    for (const auto& e : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
    std::filesystem::remove_all(dir);
}

// Refused as bad command lines (exit 2) with no Vulkan driver at all: had they reached the device, the exit
// would be 1 with the driver message, so the checks come before any GPU work.
TEST(RendertoolRun, BadPreviewOptionsAreRefusedBeforeAnyGpuWork) {
    auto dir = tempDir("badpreview");
    const std::string noDriver = "VK_DRIVER_FILES=/nonexistent/icd.json VK_ICD_FILENAMES=/nonexistent/icd.json";
    const std::string out = " -q -o " + (dir / "o.exr").string();
    const std::string png = (dir / "p.png").string();
    // Each bad command line and the option its one line of error must name.
    const std::vector<std::pair<std::string, std::string>> cases = {
        {" --preview /nonexistent-dir-rt/p.png", "--preview"},  // no such directory
        {" --preview " + (dir / "p.jpg").string(), "--preview"},  // not a .png
        {" --preview " + dir.string() + "/", "--preview"},       // a directory
        {" --exposure 1", "--exposure"},                          // no preview to expose
        {" --preview " + png + " --exposure banana", "--exposure"},
        {" --preview " + png + " --exposure 100", "--exposure"},
        {" --aov albedo,speed", "--aov"},
    };
    for (const auto& [args, option] : cases) {
        auto r = run(noDriver, out + args);
        EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(option), std::string::npos) << args << "\n" << r.output;
    }
    if (::geteuid() != 0) {  // root can write anywhere
        std::filesystem::create_directories(dir / "ro");
        std::filesystem::permissions(dir / "ro",
                                     std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
        auto r = run(noDriver, out + " --preview " + (dir / "ro" / "p.png").string());
        EXPECT_EQ(r.exitCode, 2) << r.output;
        EXPECT_NE(r.output.find("not writable"), std::string::npos) << r.output;
        std::filesystem::remove(dir / "ro");
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir));  // neither output was started
    std::filesystem::remove_all(dir);
}

// What the glTF loader reads before tinygltf parses the file (engine/scene/gltf_json_prepass.h), through
// the binary: a triangle whose indices and positions exist only as sparse substitutions over zeros
// renders, and a file that needs Draco is refused in one line that names the extension.
TEST(RendertoolRun, ASparseOnlyTriangleRendersAndADracoFileIsRefusedByName) {
    auto dir = tempDir("gltfprepass");
    test::GltfBuilder sparse;
    auto view = [&](test::GltfBuilder& b, const void* data, size_t size) {
        return b.addBufferView(b.addBytes(data, size), size);
    };
    const uint8_t targets[3] = {0, 1, 2};
    const float corners[9] = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
    const uint16_t indices[3] = {0, 1, 2};
    const int positions = sparse.addAccessor(-1, test::kFloat, 3, "VEC3");
    sparse.json()["accessors"][positions]["min"] = {-1, -1, 0};
    sparse.json()["accessors"][positions]["max"] = {1, 1, 0};
    sparse.json()["accessors"][positions]["sparse"] = {
        {"count", 3},
        {"indices", {{"bufferView", view(sparse, targets, 3)}, {"componentType", test::kUnsignedByte}}},
        {"values", {{"bufferView", view(sparse, corners, sizeof corners)}}}};
    const int index = sparse.addAccessor(-1, test::kUnsignedShort, 3, "SCALAR");
    sparse.json()["accessors"][index]["sparse"] = {
        {"count", 2},
        {"indices", {{"bufferView", view(sparse, targets + 1, 2)}, {"componentType", test::kUnsignedByte}}},
        {"values", {{"bufferView", view(sparse, indices + 1, 4)}}}};
    const int mesh = sparse.addMesh({test::GltfBuilder::primitive({{"POSITION", positions}}, index)});
    sparse.addScene({sparse.addNode({{"mesh", mesh}})});
    sparse.writeGlb(dir / "sparse.glb");
    auto rendered = run("", "-q --validation --width 16 --height 12 --spp 1 -o " + (dir / "sparse.exr").string() +
                                " " + (dir / "sparse.glb").string());
    EXPECT_EQ(rendered.exitCode, 0) << rendered.output;
    EXPECT_TRUE(std::filesystem::exists(dir / "sparse.exr")) << rendered.output;

    test::GltfBuilder draco;
    draco.json()["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    draco.json()["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    const uint8_t compressed[16] = {'D', 'R', 'A', 'C', 'O'};
    const int compressedView = view(draco, compressed, sizeof compressed);
    // Draco's accessors have no bufferView: the decoder would fill them.
    const int dracoPositions = draco.addAccessor(-1, test::kFloat, 3, "VEC3");
    const int dracoIndices = draco.addAccessor(-1, test::kUnsignedShort, 3, "SCALAR");
    nlohmann::json prim = test::GltfBuilder::primitive({{"POSITION", dracoPositions}}, dracoIndices);
    prim["extensions"] = {
        {"KHR_draco_mesh_compression", {{"bufferView", compressedView}, {"attributes", {{"POSITION", 0}}}}}};
    draco.addScene({draco.addNode({{"mesh", draco.addMesh({prim})}})});
    draco.writeGltf(dir / "draco.gltf");
    auto refused = run("", "-q -o " + (dir / "draco.exr").string() + " " + (dir / "draco.gltf").string());
    EXPECT_EQ(refused.exitCode, 1) << refused.output;
    EXPECT_EQ(std::count(refused.output.begin(), refused.output.end(), '\n'), 1) << refused.output;
    EXPECT_NE(refused.output.find("draco.gltf: extension KHR_draco_mesh_compression is required but not "
                                  "supported"),
              std::string::npos)
        << refused.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "draco.exr"));
    std::filesystem::remove_all(dir);
}

// rendertool started as a child whose stdout and stderr go to `logPath`. Everything is prepared before
// fork(): this process may have driver threads, so the child makes only async-signal-safe calls.
pid_t startRendertool(const std::vector<std::string>& args, const std::filesystem::path& logPath) {
    std::vector<char*> argv{const_cast<char*>(RT_RENDERTOOL_EXE)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const std::string log = logPath.string();
    pid_t pid = ::fork();
    if (pid != 0) return pid;
    int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    // A test run from a background job inherits SIGINT ignored, and rendertool rightly keeps ignoring it
    // then; the default disposition gives the child what a terminal's Ctrl-C would meet.
    ::signal(SIGINT, SIG_DFL);
    ::execv(RT_RENDERTOOL_EXE, argv.data());
    ::_exit(127);
}

// The child's wait status once it ends within `seconds`; else it is killed and nullopt returned.
std::optional<int> waitAtMost(pid_t pid, double seconds) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    while (std::chrono::steady_clock::now() < deadline) {
        if (::waitpid(pid, &status, WNOHANG) == pid) return status;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return std::nullopt;
}

std::string fileText(const std::filesystem::path& path) {
    std::vector<uint8_t> bytes = fileBytes(path);
    return {bytes.begin(), bytes.end()};
}

// A render far longer than the test (65536 spp of the default job) gets SIGINT once it is under way: it
// must stop at the renderer's next check between batches, exit 130 within a few seconds and write none of
// its three outputs.
TEST(RendertoolRun, SigintStopsARenderWithExit130AndNoOutput) {
    auto dir = tempDir("sigint");
    auto outputs = dir / "out";
    std::filesystem::create_directories(outputs);
    pid_t pid = startRendertool({"--no-pipeline-cache", "--spp", "65536", "-o", (outputs / "o.exr").string(),
                                 "--preview", (outputs / "p.png").string(), "--timings-json",
                                 (outputs / "t.json").string()},
                                dir / "log.txt");
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::seconds(3));  // past start-up: loading, pipelines, warm-up
    ASSERT_EQ(::kill(pid, SIGINT), 0);
    std::optional<int> status = waitAtMost(pid, 10.0);
    ASSERT_TRUE(status) << "still running 10 s after SIGINT; killed. Output:\n" << fileText(dir / "log.txt");
    ASSERT_TRUE(WIFEXITED(*status)) << "ended by signal " << WTERMSIG(*status);
    EXPECT_EQ(WEXITSTATUS(*status), 130) << fileText(dir / "log.txt");
    EXPECT_NE(fileText(dir / "log.txt").find("rendertool: interrupted; no output written"), std::string::npos)
        << fileText(dir / "log.txt");
    EXPECT_TRUE(std::filesystem::is_empty(outputs));  // no EXR, PNG, JSON, nor a temporary sibling
    std::filesystem::remove_all(dir);
}

// The first SIGINT restores the default action, so a second one ends even a run whose renderer is slow to
// reach its next check: the process is gone within a few seconds either way, with no output.
TEST(RendertoolRun, ASecondSigintEndsTheRunAtOnce) {
    auto dir = tempDir("sigint2");
    auto outputs = dir / "out";
    std::filesystem::create_directories(outputs);
    pid_t pid = startRendertool({"-q", "--no-pipeline-cache", "--spp", "65536", "-o", (outputs / "o.exr").string()},
                                dir / "log.txt");
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::seconds(3));
    ASSERT_EQ(::kill(pid, SIGINT), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ::kill(pid, SIGINT);  // may find the process already gone, if the first one was enough
    std::optional<int> status = waitAtMost(pid, 5.0);
    ASSERT_TRUE(status) << "still running 5 s after the second SIGINT; killed. Output:\n" << fileText(dir / "log.txt");
    const bool killedBySigint = WIFSIGNALED(*status) && WTERMSIG(*status) == SIGINT;
    const bool cleanStop = WIFEXITED(*status) && WEXITSTATUS(*status) == 130;
    EXPECT_TRUE(killedBySigint || cleanStop) << fileText(dir / "log.txt");
    EXPECT_FALSE(std::filesystem::exists(outputs / "o.exr"));
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rt
