#pragma once
// An 8-bit sRGB PNG preview of a linear HDR image, for looking at a render without an EXR viewer. The EXR
// stays the result; the preview is for eyes only.
//
// Per pixel: radiance * 2^exposureEv, then the Khronos PBR Neutral tone mapper (Khronos 3D Commerce, 2024,
// github.com/KhronosGroup/ToneMapping, PBR_Neutral/README.md), then the sRGB OETF (IEC 61966-2-1), then
// rounding to 8 bits. PBR Neutral rather than ACES (fitted or not): rendertool renders glTF, whose colours
// are linear Rec. 709, and PBR Neutral is made for exactly that: below its compression start (0.76) it only
// subtracts a small offset, so a base colour lit by unit white light shows as that base colour with its hue
// kept, where ACES shifts hues and darkens mid-tones; above it, highlights roll off smoothly to white.
#include <array>
#include <cstdint>
#include <filesystem>

#include "engine/io/exr_image.h"

namespace rt {

// Khronos PBR Neutral on one non-negative linear Rec. 709 colour; the result is linear and in [0, 1].
std::array<float, 3> toneMapPbrNeutral(std::array<float, 3> linear);
// The sRGB transfer function (linear [0, 1] to encoded [0, 1]).
float srgbEncode(float linear);
// One pixel's whole path to 8-bit sRGB. NaN or infinite components make the whole pixel black (a visible
// hole, never a bright streak); negative components count as 0.
std::array<uint8_t, 3> previewPixel(const float* linearRgb, float exposureScale);

// Writes `linear` (alpha ignored) as an RGB8 PNG through a temporary sibling and a rename. Throws
// std::runtime_error naming the file on any failure; the target is untouched then.
void writePreviewPng(const std::filesystem::path& path, const RgbaImage& linear, float exposureEv);

}  // namespace rt
