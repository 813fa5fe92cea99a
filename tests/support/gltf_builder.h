#pragma once

// Writes glTF fixtures from code, so each loader test (hostile files included) states its input next
// to its expectation. json() exposes the whole document for the fields the helpers do not cover.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/scene/gltf_loader.h"

namespace rt::test {

inline constexpr int kByte = 5120;
inline constexpr int kUnsignedByte = 5121;
inline constexpr int kShort = 5122;
inline constexpr int kUnsignedShort = 5123;
inline constexpr int kUnsignedInt = 5125;
inline constexpr int kFloat = 5126;

class GltfBuilder {
public:
    GltfBuilder();

    nlohmann::json& json() { return doc_; }
    std::vector<uint8_t>& buffer() { return bin_; }  // buffer 0, written as a data URI, .bin or GLB chunk

    // Appends raw bytes to buffer 0 at a 4-byte boundary; returns their offset.
    size_t addBytes(const void* data, size_t size);
    int addBufferView(size_t offset, size_t length, size_t stride = 0);
    int addAccessor(int bufferView, int componentType, uint64_t count, const std::string& type,
                    size_t byteOffset = 0, bool normalized = false);

    // Tightly packed float or index data, each in its own buffer view.
    int addVec3(const std::vector<glm::vec3>& values, bool withMinMax = false);
    int addVec2(const std::vector<glm::vec2>& values);
    int addVec4(const std::vector<glm::vec4>& values);
    int addIndices(const std::vector<uint32_t>& indices, int componentType = kUnsignedInt);

    // A primitive object; attributes maps semantic -> accessor.
    static nlohmann::json primitive(const std::map<std::string, int>& attributes, int indices = -1,
                                    int material = -1, int mode = -1);
    int addMesh(const std::vector<nlohmann::json>& primitives);
    // One triangle-list primitive from positions and optional indices.
    int addTriangleMesh(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices = {},
                        int material = -1);
    int addNode(const nlohmann::json& node);
    int addScene(const std::vector<int>& roots, bool makeDefault = true);
    int addMaterial(const nlohmann::json& material);
    // An image (PNG bytes in a buffer view) and a texture using it, with its own sampler when one is given;
    // returns the texture index.
    int addTexture(const std::vector<uint8_t>& png, const nlohmann::json& sampler = nullptr);

    std::string gltfText() const;                                    // buffer 0 as a base64 data URI
    std::vector<uint8_t> glbBytes() const;                           // buffer 0 as the BIN chunk
    void writeGltf(const std::filesystem::path& file) const;         // data URI
    void writeGltfWithBin(const std::filesystem::path& file) const;  // buffer 0 in <stem>.bin beside it
    void writeGlb(const std::filesystem::path& file) const;

private:
    int push(const char* array, const nlohmann::json& value);
    nlohmann::json docWithBuffer(const std::string& uri) const;

    nlohmann::json doc_;
    std::vector<uint8_t> bin_;
};

std::string base64(const uint8_t* data, size_t size);

// A PNG of width x height RGBA8 pixels (first row first), stored without compression: fixtures state
// their texels in code instead of carrying image files.
std::vector<uint8_t> encodePng(uint32_t width, uint32_t height, const std::vector<uint8_t>& rgba);

// A fresh directory under the system temp directory, removed with its contents on destruction.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

// Loads what the builder describes without touching the disk (as .gltf text, or as .glb bytes).
rt::scene::Scene loadBuilt(const GltfBuilder& builder, const rt::scene::LoadOptions& options = {},
                           bool glb = false);

// The SceneError message of a load that must fail, or "" when it succeeded (a test then fails on the
// missing substring and shows the empty text).
std::string loadError(const GltfBuilder& builder, const rt::scene::LoadOptions& options = {},
                      bool glb = false);
std::string errorOf(const std::function<void()>& load);

// Scenes shared between projects, read-only: ../shared/scenes.
std::filesystem::path sharedScene(const std::string& relative);
std::filesystem::path sourcePath(const std::string& relative);

void writeFile(const std::filesystem::path& file, const std::string& text);
void writeFile(const std::filesystem::path& file, const std::vector<uint8_t>& bytes);

}  // namespace rt::test
