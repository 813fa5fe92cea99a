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

// Written as string attributes; the key is the attribute name (rendertool's own start with "rendertool/").
using ExrMetadata = std::vector<std::pair<std::string, std::string>>;

enum class ExrPixelType { Float, Half };

// An extra image beside the beauty (an AOV), stored by the EXR layer convention as channels named
// "layer.channel": {"albedo", {"R", "G", "B"}} becomes albedo.R, albedo.G, albedo.B; {"normal", {"X", "Y",
// "Z"}} and {"depth", {"Z"}} likewise. Layer and channel names are non-empty and contain no '.'.
struct ExrLayer {
    std::string name;
    std::vector<std::string> channels;
    std::vector<float> values;  // the beauty's size and row order, channels.size() floats per pixel
};

// Throws std::runtime_error with one sentence naming the file on any failure (also a layer whose size or
// names are wrong); the target is untouched then. Every channel, the layers' too, is `type`. The header
// also carries the standard chromaticities attribute: Rec. 709 primaries and D65 white, the linear colour
// space glTF defines and rendertool renders in, so colour-managed viewers need not guess.
void writeExr(const std::filesystem::path& path, const RgbaImage& image, ExrPixelType type,
              const ExrMetadata& metadata, const std::vector<ExrLayer>& layers = {});
// Reads R, G, B (and A, else 1) as float. String attributes are returned in `metadata` when given.
RgbaImage readExr(const std::filesystem::path& path, ExrMetadata* metadata = nullptr);
// Reads every channel "layerName.*" as float. The channels come in the order R, G, B, A, X, Y, Z, then any
// others alphabetically (EXR itself keeps channels sorted by name, which would give B, G, R). Throws when
// the file has no such layer.
ExrLayer readExrLayer(const std::filesystem::path& path, const std::string& layerName);
// Every channel name in the file, sorted as EXR stores them.
std::vector<std::string> readExrChannelNames(const std::filesystem::path& path);

// Checks before any GPU work that `path` can be written: it ends in `extension`, its directory exists and
// is writable, and it is not a directory. Returns an empty string when fine, else one sentence.
std::string checkOutputPath(const std::filesystem::path& path, const std::string& extension = ".exr");

}  // namespace rt
