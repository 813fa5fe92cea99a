#include "tests/support/gpu_test_env.h"

#include <unistd.h>

#include <memory>
#include <mutex>

namespace rt::test {
namespace {
std::mutex gMessagesMutex;
std::vector<std::string> gMessages;
std::unique_ptr<Context> gContext;
std::vector<std::filesystem::path> gTempDirs;

struct Cleanup {
    ~Cleanup() {
        gContext.reset();
        std::error_code ec;
        for (const auto& dir : gTempDirs) std::filesystem::remove_all(dir, ec);
    }
} gCleanup;
}  // namespace

std::filesystem::path makeTempDir(const std::string& tag) {
    auto dir = std::filesystem::temp_directory_path() /
               ("rendertool-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(gTempDirs.size()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    gTempDirs.push_back(dir);
    return dir;
}

Context& gpuContext() {
    if (!gContext) {
        ContextOptions options;
        options.validation = true;
        options.pipelineCacheDir = makeTempDir("pipeline-cache");
        options.onValidationMessage = [](const std::string& message) {
            std::lock_guard<std::mutex> lock(gMessagesMutex);
            gMessages.push_back(message);
        };
        gContext = std::make_unique<Context>(options);
    }
    return *gContext;
}

std::vector<std::string> takeValidationMessages() {
    std::lock_guard<std::mutex> lock(gMessagesMutex);
    return std::exchange(gMessages, {});
}

void GpuTest::SetUp() {
    gpuContext();
    for (const auto& m : takeValidationMessages()) ADD_FAILURE() << "validation message before the test: " << m;
}

void GpuTest::TearDown() {
    for (const auto& m : takeValidationMessages()) ADD_FAILURE() << m;
}

}  // namespace rt::test
