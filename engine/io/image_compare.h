#pragma once
// Error metrics between two RGB(A) images of the same size (the image tests, the render benchmark's
// comparison with Mitsuba, tools/ reports), over the R, G and B channels:
//   rmse          sqrt(mean((a - b)^2))
//   relativeMse   mean((a - b)^2 / (b^2 + epsilon)), epsilon = 1e-2 (Rousselle, Knaus and Zwicker 2011's
//                 relative MSE, the usual measure of Monte Carlo noise; b is the reference)
//   maxAbs        max |a - b|
//   meanA, meanB  the mean of each image (its average radiance)
// Non-finite values count as differences: a NaN in either image makes the metrics NaN, and nonFinite counts
// such samples.
#include <cstdint>

#include "engine/io/exr_image.h"

namespace rt {

struct ImageDifference {
    double rmse = 0;
    double relativeMse = 0;
    double maxAbs = 0;
    double meanA = 0;
    double meanB = 0;
    uint64_t nonFinite = 0;
};

inline constexpr double kRelativeMseEpsilon = 1e-2;

// Throws std::invalid_argument when the sizes differ or an image is empty.
ImageDifference compareImages(const RgbaImage& a, const RgbaImage& reference);

// The image's mean per channel (R, G, B) over its finite values.
void imageMean(const RgbaImage& image, double rgb[3]);

// The largest over R, G and B of |mean(a - b)| over its standard error across pixels: how many standard
// errors apart two renders' means are, for images whose pixels are independent estimates (a path tracer
// keys its random numbers by pixel). Throws std::invalid_argument when the sizes differ or an image is empty.
double meanDifferenceZ(const RgbaImage& a, const RgbaImage& b);

}  // namespace rt
