// The rendertool binary's command-line contract: one clear line and a non-zero exit for every bad option,
// rejected before any GPU work, and no output file left behind.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "tests/support/run_command.h"

namespace {

using rt::test::runRendertool;

size_t lineCount(const std::string& s) {
    size_t n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

TEST(Cli, UnknownOptionIsOneLineNamingIt) {
    auto r = runRendertool("--frobnicate");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_EQ(lineCount(r.output), 1u) << r.output;
    EXPECT_NE(r.output.find("--frobnicate"), std::string::npos) << r.output;
}

TEST(Cli, BadValueNamesTheOption) {
    auto r = runRendertool("--width 0 -o /tmp/x.exr");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_EQ(lineCount(r.output), 1u) << r.output;
    EXPECT_NE(r.output.find("--width"), std::string::npos) << r.output;
    r = runRendertool("--spp banana");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.output.find("--spp"), std::string::npos) << r.output;
}

TEST(Cli, MissingOutputDirectoryIsRejected) {
    auto r = runRendertool("-o /nonexistent-dir-rt/out.exr");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(lineCount(r.output), 1u) << r.output;
    EXPECT_NE(r.output.find("/nonexistent-dir-rt"), std::string::npos) << r.output;
}

TEST(Cli, MissingSceneFileIsRejected) {
    auto r = runRendertool("/nonexistent/scene.gltf -o /tmp/x.exr");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_EQ(lineCount(r.output), 1u) << r.output;
    EXPECT_NE(r.output.find("scene.gltf"), std::string::npos) << r.output;
}

TEST(Cli, BadDeviceIndexAndNameAreOneLineAndLeaveNoFile) {
    auto dir = std::filesystem::temp_directory_path() / ("rt-cli-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    auto out = dir / "x.exr";
    auto r = runRendertool("--device 99 -q --no-pipeline-cache -o " + out.string());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(lineCount(r.output), 1u) << r.output;
    EXPECT_NE(r.output.find("--device 99"), std::string::npos) << r.output;
    r = runRendertool("--device no-such-gpu -q --no-pipeline-cache -o " + out.string());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.output.find("no-such-gpu"), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::is_empty(dir));
    std::filesystem::remove_all(dir);
}

TEST(Cli, HelpShowsGroupsAndDefaults) {
    auto r = runRendertool("--help");
    EXPECT_EQ(r.exitCode, 0);
    for (const char* group : {"Scene", "Rendering", "Output", "Device", "Diagnostics"})
        EXPECT_NE(r.output.find(group), std::string::npos) << group;
    EXPECT_NE(r.output.find("512"), std::string::npos) << "default width shown";
}

TEST(Cli, VersionNamesTheCommit) {
    auto r = runRendertool("--version");
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_NE(r.output.find("commit"), std::string::npos);
}

TEST(Cli, ListDevicesShowsLimits) {
    auto r = runRendertool("--list-devices");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    for (const char* field : {"subgroup size", "maxStorageBufferRange", "timestampPeriod", "memory heap", "driver"})
        EXPECT_NE(r.output.find(field), std::string::npos) << field;
}

}  // namespace
