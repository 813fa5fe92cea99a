// engine/io/image_compare.h: the error metrics and the mean-difference z of the image tests and benches.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "engine/io/image_compare.h"

namespace rt {
namespace {

RgbaImage image(uint32_t width, uint32_t height, float value) {
    RgbaImage img;
    img.width = width;
    img.height = height;
    img.rgba.assign(size_t{width} * height * 4, value);
    return img;
}

TEST(ImageCompare, MetricsOfAConstantOffset) {
    const ImageDifference d = compareImages(image(4, 4, 1.5f), image(4, 4, 1.0f));
    EXPECT_NEAR(d.rmse, 0.5, 1e-9);
    EXPECT_NEAR(d.maxAbs, 0.5, 1e-9);
    EXPECT_NEAR(d.relativeMse, 0.25 / (1.0 + kRelativeMseEpsilon), 1e-9);
    EXPECT_THROW(compareImages(image(4, 4, 1.0f), image(4, 2, 1.0f)), std::invalid_argument);
}

TEST(ImageCompare, MeanDifferenceZIsTheMeanOverItsStandardError) {
    // Differences alternating 0 and 2 over 8 pixels in R: mean 1, standard deviation 1, so z = 1 / (1 / sqrt 8).
    RgbaImage a = image(8, 1, 0.0f), b = image(8, 1, 0.0f);
    for (int p = 0; p < 8; ++p) a.rgba[p * 4] = p % 2 ? 2.0f : 0.0f;
    EXPECT_NEAR(meanDifferenceZ(a, b), std::sqrt(8.0), 1e-9);
    EXPECT_NEAR(meanDifferenceZ(b, a), std::sqrt(8.0), 1e-9);  // |z|
    // Zero-mean noise: z near 0, whatever its size.
    for (int p = 0; p < 8; ++p) a.rgba[p * 4] = p % 2 ? 5.0f : -5.0f;
    EXPECT_NEAR(meanDifferenceZ(a, b), 0.0, 1e-9);
    EXPECT_THROW(meanDifferenceZ(a, image(4, 1, 0.0f)), std::invalid_argument);
}

}  // namespace
}  // namespace rt
