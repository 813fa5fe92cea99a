#pragma once

// PNG and JPEG (the image formats core glTF allows) to RGBA8 with stb_image, sized before decoding so a
// small hostile file cannot ask for gigabytes.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rt::scene {

inline constexpr uint32_t kMaxImageDimension = 16384;

struct DecodedImage {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba8;  // width * height * 4, first row at the top
};

// nullopt with *why set when the bytes are no PNG/JPEG, are corrupt, exceed kMaxImageDimension on a side
// or would decode to more than maxBytes.
std::optional<DecodedImage> decodeImage(const uint8_t* bytes, size_t size, uint64_t maxBytes,
                                        std::string* why);

}  // namespace rt::scene
