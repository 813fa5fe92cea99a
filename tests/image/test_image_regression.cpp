// Whole path-traced renders compared with reference EXRs: the built-in Cornell box and two shared scenes,
// small. A reference is a high-spp render with its own seed; it also records the noise of a test-spp
// render against it (its relative MSE, from a third seed), so each check is variance-aware:
//  - relative MSE of the result against the reference at most 2x the recorded noise level (a wrong
//    texture, a missing light or exploding noise shows; the noise of the test's own seed does not);
//  - the mean difference within 5 standard errors (a bias of a few per cent shows though the noise does
//    not), the error estimated from the per-pixel differences.
// On a mismatch the result, the reference and their absolute difference are written to
// $TMPDIR/rendertool-image-failures and named in the failure. Regenerate the references with:
//   RT_UPDATE_IMAGE_REFS=1 ctest --preset release -L image
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "engine/bvh/build_options.h"
#include "engine/io/exr_image.h"
#include "engine/io/image_compare.h"
#include "engine/render/wavefront_renderer.h"
#include "engine/scene/gltf_loader.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

struct ImageCase {
    const char* name;
    std::filesystem::path scene;
    uint32_t width, height, testSpp, referenceSpp, maxDepth;
};

constexpr uint32_t kTestSeed = 1, kReferenceSeed = 1000, kNoiseSeed = 2000;
constexpr double kNoiseFactor = 2.0;
constexpr double kMaxMeanZ = 5.0;

std::filesystem::path refDir() { return std::filesystem::path(RT_SOURCE_DIR) / "tests" / "image" / "refs"; }

class ImageRegression : public test::GpuTest, public ::testing::WithParamInterface<ImageCase> {
protected:
    RgbaImage render(const scene::Scene& s, uint32_t spp, uint32_t seed, const BuildOptions& bvh = {}) {
        const ImageCase& c = GetParam();
        PathTracerSettings settings;
        settings.width = c.width;
        settings.height = c.height;
        settings.samplesPerPixel = spp;
        settings.seed = seed;
        settings.maxDepth = c.maxDepth;
        WavefrontRenderer renderer(ctx(), bvh);
        return renderer.render(s, RgbaImage{}, settings, nullptr, nullptr).beauty;
    }
    scene::Scene load() {
        const ImageCase& c = GetParam();
        scene::LoadOptions options;
        options.aspect = static_cast<float>(c.width) / static_cast<float>(c.height);
        return scene::loadScene(c.scene, options);
    }
};

TEST_P(ImageRegression, MatchesReferenceWithinItsNoise) {
    const ImageCase& c = GetParam();
    const scene::Scene s = load();
    const auto refPath = refDir() / (std::string(c.name) + ".exr");
    if (std::getenv("RT_UPDATE_IMAGE_REFS")) {
        RgbaImage reference = render(s, c.referenceSpp, kReferenceSeed);
        RgbaImage noisy = render(s, c.testSpp, kNoiseSeed);
        const double noise = compareImages(noisy, reference).relativeMse;
        writeExr(refPath, reference, ExrPixelType::Float,
                 {{"rendertool/reference", c.name},
                  {"rendertool/reference_spp", std::to_string(c.referenceSpp)},
                  {"rendertool/test_spp", std::to_string(c.testSpp)},
                  {"rendertool/noise_relative_mse", std::to_string(noise)}});
        GTEST_SKIP() << "wrote " << refPath << " (noise relative MSE at " << c.testSpp << " spp: " << noise << ")";
    }
    ASSERT_TRUE(std::filesystem::exists(refPath)) << refPath << " is missing; see the header of this file";
    ExrMetadata metadata;
    RgbaImage reference = readExr(refPath, &metadata);
    double noise = 0;
    for (const auto& [key, value] : metadata)
        if (key == "rendertool/noise_relative_mse") noise = std::stod(value);
    ASSERT_GT(noise, 0.0) << refPath << " records no noise level; regenerate it";

    RgbaImage result = render(s, c.testSpp, kTestSeed);
    ASSERT_EQ(result.width, reference.width);
    ASSERT_EQ(result.height, reference.height);
    const ImageDifference d = compareImages(result, reference);
    const double z = meanDifferenceZ(result, reference);
    if (!(d.relativeMse <= kNoiseFactor * noise) || !(z <= kMaxMeanZ)) {
        const auto outDir = std::filesystem::temp_directory_path() / "rendertool-image-failures";
        std::filesystem::create_directories(outDir);
        RgbaImage difference = result;
        for (size_t i = 0; i < difference.rgba.size(); ++i)
            difference.rgba[i] = (i % 4 == 3) ? 1.0f : std::abs(result.rgba[i] - reference.rgba[i]);
        writeExr(outDir / (std::string(c.name) + "-result.exr"), result, ExrPixelType::Float, {});
        writeExr(outDir / (std::string(c.name) + "-reference.exr"), reference, ExrPixelType::Float, {});
        writeExr(outDir / (std::string(c.name) + "-difference.exr"), difference, ExrPixelType::Float, {});
        ADD_FAILURE() << c.name << ": relative MSE " << d.relativeMse << " (limit " << kNoiseFactor * noise
                      << " = " << kNoiseFactor << " x the recorded noise), mean " << d.meanA << " vs " << d.meanB
                      << " (z " << z << ", limit " << kMaxMeanZ << "); images: " << outDir / c.name
                      << "-{result,reference,difference}.exr";
    }
}

// The closest hit does not depend on the tree (ties go to the smallest triangle id) and an any-hit answer is
// a yes or no, so every builder renders the same pixels, and the same seed twice too.
TEST_P(ImageRegression, EveryBuilderAndTheSameSeedGiveIdenticalPixels) {
    const scene::Scene s = load();
    RgbaImage karras = render(s, 1, kTestSeed);
    EXPECT_EQ(karras.rgba, render(s, 1, kTestSeed).rgba);
    BuildOptions split;
    split.builder = BuilderKind::SplitList;
    EXPECT_EQ(karras.rgba, render(s, 1, kTestSeed, split).rgba);
    BuildOptions ploc;
    ploc.builder = BuilderKind::Ploc;
    EXPECT_EQ(karras.rgba, render(s, 1, kTestSeed, ploc).rgba);
}

const std::filesystem::path kShared = RT_SHARED_SCENES_DIR;
const std::filesystem::path kScenes = std::filesystem::path(RT_SOURCE_DIR) / "scenes";

INSTANTIATE_TEST_SUITE_P(
    Scenes, ImageRegression,
    ::testing::Values(ImageCase{"cornell_box", kScenes / "cornell_box.gltf", 48, 48, 16, 1024, 5},
                      ImageCase{"chinesedragon", kShared / "chinesedragon/chinesedragon.gltf", 48, 36, 16, 1024, 5},
                      ImageCase{"sampleroom", kShared / "sampleroom/sampleroom.gltf", 48, 36, 16, 1024, 5}),
    [](const ::testing::TestParamInfo<ImageCase>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace rt
