#include "engine/io/image_compare.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rt {

ImageDifference compareImages(const RgbaImage& a, const RgbaImage& reference) {
    if (a.width != reference.width || a.height != reference.height)
        throw std::invalid_argument("images differ in size: " + std::to_string(a.width) + "x" +
                                    std::to_string(a.height) + " against " + std::to_string(reference.width) + "x" +
                                    std::to_string(reference.height));
    const size_t pixels = static_cast<size_t>(a.width) * a.height;
    if (pixels == 0) throw std::invalid_argument("the images are empty");
    ImageDifference d;
    double sumSq = 0, sumRel = 0, sumA = 0, sumB = 0;
    for (size_t p = 0; p < pixels; ++p) {
        for (int c = 0; c < 3; ++c) {
            const double x = a.rgba[p * 4 + c], y = reference.rgba[p * 4 + c];
            if (!std::isfinite(x) || !std::isfinite(y)) ++d.nonFinite;
            const double diff = x - y;
            sumSq += diff * diff;
            sumRel += diff * diff / (y * y + kRelativeMseEpsilon);
            d.maxAbs = std::max(d.maxAbs, std::abs(diff));
            if (std::isnan(diff)) d.maxAbs = diff;
            sumA += x;
            sumB += y;
        }
    }
    const double n = 3.0 * static_cast<double>(pixels);
    d.rmse = std::sqrt(sumSq / n);
    d.relativeMse = sumRel / n;
    d.meanA = sumA / n;
    d.meanB = sumB / n;
    return d;
}

void imageMean(const RgbaImage& image, double rgb[3]) {
    const size_t pixels = static_cast<size_t>(image.width) * image.height;
    for (int c = 0; c < 3; ++c) {
        double sum = 0;
        size_t count = 0;
        for (size_t p = 0; p < pixels; ++p) {
            const float v = image.rgba[p * 4 + c];
            if (!std::isfinite(v)) continue;
            sum += v;
            ++count;
        }
        rgb[c] = count ? sum / static_cast<double>(count) : 0.0;
    }
}

double meanDifferenceZ(const RgbaImage& a, const RgbaImage& b) {
    if (a.width != b.width || a.height != b.height || a.rgba.empty() || a.rgba.size() != b.rgba.size())
        throw std::invalid_argument("meanDifferenceZ: the images differ in size or are empty");
    const size_t pixels = static_cast<size_t>(a.width) * a.height;
    double worst = 0;
    for (int c = 0; c < 3; ++c) {
        double sum = 0, sumSq = 0;
        for (size_t p = 0; p < pixels; ++p) {
            const double d = static_cast<double>(a.rgba[p * 4 + c]) - b.rgba[p * 4 + c];
            sum += d;
            sumSq += d * d;
        }
        const double n = static_cast<double>(pixels), mean = sum / n;
        const double variance = std::max(sumSq / n - mean * mean, 1e-30);
        worst = std::max(worst, std::abs(mean) / std::sqrt(variance / n));
    }
    return worst;
}

}  // namespace rt
