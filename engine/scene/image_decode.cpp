#include "engine/scene/image_decode.h"

#include <climits>
#include <cstring>

// A private copy of stb_image: only the glTF formats, no stdio, static symbols so it cannot clash with the
// copy inside libtinygltf, and dimensions capped inside the decoder as well.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#define STBI_MAX_DIMENSIONS 16384
#include <stb/stb_image.h>

namespace rt::scene {

std::optional<DecodedImage> decodeImage(const uint8_t* bytes, size_t size, uint64_t maxBytes,
                                        std::string* why) {
    if (bytes == nullptr || size == 0) {
        *why = "no image data";
        return std::nullopt;
    }
    if (size > static_cast<size_t>(INT_MAX)) {
        *why = "encoded image larger than 2 GiB";
        return std::nullopt;
    }
    const int length = static_cast<int>(size);
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(bytes, length, &w, &h, &channels)) {
        *why = std::string("not a readable PNG or JPEG (") + stbi_failure_reason() + ")";
        return std::nullopt;
    }
    if (w <= 0 || h <= 0 || static_cast<uint32_t>(w) > kMaxImageDimension ||
        static_cast<uint32_t>(h) > kMaxImageDimension) {
        *why = std::to_string(w) + "x" + std::to_string(h) + " exceeds " +
               std::to_string(kMaxImageDimension) + " texels on a side";
        return std::nullopt;
    }
    const uint64_t decodedBytes = uint64_t{static_cast<uint32_t>(w)} * static_cast<uint32_t>(h) * 4;
    if (decodedBytes > maxBytes) {
        *why = std::to_string(w) + "x" + std::to_string(h) + " would exceed the texture memory budget (" +
               std::to_string(maxBytes) + " bytes left)";
        return std::nullopt;
    }
    stbi_uc* pixels = stbi_load_from_memory(bytes, length, &w, &h, &channels, 4);
    if (pixels == nullptr) {
        *why = std::string("corrupt image (") + stbi_failure_reason() + ")";
        return std::nullopt;
    }
    DecodedImage image;
    image.width = static_cast<uint32_t>(w);
    image.height = static_cast<uint32_t>(h);
    image.rgba8.assign(pixels, pixels + size_t{image.width} * image.height * 4);
    stbi_image_free(pixels);
    return image;
}

}  // namespace rt::scene
