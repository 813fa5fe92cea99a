// The PNG preview: exposure, Khronos PBR Neutral and the sRGB OETF map known linear values to known bytes
// (worked out by hand from the two specifications, not by running this code), non-finite pixels become
// black, and the file decodes with stb_image (engine/scene/image_decode) to the same bytes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "engine/io/png_preview.h"
#include "engine/scene/image_decode.h"

namespace rt {
namespace {

using Bytes = std::array<uint8_t, 3>;

std::filesystem::path tempDir(const char* tag) {
    auto dir = std::filesystem::temp_directory_path() /
               (std::string("rendertool-png-") + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

Bytes preview(float r, float g, float b, float exposureEv = 0.0f) {
    const float rgb[3] = {r, g, b};
    return previewPixel(rgb, std::exp2(exposureEv));
}

// Each expectation's arithmetic: f = 0.04 when min(R,G,B) > 0.08, else x - 6.25 x^2; below the peak 0.76
// the colour is c - f; sRGB encodes v as 1.055 v^(1/2.4) - 0.055; bytes are round(255 e).
TEST(PngPreview, KnownValuesMapToKnownBytes) {
    EXPECT_EQ(preview(0, 0, 0), (Bytes{0, 0, 0}));
    // 0.5 - 0.04 = 0.46 -> 0.70837 -> 180.63.
    EXPECT_EQ(preview(0.5f, 0.5f, 0.5f), (Bytes{181, 181, 181}));
    // 18% grey: 0.14 -> 0.41002 -> 104.56.
    EXPECT_EQ(preview(0.18f, 0.18f, 0.18f), (Bytes{105, 105, 105}));
    // Inside the toe: f = 0.04 - 6.25 * 0.04^2 = 0.03, 0.01 -> 0.09985 -> 25.46.
    EXPECT_EQ(preview(0.04f, 0.04f, 0.04f), (Bytes{25, 25, 25}));
    // Compressed: p = 0.86, p_n = 1 - 0.24^2 / (0.86 + 0.24 - 0.76) = 0.830588 -> 0.92148 -> 234.98.
    EXPECT_EQ(preview(0.9f, 0.9f, 0.9f), (Bytes{235, 235, 235}));
    // A coloured value keeps its hue below the compression start: (0.76, 0.36, 0.06) -> (226, 162, 69).
    EXPECT_EQ(preview(0.8f, 0.4f, 0.1f), (Bytes{226, 162, 69}));
    // Bright red desaturates towards white: p_n = 0.961081, g = 1 / (0.15 (2 - p_n) + 1) = 0.865173, so
    // R = p_n and G = B = p_n (1 - g) = 0.129580 -> (250.59, 100.79, 100.79).
    EXPECT_EQ(preview(2.0f, 0.0f, 0.0f), (Bytes{251, 101, 101}));
}

TEST(PngPreview, ExposureScalesByTwoToTheEv) {
    // +1 EV doubles: 0.25 shows as 0.5 does at 0 EV, and 0.18 at +2 EV as 0.72: 0.68 -> 215.06.
    EXPECT_EQ(preview(0.25f, 0.25f, 0.25f, 1.0f), (Bytes{181, 181, 181}));
    EXPECT_EQ(preview(0.18f, 0.18f, 0.18f, 2.0f), (Bytes{215, 215, 215}));
    EXPECT_EQ(preview(1.0f, 1.0f, 1.0f, -1.0f), preview(0.5f, 0.5f, 0.5f));
}

TEST(PngPreview, SaturatedAndBrokenPixelsAreHarmless) {
    // However bright, a pixel rolls off to white, never past it; red that bright is white too.
    EXPECT_EQ(preview(1e6f, 1e6f, 1e6f), (Bytes{255, 255, 255}));
    EXPECT_EQ(preview(1e6f, 0.0f, 0.0f), (Bytes{255, 255, 255}));
    EXPECT_EQ(preview(3e38f, 3e38f, 3e38f, 1.0f), (Bytes{0, 0, 0}));  // overflows to inf under exposure
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    EXPECT_EQ(preview(nan, 0.5f, 0.5f), (Bytes{0, 0, 0}));
    EXPECT_EQ(preview(0.5f, inf, 0.5f), (Bytes{0, 0, 0}));
    EXPECT_EQ(preview(0.5f, 0.5f, -inf), (Bytes{0, 0, 0}));
    // A negative component (a filter's ringing) counts as 0: (0, 0.5, 0.5) has f = 0.
    EXPECT_EQ(preview(-1.0f, 0.5f, 0.5f), (Bytes{0, 188, 188}));
}

TEST(PngPreview, ToneMapStaysInRangeAndIsMonotonic) {
    float previous = -1.0f;
    for (float v = 0.0f; v < 1e4f; v = v * 1.1f + 1e-3f) {
        const float out = toneMapPbrNeutral({v, v, v})[0];
        EXPECT_GE(out, previous) << v;
        EXPECT_GE(out, 0.0f) << v;
        EXPECT_LE(out, 1.0f) << v;
        previous = out;
    }
    EXPECT_FLOAT_EQ(srgbEncode(0.0031308f), 12.92f * 0.0031308f);
    EXPECT_NEAR(srgbEncode(1.0f), 1.0f, 1e-6f);
}

TEST(PngPreview, FileDecodesToTheSameBytes) {
    auto dir = tempDir("roundtrip");
    const float nan = std::numeric_limits<float>::quiet_NaN();
    // 3 x 2, row-major from the top: black, grey, toe / red, NaN, saturated.
    RgbaImage image{3, 2, {0, 0, 0, 1, 0.5f, 0.5f, 0.5f, 1, 0.04f, 0.04f, 0.04f, 1,  //
                           2, 0, 0, 1, nan, 0, 0, 1, 1e6f, 1e6f, 1e6f, 0}};
    writePreviewPng(dir / "p.png", image, 0.0f);
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);  // no temporary left

    std::ifstream in(dir / "p.png", std::ios::binary);
    std::vector<uint8_t> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string why;
    auto decoded = scene::decodeImage(file.data(), file.size(), 1 << 20, &why);
    ASSERT_TRUE(decoded) << why;
    EXPECT_EQ(decoded->width, 3u);
    EXPECT_EQ(decoded->height, 2u);
    const std::vector<uint8_t> expected = {0,   0,   0,   255, 181, 181, 181, 255, 25,  25,  25,  255,
                                           251, 101, 101, 255, 0,   0,   0,   255, 255, 255, 255, 255};
    EXPECT_EQ(decoded->rgba8, expected);  // RGB file: stb_image adds opaque alpha

    // The exposure reaches the file: +1 EV makes the 0.5 grey 1.0: p = 0.96, p_n = 1 - 0.0576 / 0.44 = 0.869091
    // -> 0.94009 -> 239.72.
    writePreviewPng(dir / "p.png", image, 1.0f);
    std::ifstream again(dir / "p.png", std::ios::binary);
    file.assign(std::istreambuf_iterator<char>(again), std::istreambuf_iterator<char>());
    decoded = scene::decodeImage(file.data(), file.size(), 1 << 20, &why);
    ASSERT_TRUE(decoded) << why;
    EXPECT_EQ(decoded->rgba8[4], 240);
    std::filesystem::remove_all(dir);
}

TEST(PngPreview, FailedWriteLeavesNoFileAndNamesIt) {
    auto dir = tempDir("fail");
    RgbaImage image{1, 1, {0.5f, 0.5f, 0.5f, 1.0f}};
    try {
        writePreviewPng(dir / "missing" / "p.png", image, 0.0f);
        FAIL();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("p.png"), std::string::npos) << e.what();
    }
    RgbaImage wrongSize{2, 2, std::vector<float>(3)};
    EXPECT_THROW(writePreviewPng(dir / "w.png", wrongSize, 0.0f), std::runtime_error);
    EXPECT_THROW(writePreviewPng(dir / "e.png", image, std::numeric_limits<float>::infinity()), std::runtime_error);
    EXPECT_TRUE(std::filesystem::is_empty(dir));
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rt
