#pragma once
// One Context per GPU test binary, created with the Khronos validation layer on. GpuTest fails any test
// during which the layer printed a message.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/vk/context.h"

namespace rt::test {

// The shared context; created on first use with validation and a pipeline cache in a temp directory.
Context& gpuContext();
std::vector<std::string> takeValidationMessages();

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override;
    void TearDown() override;
    Context& ctx() { return gpuContext(); }
};

// A fresh empty directory under the system temp dir, removed at exit.
std::filesystem::path makeTempDir(const std::string& tag);

}  // namespace rt::test
