// Whole renders compared with reference EXRs, per scene with its own tolerance. On a mismatch the
// result, the reference and their absolute difference are written next to the build and named in the
// failure. Regenerate the references with: RT_UPDATE_IMAGE_REFS=1 ctest --preset release -L image
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "engine/bvh/build_options.h"
#include "engine/io/exr_image.h"
#include "engine/render/preview_renderer.h"
#include "engine/scene/gltf_loader.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

struct ImageCase {
    const char* name;
    std::filesystem::path scene;
    PreviewSettings settings;
    double maxRelativeRmse;      // RMSE over pixels / mean radiance of the reference
    double maxBadPixelFraction;  // pixels differing by more than 5% of their reference value (+0.01)
};

std::filesystem::path refDir() { return std::filesystem::path(RT_SOURCE_DIR) / "tests" / "image" / "refs"; }

struct Comparison {
    double relativeRmse = 0;
    double badPixelFraction = 0;
};

Comparison compare(const RgbaImage& result, const RgbaImage& reference, RgbaImage* difference) {
    double sumSq = 0, sumRef = 0;
    size_t bad = 0, pixels = static_cast<size_t>(reference.width) * reference.height;
    difference->width = reference.width;
    difference->height = reference.height;
    difference->rgba.assign(reference.rgba.size(), 1.0f);
    for (size_t p = 0; p < pixels; ++p) {
        bool pixelBad = false;
        for (int c = 0; c < 3; ++c) {
            double r = result.rgba[p * 4 + c], e = reference.rgba[p * 4 + c];
            double d = r - e;
            sumSq += d * d;
            sumRef += std::abs(e);
            difference->rgba[p * 4 + c] = static_cast<float>(std::abs(d));
            pixelBad |= !(std::abs(d) <= 0.05 * std::abs(e) + 0.01);  // NaN counts as bad
        }
        bad += pixelBad;
    }
    double meanRef = sumRef / (3.0 * pixels);
    return {std::sqrt(sumSq / (3.0 * pixels)) / std::max(meanRef, 1e-6), static_cast<double>(bad) / pixels};
}

class ImageRegression : public test::GpuTest, public ::testing::WithParamInterface<ImageCase> {};

TEST_P(ImageRegression, MatchesReference) {
    const ImageCase& c = GetParam();
    scene::LoadOptions load;
    load.aspect = static_cast<float>(c.settings.width) / static_cast<float>(c.settings.height);
    scene::Scene scene = scene::loadScene(c.scene, load);
    PreviewRenderer renderer(ctx(), BuildOptions{});
    RgbaImage result = renderer.render(scene, c.settings, nullptr, nullptr);
    auto refPath = refDir() / (std::string(c.name) + ".exr");
    if (std::getenv("RT_UPDATE_IMAGE_REFS")) {
        writeExr(refPath, result, ExrPixelType::Float, {{"rendertool/reference", c.name}});
        GTEST_SKIP() << "wrote " << refPath;
    }
    ASSERT_TRUE(std::filesystem::exists(refPath)) << refPath << " is missing; see the header of this file";
    RgbaImage reference = readExr(refPath);
    ASSERT_EQ(result.width, reference.width);
    ASSERT_EQ(result.height, reference.height);
    RgbaImage difference;
    Comparison cmp = compare(result, reference, &difference);
    if (cmp.relativeRmse > c.maxRelativeRmse || cmp.badPixelFraction > c.maxBadPixelFraction) {
        auto outDir = std::filesystem::temp_directory_path() / "rendertool-image-failures";
        std::filesystem::create_directories(outDir);
        writeExr(outDir / (std::string(c.name) + "-result.exr"), result, ExrPixelType::Float, {});
        writeExr(outDir / (std::string(c.name) + "-reference.exr"), reference, ExrPixelType::Float, {});
        writeExr(outDir / (std::string(c.name) + "-difference.exr"), difference, ExrPixelType::Float, {});
        ADD_FAILURE() << c.name << ": relative RMSE " << cmp.relativeRmse << " (limit " << c.maxRelativeRmse
                      << "), bad pixels " << 100 * cmp.badPixelFraction << "% (limit "
                      << 100 * c.maxBadPixelFraction << "%); images in " << outDir;
    }
}

TEST_P(ImageRegression, SameSeedIsBitIdenticalAndBuildersAgree) {
    const ImageCase& c = GetParam();
    scene::Scene scene = scene::loadScene(c.scene, {});
    PreviewRenderer karras(ctx(), BuildOptions{});
    BuildOptions splitOptions;
    splitOptions.builder = BuilderKind::SplitList;
    PreviewRenderer split(ctx(), splitOptions);
    RgbaImage a = karras.render(scene, c.settings, nullptr, nullptr);
    RgbaImage b = karras.render(scene, c.settings, nullptr, nullptr);
    RgbaImage d = split.render(scene, c.settings, nullptr, nullptr);
    EXPECT_EQ(a.rgba, b.rgba);
    EXPECT_EQ(a.rgba, d.rgba) << "the split-list tree must equal the Karras tree, so the image must too";
}

const std::filesystem::path kShared = RT_SHARED_SCENES_DIR;
const std::filesystem::path kScenes = std::filesystem::path(RT_SOURCE_DIR) / "scenes";

INSTANTIATE_TEST_SUITE_P(
    Scenes, ImageRegression,
    ::testing::Values(ImageCase{"cornell_box_preview", kScenes / "cornell_box.gltf", {64, 48, 2, 1}, 0.02, 0.01},
                      ImageCase{"chinesedragon_preview", kShared / "chinesedragon/chinesedragon.gltf", {64, 48, 2, 1},
                                0.02, 0.01},
                      ImageCase{"sampleroom_preview", kShared / "sampleroom/sampleroom.gltf", {64, 48, 2, 1}, 0.02,
                                0.01}),
    [](const ::testing::TestParamInfo<ImageCase>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace rt
