#pragma once
// OpenEXR output and input. A write goes to a temporary sibling file that is renamed over the target only
// once complete, so a failed or interrupted run never leaves a half-written image.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rt {

struct RgbaImage {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;  // row-major, top row first, 4 floats per pixel

    float* pixel(int x, int y) { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
    const float* pixel(int x, int y) const { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
};

using ExrMetadata = std::vector<std::pair<std::string, std::string>>;

enum class ExrPixelType { Float, Half };

// Throws std::runtime_error with one sentence naming the file on any failure; the target is untouched then.
void writeExr(const std::filesystem::path& path, const RgbaImage& image, ExrPixelType type,
              const ExrMetadata& metadata);
// Reads R, G, B (and A, else 1) as float. String attributes are returned in `metadata` when given.
RgbaImage readExr(const std::filesystem::path& path, ExrMetadata* metadata = nullptr);

// Checks before any GPU work that `path` can be written: its directory exists and is writable.
// Returns an empty string when fine, else one sentence.
std::string checkOutputPath(const std::filesystem::path& path);

}  // namespace rt
