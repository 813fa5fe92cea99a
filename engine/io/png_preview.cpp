#include "engine/io/png_preview.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/io/atomic_file.h"

// A private copy of stb_image_write, as engine/scene/image_decode.cpp has of stb_image: static symbols
// cannot clash with those libtinygltf expects from libstb, and without stdio the bytes go through our own
// checked file write.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image_write.h>

namespace rt {

std::array<float, 3> toneMapPbrNeutral(std::array<float, 3> c) {
    // The specification's constants: F90 = 0.04 is the normal-incidence Fresnel reflectance of IoR 1.5,
    // Ks = 0.8 - F90 where compression starts, Kd = 0.15 how fast compressed colours desaturate.
    constexpr float kF90 = 0.04f;
    constexpr float kStartCompression = 0.8f - kF90;
    constexpr float kDesaturation = 0.15f;

    // Subtracting f takes off the specular F90 that every dielectric adds under white light, so a lit base
    // colour comes out as that base colour; below 2 F90 the quadratic takes less, reaching 0 at black.
    const float x = std::min({c[0], c[1], c[2]});
    const float f = x <= 2.0f * kF90 ? x - x * x / (4.0f * kF90) : kF90;
    for (float& v : c) v -= f;
    const float peak = std::max({c[0], c[1], c[2]});
    if (peak <= kStartCompression) return c;

    const float d = 1.0f - kStartCompression;
    const float newPeak = 1.0f - d * d / (peak + d - kStartCompression);
    const float g = 1.0f / (kDesaturation * (peak - newPeak) + 1.0f);
    for (float& v : c) v = v * (newPeak / peak) * g + newPeak * (1.0f - g);
    return c;
}

float srgbEncode(float linear) {
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

std::array<uint8_t, 3> previewPixel(const float* linearRgb, float exposureScale) {
    std::array<float, 3> c{};
    for (int i = 0; i < 3; ++i) {
        const float v = linearRgb[i] * exposureScale;
        if (!std::isfinite(v)) return {0, 0, 0};
        c[i] = std::max(v, 0.0f);
    }
    c = toneMapPbrNeutral(c);
    std::array<uint8_t, 3> bytes{};
    for (int i = 0; i < 3; ++i)
        bytes[i] = static_cast<uint8_t>(std::lround(std::clamp(srgbEncode(c[i]), 0.0f, 1.0f) * 255.0f));
    return bytes;
}

void writePreviewPng(const std::filesystem::path& path, const RgbaImage& linear, float exposureEv) {
    const size_t pixels = static_cast<size_t>(std::max(linear.width, 0)) * std::max(linear.height, 0);
    if (linear.width <= 0 || linear.height <= 0 || linear.rgba.size() != pixels * 4)
        throw std::runtime_error("cannot write " + path.string() + ": the image has no pixels or a wrong size");
    if (!std::isfinite(exposureEv))
        throw std::runtime_error("cannot write " + path.string() + ": the exposure is not a finite number");
    const float exposureScale = std::exp2(exposureEv);
    std::vector<uint8_t> rgb8(pixels * 3);
    for (size_t p = 0; p < pixels; ++p) {
        const std::array<uint8_t, 3> bytes = previewPixel(&linear.rgba[p * 4], exposureScale);
        std::copy(bytes.begin(), bytes.end(), rgb8.begin() + static_cast<ptrdiff_t>(p * 3));
    }

    std::vector<uint8_t> encoded;
    auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<uint8_t>*>(context);
        out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &encoded, linear.width, linear.height, 3, rgb8.data(), linear.width * 3))
        throw std::runtime_error("cannot write " + path.string() + ": the PNG encoder failed");
    replaceFileAtomically(path, [&](const std::filesystem::path& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out.write(reinterpret_cast<const char*>(encoded.data()), static_cast<std::streamsize>(encoded.size()));
        out.close();
        if (!out) throw std::runtime_error(std::string("the write failed (") + std::strerror(errno) + ")");
    });
}

}  // namespace rt
