#include "engine/io/exr_image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <half.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <stdexcept>

namespace rt {
namespace {

std::filesystem::path temporarySibling(const std::filesystem::path& path) {
    static std::atomic<int> counter{0};
    auto tmp = path;
    tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    return tmp;
}

void writeChannels(const std::filesystem::path& path, const RgbaImage& image, ExrPixelType type,
                   const ExrMetadata& metadata) {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const auto& [key, value] : metadata) header.insert(key, Imf::StringAttribute(value));
    const char* names[4] = {"R", "G", "B", "A"};
    Imf::PixelType pixelType = type == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
    for (const char* name : names) header.channels().insert(name, Imf::Channel(pixelType));

    Imf::FrameBuffer frame;
    std::vector<half> halves;
    if (type == ExrPixelType::Half) {
        halves.resize(image.rgba.size());
        for (size_t i = 0; i < image.rgba.size(); ++i) halves[i] = half(image.rgba[i]);
        for (int c = 0; c < 4; ++c)
            frame.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves.data() + c), 4 * sizeof(half),
                                              4 * sizeof(half) * image.width));
    } else {
        for (int c = 0; c < 4; ++c)
            frame.insert(names[c],
                         Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(image.rgba.data() + c)),
                                    4 * sizeof(float), 4 * sizeof(float) * image.width));
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(image.height);
}

}  // namespace

void writeExr(const std::filesystem::path& path, const RgbaImage& image, ExrPixelType type,
              const ExrMetadata& metadata) {
    if (image.width <= 0 || image.height <= 0 ||
        image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
        throw std::runtime_error("cannot write " + path.string() + ": the image has no pixels or a wrong size");
    auto tmp = temporarySibling(path);
    try {
        writeChannels(tmp, image, type, metadata);
        std::filesystem::rename(tmp, path);
    } catch (const std::exception& e) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error("cannot write " + path.string() + ": " + e.what());
    }
}

RgbaImage readExr(const std::filesystem::path& path, ExrMetadata* metadata) {
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        Imath::Box2i window = header.dataWindow();
        RgbaImage image;
        image.width = window.max.x - window.min.x + 1;
        image.height = window.max.y - window.min.y + 1;
        image.rgba.assign(static_cast<size_t>(image.width) * image.height * 4, 0.0f);
        Imf::FrameBuffer frame;
        const char* names[4] = {"R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c) {
            char* base = reinterpret_cast<char*>(image.rgba.data() + c) -
                         (static_cast<ptrdiff_t>(window.min.x) + static_cast<ptrdiff_t>(window.min.y) * image.width) *
                             4 * static_cast<ptrdiff_t>(sizeof(float));
            frame.insert(names[c], Imf::Slice(Imf::FLOAT, base, 4 * sizeof(float), 4 * sizeof(float) * image.width,
                                              1, 1, c == 3 ? 1.0 : 0.0));
        }
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        if (metadata) {
            metadata->clear();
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

std::string checkOutputPath(const std::filesystem::path& path) {
    if (path.empty()) return "the output path is empty";
    if (path.extension() != ".exr") return "the output file " + path.string() + " must end in .exr";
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
