#pragma once

// glTF materials, textures, samplers and images to Scene materials and decoded Scene textures. Image
// bytes come from buffer views (checked here) or from what tinygltf read for a URI (handed over by the
// loader's image callback); a texture whose image is missing or undecodable gives a warning and the
// material keeps its factor.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "engine/scene/diagnostics.h"
#include "engine/scene/gltf_geometry.h"
#include "engine/scene/image_decode.h"
#include "engine/scene/scene.h"

namespace tinygltf {
class Model;
}

namespace rt::scene::detail {

// Encoded bytes of URI images (external files and data URIs), keyed by glTF image index.
using EncodedImages = std::map<int, std::vector<uint8_t>>;

class TextureBuilder {
public:
    TextureBuilder(const tinygltf::Model& model, const EncodedImages& encoded, uint64_t maxTextureBytes,
                   std::vector<Texture>& out, Diagnostics& diag);

    // The Scene texture for glTF texture `index` in `space`, creating it on first use; kNoTexture (with a
    // warning) when its image cannot be had. Fails on indices that do not exist.
    int32_t get(int index, ColorSpace space, const Loc& slotLoc);

private:
    const DecodedImage* image(int imageIndex, const Loc& loc);
    std::optional<std::span<const uint8_t>> encodedBytes(int imageIndex, const Loc& loc) const;
    void applySampler(int samplerIndex, Texture& texture, const Loc& loc);

    const tinygltf::Model& model_;
    const EncodedImages& encoded_;
    uint64_t bytesLeft_;
    std::vector<Texture>& out_;
    Diagnostics& diag_;
    std::map<int, std::optional<DecodedImage>> decoded_;  // nullopt = failed, already warned
    std::map<std::pair<int, ColorSpace>, int32_t> created_;
};

// Converts every file material (keeping glTF indices) and appends the glTF default material.
MaterialUse convertMaterials(const tinygltf::Model& model, TextureBuilder& textures,
                             std::vector<Material>& out, Diagnostics& diag);

}  // namespace rt::scene::detail
