#include "engine/scene/gltf_materials.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>

namespace rt::scene::detail {
namespace {

std::string outOf(const char* kind, int index, size_t count) {
    return std::string(kind) + " " + std::to_string(index) + " does not exist (the file has " +
           std::to_string(count) + ")";
}

WrapMode wrapMode(int gl, const Loc& loc, Diagnostics& diag) {
    switch (gl) {
        case TINYGLTF_TEXTURE_WRAP_REPEAT:
            return WrapMode::Repeat;
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
            return WrapMode::ClampToEdge;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
            return WrapMode::MirroredRepeat;
        default:
            diag.warn(loc, "wrap mode " + std::to_string(gl) + " is unknown; REPEAT used");
            return WrapMode::Repeat;
    }
}

std::vector<float> checkedFactor(const std::vector<double>& values, size_t size, const char* name,
                                 const Loc& loc) {
    if (values.size() != size) {
        loc.fail(std::string(name) + " has " + std::to_string(values.size()) + " numbers, expected " +
                 std::to_string(size));
    }
    std::vector<float> out(size);
    for (size_t i = 0; i < size; ++i) {
        if (!std::isfinite(values[i])) loc.fail(std::string(name) + " is NaN or infinite");
        out[i] = static_cast<float>(values[i]);
    }
    return out;
}

float checkedScalar(double value, float lo, float hi, const char* name, const Loc& loc) {
    if (!std::isfinite(value)) loc.fail(std::string(name) + " is NaN or infinite");
    return std::clamp(static_cast<float>(value), lo, hi);
}

// KHR_materials_emissive_strength scales emissiveFactor beyond 1 (glTF otherwise caps it at 1).
float emissiveStrength(const tinygltf::Material& mat, const Loc& loc) {
    auto it = mat.extensions.find("KHR_materials_emissive_strength");
    if (it == mat.extensions.end() || !it->second.IsObject()) return 1.0f;
    const tinygltf::Value& strength = it->second.Get("emissiveStrength");
    if (!strength.IsNumber()) return 1.0f;
    return checkedScalar(strength.GetNumberAsDouble(), 0.0f, 1e30f, "emissiveStrength", loc);
}

AlphaMode alphaMode(const std::string& mode, const Loc& loc, Diagnostics& diag) {
    if (mode == "OPAQUE") return AlphaMode::Opaque;
    if (mode == "MASK") return AlphaMode::Mask;
    if (mode == "BLEND") return AlphaMode::Blend;
    diag.warn(loc, "alphaMode \"" + mode + "\" is unknown; OPAQUE used");
    return AlphaMode::Opaque;
}

int32_t slotTexture(int index, int texCoord, ColorSpace space, const char* slot, TextureBuilder& textures,
                    Diagnostics& diag, const Loc& loc) {
    if (index < 0) return kNoTexture;
    Loc slotLoc = loc.with(slot);
    if (texCoord != 0)
        diag.warn(slotLoc, "texCoord " + std::to_string(texCoord) + " is not supported; TEXCOORD_0 used");
    return textures.get(index, space, slotLoc);
}

Material convertMaterial(const tinygltf::Material& mat, TextureBuilder& textures, const Loc& loc,
                         Diagnostics& diag) {
    const tinygltf::PbrMetallicRoughness& pbr = mat.pbrMetallicRoughness;
    Material out;
    out.name = mat.name;
    std::vector<float> base = checkedFactor(pbr.baseColorFactor, 4, "baseColorFactor", loc);
    out.baseColorFactor = glm::clamp(glm::vec4(base[0], base[1], base[2], base[3]), 0.0f, 1.0f);
    out.metallic = checkedScalar(pbr.metallicFactor, 0.0f, 1.0f, "metallicFactor", loc);
    out.roughness = checkedScalar(pbr.roughnessFactor, 0.0f, 1.0f, "roughnessFactor", loc);
    std::vector<float> emissive = checkedFactor(mat.emissiveFactor, 3, "emissiveFactor", loc);
    out.emissive =
        glm::max(glm::vec3(emissive[0], emissive[1], emissive[2]), 0.0f) * emissiveStrength(mat, loc);
    out.alphaMode = alphaMode(mat.alphaMode, loc, diag);
    out.alphaCutoff = checkedScalar(mat.alphaCutoff, 0.0f, 1.0f, "alphaCutoff", loc);
    out.doubleSided = mat.doubleSided;
    out.normalScale = checkedScalar(mat.normalTexture.scale, -1e6f, 1e6f, "normalTexture.scale", loc);
    out.baseColorTexture = slotTexture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                       ColorSpace::Srgb, "baseColorTexture", textures, diag, loc);
    out.metallicRoughnessTexture =
        slotTexture(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                    ColorSpace::Linear, "metallicRoughnessTexture", textures, diag, loc);
    out.emissiveTexture = slotTexture(mat.emissiveTexture.index, mat.emissiveTexture.texCoord,
                                      ColorSpace::Srgb, "emissiveTexture", textures, diag, loc);
    out.normalTexture = slotTexture(mat.normalTexture.index, mat.normalTexture.texCoord, ColorSpace::Linear,
                                    "normalTexture", textures, diag, loc);
    return out;
}

}  // namespace

TextureBuilder::TextureBuilder(const tinygltf::Model& model, const EncodedImages& encoded,
                               uint64_t maxTextureBytes, std::vector<Texture>& out, Diagnostics& diag)
    : model_(model), encoded_(encoded), bytesLeft_(maxTextureBytes), out_(out), diag_(diag) {}

std::optional<std::span<const uint8_t>> TextureBuilder::encodedBytes(int imageIndex, const Loc& loc) const {
    const tinygltf::Image& img = model_.images[static_cast<size_t>(imageIndex)];
    if (img.bufferView < 0) {
        auto it = encoded_.find(imageIndex);
        if (it == encoded_.end()) return std::nullopt;
        return std::span<const uint8_t>(it->second);
    }
    if (static_cast<size_t>(img.bufferView) >= model_.bufferViews.size()) {
        loc.fail(outOf("bufferView", img.bufferView, model_.bufferViews.size()));
    }
    const tinygltf::BufferView& view = model_.bufferViews[static_cast<size_t>(img.bufferView)];
    Loc viewLoc = loc.with("bufferView", img.bufferView);
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model_.buffers.size()) {
        viewLoc.fail(outOf("buffer", view.buffer, model_.buffers.size()));
    }
    const std::vector<unsigned char>& data = model_.buffers[static_cast<size_t>(view.buffer)].data;
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset) {
        viewLoc.fail("bytes " + std::to_string(view.byteOffset) + " + " + std::to_string(view.byteLength) +
                     " lie outside buffer " + std::to_string(view.buffer) + " of " +
                     std::to_string(data.size()) + " bytes");
    }
    return std::span<const uint8_t>(data.data() + view.byteOffset, view.byteLength);
}

const DecodedImage* TextureBuilder::image(int imageIndex, const Loc& loc) {
    auto cached = decoded_.find(imageIndex);
    if (cached != decoded_.end()) return cached->second ? &*cached->second : nullptr;
    Loc imageLoc = loc.with("image", imageIndex);
    const tinygltf::Image& img = model_.images[static_cast<size_t>(imageIndex)];
    std::optional<std::span<const uint8_t>> bytes = encodedBytes(imageIndex, imageLoc);
    std::optional<DecodedImage> decoded;
    std::string why;
    if (!bytes) {
        why = img.uri.empty() ? "no image data"
                              : "cannot read \"" + img.uri + "\" (missing or unreadable file)";
    } else {
        decoded = decodeImage(bytes->data(), bytes->size(), bytesLeft_, &why);
    }
    if (decoded) {
        bytesLeft_ -= decoded->rgba8.size();
    } else {
        diag_.warn(imageLoc, why + "; the material's factor is used instead");
    }
    auto inserted = decoded_.emplace(imageIndex, std::move(decoded)).first;
    return inserted->second ? &*inserted->second : nullptr;
}

void TextureBuilder::applySampler(int samplerIndex, Texture& texture, const Loc& loc) {
    if (samplerIndex < 0) return;  // glTF: repeat wrapping, filtering up to the implementation
    if (static_cast<size_t>(samplerIndex) >= model_.samplers.size()) {
        loc.fail(outOf("sampler", samplerIndex, model_.samplers.size()));
    }
    const tinygltf::Sampler& s = model_.samplers[static_cast<size_t>(samplerIndex)];
    Loc samplerLoc = loc.with("sampler", samplerIndex);
    texture.wrapS = wrapMode(s.wrapS, samplerLoc, diag_);
    texture.wrapT = wrapMode(s.wrapT, samplerLoc, diag_);
    texture.magFilter =
        s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ? FilterMode::Nearest : FilterMode::Linear;
    const bool nearest = s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ||
                         s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST ||
                         s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR;
    texture.minFilter = nearest ? FilterMode::Nearest : FilterMode::Linear;
    texture.wantsMipmaps =
        s.minFilter != TINYGLTF_TEXTURE_FILTER_NEAREST && s.minFilter != TINYGLTF_TEXTURE_FILTER_LINEAR;
}

int32_t TextureBuilder::get(int index, ColorSpace space, const Loc& slotLoc) {
    if (static_cast<size_t>(index) >= model_.textures.size())
        slotLoc.fail(outOf("texture", index, model_.textures.size()));
    auto known = created_.find({index, space});
    if (known != created_.end()) return known->second;
    const tinygltf::Texture& gltfTexture = model_.textures[static_cast<size_t>(index)];
    Loc textureLoc = slotLoc.with("texture", index);
    int32_t result = kNoTexture;
    if (gltfTexture.source < 0) {
        diag_.warn(textureLoc,
                   "no image source (an image format from an extension?); the factor is used instead");
    } else if (static_cast<size_t>(gltfTexture.source) >= model_.images.size()) {
        textureLoc.fail(outOf("image", gltfTexture.source, model_.images.size()));
    } else if (const DecodedImage* decoded = image(gltfTexture.source, textureLoc)) {
        Texture texture;
        texture.name = gltfTexture.name.empty() ? model_.images[static_cast<size_t>(gltfTexture.source)].name
                                                : gltfTexture.name;
        texture.width = decoded->width;
        texture.height = decoded->height;
        texture.rgba8 = decoded->rgba8;
        texture.colorSpace = space;
        texture.gltfTexture = index;
        texture.gltfImage = gltfTexture.source;
        applySampler(gltfTexture.sampler, texture, textureLoc);
        result = static_cast<int32_t>(out_.size());
        out_.push_back(std::move(texture));
    }
    created_.emplace(std::make_pair(index, space), result);
    return result;
}

MaterialUse convertMaterials(const tinygltf::Model& model, TextureBuilder& textures,
                             std::vector<Material>& out, Diagnostics& diag) {
    MaterialUse use;
    out.clear();
    out.reserve(model.materials.size() + 1);
    for (size_t m = 0; m < model.materials.size(); ++m) {
        out.push_back(convertMaterial(model.materials[m], textures,
                                      Loc().with("material", static_cast<int64_t>(m)), diag));
        use.needsTangents.push_back(out.back().normalTexture != kNoTexture);
    }
    // The glTF default material: white, fully metallic, fully rough (glTF 2.0, section 3.9.6).
    Material fallback;
    fallback.name = "glTF default";
    fallback.isDefault = true;
    use.defaultMaterial = static_cast<uint32_t>(out.size());
    use.needsTangents.push_back(false);
    out.push_back(fallback);
    return use;
}

}  // namespace rt::scene::detail
