#include "engine/scene/gltf_materials.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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

// A textureInfo wherever it sits: a core slot (tinygltf parsed it) or a material extension's (raw JSON).
struct TextureInfoRef {
    int index = -1;  // -1 = the slot is empty
    int texCoord = 0;
    const tinygltf::Value* transform = nullptr;  // its KHR_texture_transform object, if any
};

const tinygltf::Value* transformOf(const tinygltf::ExtensionMap& extensions) {
    auto it = extensions.find("KHR_texture_transform");
    return it != extensions.end() && it->second.IsObject() ? &it->second : nullptr;
}

TextureInfoRef infoRef(const tinygltf::TextureInfo& info) {
    return {info.index, info.texCoord, transformOf(info.extensions)};
}

TextureInfoRef infoRef(const tinygltf::NormalTextureInfo& info) {
    return {info.index, info.texCoord, transformOf(info.extensions)};
}

int checkedIndex(const tinygltf::Value& value, const char* name, const Loc& loc) {
    if (!value.IsNumber()) loc.fail(std::string(name) + " is not a number");
    const double number = value.GetNumberAsDouble();
    if (!(number >= 0.0 && number < 1e9) || number != std::floor(number)) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", number);
        loc.fail(std::string(name) + " " + text + " is not a valid index");
    }
    return static_cast<int>(number);
}

// A textureInfo inside a material extension, e.g. KHR_materials_specular's specularTexture.
TextureInfoRef infoRef(const tinygltf::Value& extension, const char* slot, const Loc& loc) {
    const tinygltf::Value& info = extension.Get(slot);
    if (info.Type() == tinygltf::NULL_TYPE) return {};
    Loc slotLoc = loc.with(slot);
    if (!info.IsObject()) slotLoc.fail("is not a textureInfo object");
    TextureInfoRef ref;
    ref.index = checkedIndex(info.Get("index"), "index", slotLoc);
    if (info.Has("texCoord")) ref.texCoord = checkedIndex(info.Get("texCoord"), "texCoord", slotLoc);
    const tinygltf::Value& extensions = info.Get("extensions");
    if (extensions.IsObject() && extensions.Get("KHR_texture_transform").IsObject())
        ref.transform = &extensions.Get("KHR_texture_transform");
    return ref;
}

glm::vec2 transformPair(const tinygltf::Value& transform, const char* name, glm::vec2 fallback,
                        const Loc& loc) {
    const tinygltf::Value& value = transform.Get(name);
    if (value.Type() == tinygltf::NULL_TYPE) return fallback;
    if (!value.IsArray() || value.ArrayLen() != 2 || !value.Get(0).IsNumber() || !value.Get(1).IsNumber())
        loc.fail(std::string(name) + " must be an array of 2 numbers");
    const glm::dvec2 pair(value.Get(0).GetNumberAsDouble(), value.Get(1).GetNumberAsDouble());
    if (!std::isfinite(pair.x) || !std::isfinite(pair.y)) loc.fail(std::string(name) + " is NaN or infinite");
    return glm::vec2(pair);
}

// KHR_texture_transform over the slot's own texCoord (the extension's texCoord overrides it). Sets
// other than 0 and 1 are not kept: they warn and read TEXCOORD_0.
TextureTransform textureTransform(const TextureInfoRef& ref, const Loc& slotLoc, Diagnostics& diag) {
    TextureTransform uv;
    int texCoord = ref.texCoord;
    if (ref.transform != nullptr) {
        const tinygltf::Value& t = *ref.transform;
        Loc transformLoc = slotLoc.with("KHR_texture_transform");
        uv.offset = transformPair(t, "offset", uv.offset, transformLoc);
        uv.scale = transformPair(t, "scale", uv.scale, transformLoc);
        if (t.Has("rotation")) {
            if (!t.Get("rotation").IsNumber()) transformLoc.fail("rotation is not a number");
            uv.rotation = checkedScalar(t.Get("rotation").GetNumberAsDouble(), -1e30f, 1e30f, "rotation",
                                        transformLoc);
        }
        if (t.Has("texCoord")) texCoord = checkedIndex(t.Get("texCoord"), "texCoord", transformLoc);
    }
    if (texCoord < 0 || texCoord > 1) {
        diag.warn(slotLoc, "texCoord " + std::to_string(texCoord) +
                               " is not supported (only sets 0 and 1 are read); TEXCOORD_0 used");
        texCoord = 0;
    }
    uv.texCoord = static_cast<uint32_t>(texCoord);
    return uv;
}

// Reads one texture slot: the Scene texture (kNoTexture when empty or undecodable) and its coordinates.
// A slot that reads TEXCOORD_1 is named in `texcoord1Slots`, for the primitives that lack the set.
int32_t slotTexture(const TextureInfoRef& ref, ColorSpace space, const char* slot, TextureBuilder& textures,
                    Diagnostics& diag, const Loc& loc, TextureTransform& uv, std::string& texcoord1Slots) {
    if (ref.index < 0) return kNoTexture;
    Loc slotLoc = loc.with(slot);
    uv = textureTransform(ref, slotLoc, diag);
    if (uv.texCoord == 1) texcoord1Slots += (texcoord1Slots.empty() ? "" : ", ") + std::string(slot);
    return textures.get(ref.index, space, slotLoc);
}

const tinygltf::Value* extensionOf(const tinygltf::Material& mat, const char* name, const Loc& loc) {
    auto it = mat.extensions.find(name);
    if (it == mat.extensions.end()) return nullptr;
    if (!it->second.IsObject()) loc.fail(std::string(name) + " is not an object");
    return &it->second;
}

// A number of a material extension, `fallback` when absent; NaN, infinite or non-numbers are errors.
float extensionScalar(const tinygltf::Value& extension, const char* name, float fallback, float lo, float hi,
                      const Loc& loc) {
    const tinygltf::Value& value = extension.Get(name);
    if (value.Type() == tinygltf::NULL_TYPE) return fallback;
    if (!value.IsNumber()) loc.fail(std::string(name) + " is not a number");
    return checkedScalar(value.GetNumberAsDouble(), lo, hi, name, loc);
}

struct MaterialTextures {
    TextureBuilder& builder;
    Diagnostics& diag;
    const Loc& loc;
    std::string texcoord1Slots;

    int32_t read(const TextureInfoRef& ref, ColorSpace space, const char* slot, TextureTransform& uv) {
        return slotTexture(ref, space, slot, builder, diag, loc, uv, texcoord1Slots);
    }
};

// KHR_materials_specular: the strength in specularTexture's A channel (linear), the F0 colour in
// specularColorTexture's RGB (sRGB). The colour factor may exceed 1 (the ratified schema has no maximum).
void readSpecular(const tinygltf::Material& mat, Material& out, MaterialTextures& textures) {
    const Loc extLoc = textures.loc.with("KHR_materials_specular");
    const tinygltf::Value* ext = extensionOf(mat, "KHR_materials_specular", textures.loc);
    if (ext == nullptr) return;
    out.specularFactor = extensionScalar(*ext, "specularFactor", 1.0f, 0.0f, 1.0f, extLoc);
    const tinygltf::Value& colour = ext->Get("specularColorFactor");
    if (colour.Type() != tinygltf::NULL_TYPE) {
        if (!colour.IsArray()) extLoc.fail("specularColorFactor is not an array");
        std::vector<double> values;
        for (int i = 0; i < static_cast<int>(colour.ArrayLen()); ++i) {
            if (!colour.Get(i).IsNumber()) extLoc.fail("specularColorFactor holds a non-number");
            values.push_back(colour.Get(i).GetNumberAsDouble());
        }
        std::vector<float> c = checkedFactor(values, 3, "specularColorFactor", extLoc);
        out.specularColorFactor = glm::max(glm::vec3(c[0], c[1], c[2]), 0.0f);
    }
    out.specularTexture = textures.read(infoRef(*ext, "specularTexture", extLoc), ColorSpace::Linear,
                                        "specularTexture", out.specularUv);
    out.specularColorTexture = textures.read(infoRef(*ext, "specularColorTexture", extLoc), ColorSpace::Srgb,
                                             "specularColorTexture", out.specularColorUv);
}

// KHR_materials_transmission (R channel, linear), KHR_materials_ior, and of KHR_materials_volume only
// whether the surface is thin: thicknessFactor 0 (its default) means light leaves the surface unbent.
void readTransmission(const tinygltf::Material& mat, Material& out, MaterialTextures& textures) {
    const Loc& loc = textures.loc;
    if (const tinygltf::Value* ext = extensionOf(mat, "KHR_materials_transmission", loc)) {
        const Loc extLoc = loc.with("KHR_materials_transmission");
        out.transmission = extensionScalar(*ext, "transmissionFactor", 0.0f, 0.0f, 1.0f, extLoc);
        out.transmissionTexture =
            textures.read(infoRef(*ext, "transmissionTexture", extLoc), ColorSpace::Linear,
                          "transmissionTexture", out.transmissionUv);
    }
    if (const tinygltf::Value* ext = extensionOf(mat, "KHR_materials_ior", loc)) {
        const Loc extLoc = loc.with("KHR_materials_ior");
        const float ior = extensionScalar(*ext, "ior", 1.5f, 0.0f, 1e6f, extLoc);
        // The schema allows exactly 0 (an infinite index, F0 = 1) or at least 1.
        out.ior = ior == 0.0f ? 0.0f : std::max(ior, 1.0f);
        if (ior != out.ior) {
            char text[32];
            std::snprintf(text, sizeof text, "%g", ior);
            textures.diag.warn(extLoc, "ior " + std::string(text) + " is below 1 (and not 0); 1 used");
        }
    }
    if (const tinygltf::Value* ext = extensionOf(mat, "KHR_materials_volume", loc)) {
        const Loc extLoc = loc.with("KHR_materials_volume");
        out.thinWalled = extensionScalar(*ext, "thicknessFactor", 0.0f, 0.0f, 1e30f, extLoc) == 0.0f;
    }
}

Material convertMaterial(const tinygltf::Material& mat, TextureBuilder& textures, const Loc& loc,
                         Diagnostics& diag, std::string& texcoord1Slots) {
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
    MaterialTextures slots{textures, diag, loc, {}};
    out.baseColorTexture =
        slots.read(infoRef(pbr.baseColorTexture), ColorSpace::Srgb, "baseColorTexture", out.baseColorUv);
    out.metallicRoughnessTexture = slots.read(infoRef(pbr.metallicRoughnessTexture), ColorSpace::Linear,
                                              "metallicRoughnessTexture", out.metallicRoughnessUv);
    out.emissiveTexture =
        slots.read(infoRef(mat.emissiveTexture), ColorSpace::Srgb, "emissiveTexture", out.emissiveUv);
    out.normalTexture =
        slots.read(infoRef(mat.normalTexture), ColorSpace::Linear, "normalTexture", out.normalUv);
    readSpecular(mat, out, slots);
    readTransmission(mat, out, slots);
    out.unlit = mat.extensions.count("KHR_materials_unlit") > 0;
    texcoord1Slots = std::move(slots.texcoord1Slots);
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
        std::string texcoord1Slots;
        out.push_back(convertMaterial(model.materials[m], textures,
                                      Loc().with("material", static_cast<int64_t>(m)), diag, texcoord1Slots));
        use.needsTangents.push_back(out.back().normalTexture != kNoTexture);
        use.texcoord1Slots.push_back(std::move(texcoord1Slots));
    }
    // The glTF default material: white, fully metallic, fully rough (glTF 2.0, section 3.9.6).
    Material fallback;
    fallback.name = "glTF default";
    fallback.isDefault = true;
    use.defaultMaterial = static_cast<uint32_t>(out.size());
    use.needsTangents.push_back(false);
    use.texcoord1Slots.emplace_back();
    out.push_back(fallback);
    return use;
}

}  // namespace rt::scene::detail
