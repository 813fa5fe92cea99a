#pragma once

// The scene as the renderer sees it: one world-space triangle soup with per-triangle materials, decoded
// textures, punctual lights, an environment and a camera. Plain arrays, no Vulkan, so the GPU side can
// upload each vector as one buffer and the tests need no device.

#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rt::scene {

// One line: "<file>: mesh 3, primitive 0, accessor 7: index 90000 out of range for 4096 vertices".
class SceneError : public std::runtime_error {
public:
    SceneError(const std::filesystem::path& file, const std::string& detail);
    const std::filesystem::path& file() const { return file_; }
    const std::string& detail() const { return detail_; }  // the message without the file name

private:
    std::filesystem::path file_;
    std::string detail_;
};

inline constexpr int32_t kNoTexture = -1;

// Blend is kept as its own mode: a path tracer has no draw order, so the renderer should treat alpha as
// stochastic coverage (a ray passes with probability 1 - alpha). Mask compares alpha with alphaCutoff.
enum class AlphaMode : uint32_t { Opaque = 0, Mask = 1, Blend = 2 };

// Where a texture slot reads its coordinates: the TEXCOORD_n set and the KHR_texture_transform of the
// textureInfo (uv' = T(offset) * R(rotation) * S(scale) * uv, as the extension defines it). The identity
// when the file has no transform.
struct TextureTransform {
    glm::vec2 offset{0.0f};
    float rotation = 0.0f;  // radians, as in KHR_texture_transform
    glm::vec2 scale{1.0f};
    uint32_t texCoord = 0;  // 0 = TEXCOORD_0, 1 = TEXCOORD_1 (the extension's texCoord overrides the slot's)
    // Rows of the 2x3 affine map: uv' = (dot(row0, (u, v, 1)), dot(row1, (u, v, 1))).
    glm::vec3 row0() const;
    glm::vec3 row1() const;
    glm::vec2 apply(glm::vec2 uv) const;
    bool isIdentity() const;
};

struct Material {
    std::string name;
    glm::vec4 baseColorFactor{1.0f};  // linear RGBA, multiplies baseColorTexture
    float metallic = 1.0f;            // multiplies the B channel of metallicRoughnessTexture
    float roughness = 1.0f;           // multiplies the G channel of metallicRoughnessTexture
    glm::vec3 emissive{0.0f};         // emissiveFactor * KHR_materials_emissive_strength, linear radiance
    int32_t baseColorTexture = kNoTexture;  // indices into Scene::textures, kNoTexture = none
    int32_t metallicRoughnessTexture = kNoTexture;
    int32_t emissiveTexture = kNoTexture;
    int32_t normalTexture = kNoTexture;
    float normalScale = 1.0f;
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    bool doubleSided = false;
    bool isDefault = false;  // the glTF default material, appended for primitives that name none
    // Texture coordinates of each slot above (TEXCOORD_n and KHR_texture_transform).
    TextureTransform baseColorUv, metallicRoughnessUv, emissiveUv, normalUv;

    // KHR_materials_specular: the dielectric's specular strength and F0 colour (factor 0 makes a
    // dielectric purely Lambertian). specularTexture's A channel multiplies specularFactor,
    // specularColorTexture's RGB (sRGB) multiplies specularColorFactor.
    float specularFactor = 1.0f;
    glm::vec3 specularColorFactor{1.0f};
    int32_t specularTexture = kNoTexture;
    int32_t specularColorTexture = kNoTexture;
    TextureTransform specularUv, specularColorUv;

    // KHR_materials_transmission (R channel of transmissionTexture multiplies the factor) with
    // KHR_materials_ior. thinWalled: no KHR_materials_volume, or thicknessFactor 0, so light passes the
    // surface without bending, as the extensions define it.
    float transmission = 0.0f;
    int32_t transmissionTexture = kNoTexture;
    TextureTransform transmissionUv;
    float ior = 1.5f;        // >= 1, or exactly 0 (the extension's "infinite" index: F0 = 1)
    bool thinWalled = true;

    bool unlit = false;  // KHR_materials_unlit: the base colour is the radiance, light does not matter
};

bool isEmissive(const Material& material);

// sRGB for baseColor and emissive textures, linear for data (metallicRoughness, normal); a glTF texture
// used both ways becomes two Scene textures.
enum class ColorSpace : uint32_t { Srgb = 0, Linear = 1 };
enum class WrapMode : uint32_t { Repeat = 0, ClampToEdge = 1, MirroredRepeat = 2 };
enum class FilterMode : uint32_t { Nearest = 0, Linear = 1 };

struct Texture {
    std::string name;
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba8;  // width * height * 4 bytes, first row = texture coordinate v = 0
    ColorSpace colorSpace = ColorSpace::Srgb;
    WrapMode wrapS = WrapMode::Repeat;
    WrapMode wrapT = WrapMode::Repeat;
    FilterMode magFilter = FilterMode::Linear;
    FilterMode minFilter = FilterMode::Linear;
    bool wantsMipmaps = true;  // the sampler's minFilter asks for mipmaps (or names no filter)
    int32_t gltfTexture = -1;
    int32_t gltfImage = -1;
};

// An emissive triangle that is one of the scene's area lights, with the power it emits: area x pi x the
// mean over the triangle of emissiveFactor x emissive texture x strength (each colour's mean, averaged
// over R, G, B; the texture box-filtered, emitters.h says how it is integrated). Triangles whose emission integrates to zero (a black part of an emissive texture) are
// not lights: BSDF-sampled rays still see their emission, with no light-sampling pdf to weigh against.
struct Emitter {
    uint32_t triangle = 0;  // index into Scene::triangles
    float power = 0.0f;     // watts (radiometric units as glTF's are taken, see PunctualLight), > 0
};

enum class LightType : uint32_t { Point = 0, Spot = 1, Directional = 2 };

// KHR_lights_punctual, placed by its node. glTF's photometric units are taken as radiometric: point and
// spot intensity (candela) becomes radiant intensity, directional (lux) becomes irradiance.
struct PunctualLight {
    std::string name;
    LightType type = LightType::Point;
    glm::vec3 position{0.0f};       // world space; unused for directional lights
    glm::vec3 direction{0, 0, -1};  // world space, unit, the way the light travels (node's -Z)
    glm::vec3 intensity{1.0f};      // linear colour * intensity
    float range = 0.0f;             // 0 = unlimited
    float innerConeAngle = 0.0f;    // radians, spot only
    float outerConeAngle = 0.785398163f;
    int32_t gltfLight = -1;
    int32_t gltfNode = -1;
};

struct Environment {
    glm::vec3 radiance{0.0f};  // constant radiance, or the scale applied to equirectMap
    std::optional<std::filesystem::path> equirectMap;  // an .exr the renderer reads (equirectangular)
    bool isDefault = false;  // added because the scene's own lights are too weak to see it by (see decision)
    std::string decision;    // one line: why the environment is what it is (printed by rendertool)
};

struct Camera {
    glm::vec3 position{0, 0, 1};
    glm::vec3 target{0.0f};
    glm::vec3 up{0, 1, 0};
    float fovYRadians = 0.785398163f;
    float aspectRatio = 0.0f;   // from the glTF camera; 0 = not given, use the image's
    bool fromFile = false;      // a glTF perspective camera, else framed from the bounds
    bool framedInside = false;  // the default framing judged the scene an interior and stood inside it
    bool overridden = false;    // --look-from / --look-at / --up / --fov changed it
    int32_t gltfCamera = -1;
    int32_t gltfNode = -1;
};

struct LoadPhaseTimes {
    double readMs = 0;      // file bytes into memory
    double parseMs = 0;     // tinygltf: JSON, buffers, data URIs, external files
    double texturesMs = 0;  // image decoding and texture assembly
    double geometryMs = 0;  // accessors, triangulation, normals, tangents, flattening
    double finishMs = 0;    // bounds, camera, lights, environment
    double totalMs = 0;
};

struct LoadStats {
    uint64_t triangleCount = 0;        // in Scene::triangles
    uint64_t sourceTriangleCount = 0;  // as the file places them, before dropping (each instance counted)
    uint64_t vertexCount = 0;
    uint32_t meshCount = 0;          // distinct glTF meshes that reached the scene
    uint32_t meshInstanceCount = 0;  // nodes that placed a mesh
    uint32_t nodeCount = 0;          // nodes in the chosen scene's hierarchy
    uint32_t materialCount = 0;      // includes the appended default material
    uint32_t textureCount = 0;
    uint32_t punctualLightCount = 0;
    uint64_t emissiveTriangleCount = 0;
    uint64_t droppedNonFiniteTriangles = 0;  // each instance counted
    uint64_t droppedDegenerateTriangles = 0;
    uint64_t fileBytes = 0;
    LoadPhaseTimes times;
};

struct Scene {
    std::filesystem::path sourcePath;
    int32_t gltfScene = -1;  // the glTF scene that was flattened, -1 when the file has none

    // Per vertex, world space. tangents is empty unless a material has a normal texture; then it has one
    // entry per vertex (xyz unit, w = bitangent sign as in glTF).
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> texcoords;
    std::vector<glm::vec4> tangents;
    // Empty unless some primitive has the attribute; then one entry per vertex (COLOR_0 as linear RGBA,
    // multiplying the base colour, white where a primitive has none; TEXCOORD_1, zero where a primitive
    // has none, or a copy of TEXCOORD_0 where its material reads set 1, which the loader warns about).
    // Only TEXCOORD_0 and TEXCOORD_1 are read: a texture asking for another set reads set 0.
    std::vector<glm::vec4> colors;
    std::vector<glm::vec2> texcoords1;

    // Counter-clockwise seen from the side the shading normal points to (mirroring transforms are undone).
    std::vector<glm::uvec3> triangles;
    std::vector<uint32_t> triangleMaterials;  // index into materials, one per triangle

    std::vector<Material> materials;  // never empty: the glTF default material is always the last
    std::vector<Texture> textures;
    std::vector<PunctualLight> lights;
    std::vector<Emitter> emitters;  // the area lights, in triangle order
    Environment environment;
    Camera camera;

    glm::vec3 boundsMin{0.0f};
    glm::vec3 boundsMax{0.0f};

    std::vector<std::string> warnings;  // each one line, "<file>: <glTF object>: <what happened>"
    LoadStats stats;
};

// The triangles of Scene::emitters, in order: the scene's area lights.
std::vector<uint32_t> emissiveTriangles(const Scene& scene);

}  // namespace rt::scene
