#include "engine/io/exr_image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <half.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <stdexcept>

#include "engine/io/atomic_file.h"

namespace rt {
namespace {

constexpr std::array<const char*, 4> kBeautyChannels = {"R", "G", "B", "A"};

// One image buffer as the writer sees it: `floatsPerPixel` interleaved floats per pixel, channel c at
// offset c, named channelNames[c] in the file.
struct InterleavedSource {
    std::vector<std::string> channelNames;
    const float* values;
    size_t floatsPerPixel;
};

bool isPlainName(const std::string& name) { return !name.empty() && name.find('.') == std::string::npos; }

// Layer names and sizes are checked before anything is written, so a bad layer costs no file.
void checkLayers(const RgbaImage& image, const std::vector<ExrLayer>& layers) {
    const size_t pixels = static_cast<size_t>(image.width) * image.height;
    std::set<std::string> layerNames;
    for (const ExrLayer& layer : layers) {
        if (!isPlainName(layer.name))
            throw std::runtime_error("the layer name '" + layer.name + "' is empty or contains a '.'");
        if (!layerNames.insert(layer.name).second)
            throw std::runtime_error("the layer " + layer.name + " is given twice");
        if (layer.channels.empty()) throw std::runtime_error("the layer " + layer.name + " has no channels");
        std::set<std::string> channelNames;
        for (const std::string& channel : layer.channels) {
            if (!isPlainName(channel))
                throw std::runtime_error("the layer " + layer.name + " has a channel name '" + channel +
                                         "' that is empty or contains a '.'");
            if (!channelNames.insert(channel).second)
                throw std::runtime_error("the layer " + layer.name + " names the channel " + channel + " twice");
        }
        if (layer.values.size() != pixels * layer.channels.size())
            throw std::runtime_error("the layer " + layer.name + " has " + std::to_string(layer.values.size()) +
                                     " values where " + std::to_string(image.width) + "x" +
                                     std::to_string(image.height) + " pixels of " +
                                     std::to_string(layer.channels.size()) + " channels need " +
                                     std::to_string(pixels * layer.channels.size()));
    }
}

void writeChannels(const std::filesystem::path& path, const RgbaImage& image, ExrPixelType type,
                   const ExrMetadata& metadata, const std::vector<ExrLayer>& layers) {
    std::vector<InterleavedSource> sources;
    sources.push_back({{kBeautyChannels.begin(), kBeautyChannels.end()}, image.rgba.data(), 4});
    for (const ExrLayer& layer : layers) {
        InterleavedSource source{{}, layer.values.data(), layer.channels.size()};
        for (const std::string& channel : layer.channels) source.channelNames.push_back(layer.name + "." + channel);
        sources.push_back(std::move(source));
    }

    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::addChromaticities(header, Imf::Chromaticities());  // the default is Rec. 709 with D65 white
    for (const auto& [key, value] : metadata) header.insert(key, Imf::StringAttribute(value));
    const Imf::PixelType pixelType = type == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
    for (const InterleavedSource& source : sources)
        for (const std::string& name : source.channelNames) header.channels().insert(name, Imf::Channel(pixelType));

    // Half output converts each source once into a buffer of the same layout; the frame buffer points into
    // these, so they live until writePixels has run.
    std::vector<std::vector<half>> halves(sources.size());
    Imf::FrameBuffer frame;
    for (size_t s = 0; s < sources.size(); ++s) {
        const InterleavedSource& source = sources[s];
        const size_t count = static_cast<size_t>(image.width) * image.height * source.floatsPerPixel;
        char* base = reinterpret_cast<char*>(const_cast<float*>(source.values));
        size_t elementBytes = sizeof(float);
        if (type == ExrPixelType::Half) {
            halves[s].resize(count);
            for (size_t i = 0; i < count; ++i) halves[s][i] = half(source.values[i]);
            base = reinterpret_cast<char*>(halves[s].data());
            elementBytes = sizeof(half);
        }
        const size_t pixelStride = source.floatsPerPixel * elementBytes;
        for (size_t c = 0; c < source.channelNames.size(); ++c)
            frame.insert(source.channelNames[c],
                         Imf::Slice(pixelType, base + c * elementBytes, pixelStride, pixelStride * image.width));
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(image.height);
}

// Reads the named channels as float into one interleaved buffer (channels.size() floats per pixel);
// a channel the file lacks reads as `fill[c]`.
std::vector<float> readInterleaved(Imf::InputFile& file, const std::vector<std::string>& channels,
                                   const std::vector<double>& fill, int* width, int* height) {
    const Imath::Box2i window = file.header().dataWindow();
    *width = window.max.x - window.min.x + 1;
    *height = window.max.y - window.min.y + 1;
    const size_t perPixel = channels.size();
    std::vector<float> values(static_cast<size_t>(*width) * *height * perPixel, 0.0f);
    const ptrdiff_t pixelStride = static_cast<ptrdiff_t>(perPixel * sizeof(float));
    const ptrdiff_t rowStride = pixelStride * *width;
    Imf::FrameBuffer frame;
    for (size_t c = 0; c < perPixel; ++c) {
        // OpenEXR addresses a pixel as base + x * xStride + y * yStride with the data window's own
        // coordinates, so the base is moved back by the window's origin.
        char* base = reinterpret_cast<char*>(values.data() + c) - static_cast<ptrdiff_t>(window.min.x) * pixelStride -
                     static_cast<ptrdiff_t>(window.min.y) * rowStride;
        frame.insert(channels[c], Imf::Slice(Imf::FLOAT, base, pixelStride, rowStride, 1, 1, fill[c]));
    }
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    return values;
}

// R, G, B, A, X, Y, Z first, in that order; any other name after them, alphabetically.
int conventionalChannelRank(const std::string& name) {
    static const std::array<const char*, 7> kOrder = {"R", "G", "B", "A", "X", "Y", "Z"};
    for (size_t i = 0; i < kOrder.size(); ++i)
        if (name == kOrder[i]) return static_cast<int>(i);
    return static_cast<int>(kOrder.size());
}

}  // namespace

void writeExr(const std::filesystem::path& path, const RgbaImage& image, ExrPixelType type,
              const ExrMetadata& metadata, const std::vector<ExrLayer>& layers) {
    if (image.width <= 0 || image.height <= 0 ||
        image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
        throw std::runtime_error("cannot write " + path.string() + ": the image has no pixels or a wrong size");
    try {
        checkLayers(image, layers);
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot write " + path.string() + ": " + e.what());
    }
    replaceFileAtomically(path, [&](const std::filesystem::path& tmp) {
        writeChannels(tmp, image, type, metadata, layers);
    });
}

RgbaImage readExr(const std::filesystem::path& path, ExrMetadata* metadata) {
    try {
        Imf::InputFile file(path.c_str());
        RgbaImage image;
        image.rgba = readInterleaved(file, {kBeautyChannels.begin(), kBeautyChannels.end()}, {0.0, 0.0, 0.0, 1.0},
                                     &image.width, &image.height);
        if (metadata) {
            metadata->clear();
            const Imf::Header& header = file.header();
            for (auto it = header.begin(); it != header.end(); ++it) {
                if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
                    metadata->emplace_back(it.name(), s->value());
            }
        }
        return image;
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot read " + path.string() + ": " + e.what());
    }
}

ExrLayer readExrLayer(const std::filesystem::path& path, const std::string& layerName) {
    try {
        Imf::InputFile file(path.c_str());
        ExrLayer layer;
        layer.name = layerName;
        const std::string prefix = layerName + ".";
        const Imf::ChannelList& channels = file.header().channels();
        for (auto it = channels.begin(); it != channels.end(); ++it) {
            const std::string name = it.name();
            // Only the layer's own channels: "albedo.R", not a nested layer's "albedo.lobe.R".
            if (name.rfind(prefix, 0) == 0 && isPlainName(name.substr(prefix.size())))
                layer.channels.push_back(name.substr(prefix.size()));
        }
        if (layer.channels.empty()) throw std::runtime_error("there is no layer named " + layerName);
        std::stable_sort(layer.channels.begin(), layer.channels.end(), [](const std::string& a, const std::string& b) {
            return conventionalChannelRank(a) < conventionalChannelRank(b);
        });
        std::vector<std::string> fullNames;
        for (const std::string& channel : layer.channels) fullNames.push_back(prefix + channel);
        int width = 0, height = 0;
        layer.values = readInterleaved(file, fullNames, std::vector<double>(fullNames.size(), 0.0), &width, &height);
        return layer;
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot read " + path.string() + ": " + e.what());
    }
}

std::vector<std::string> readExrChannelNames(const std::filesystem::path& path) {
    try {
        Imf::InputFile file(path.c_str());
        std::vector<std::string> names;
        const Imf::ChannelList& channels = file.header().channels();
        for (auto it = channels.begin(); it != channels.end(); ++it) names.emplace_back(it.name());
        return names;
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot read " + path.string() + ": " + e.what());
    }
}

std::string checkOutputPath(const std::filesystem::path& path, const std::string& extension) {
    if (path.empty()) return "the output path is empty";
    if (path.extension() != extension) return "the output file " + path.string() + " must end in " + extension;
    std::filesystem::path dir = path.parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
        return "the output directory " + dir.string() + " does not exist";
    if (::access(dir.c_str(), W_OK) != 0) return "the output directory " + dir.string() + " is not writable";
    if (std::filesystem::is_directory(path, ec)) return "the output path " + path.string() + " is a directory";
    return {};
}

}  // namespace rt
