#include "tests/support/gltf_builder.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace rt::test {

GltfBuilder::GltfBuilder() {
    doc_ = {{"asset", {{"version", "2.0"}, {"generator", "rendertool tests"}}}};
}

int GltfBuilder::push(const char* array, const nlohmann::json& value) {
    nlohmann::json& list = doc_[array];
    if (!list.is_array()) list = nlohmann::json::array();
    list.push_back(value);
    return static_cast<int>(list.size()) - 1;
}

size_t GltfBuilder::addBytes(const void* data, size_t size) {
    while (bin_.size() % 4 != 0) bin_.push_back(0);
    const size_t offset = bin_.size();
    bin_.resize(offset + size);
    if (size > 0) std::memcpy(bin_.data() + offset, data, size);
    return offset;
}

int GltfBuilder::addBufferView(size_t offset, size_t length, size_t stride) {
    nlohmann::json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
    if (stride != 0) view["byteStride"] = stride;
    return push("bufferViews", view);
}

int GltfBuilder::addAccessor(int bufferView, int componentType, uint64_t count, const std::string& type,
                             size_t byteOffset, bool normalized) {
    nlohmann::json accessor = {{"componentType", componentType}, {"count", count}, {"type", type}};
    if (bufferView >= 0) accessor["bufferView"] = bufferView;
    if (byteOffset != 0) accessor["byteOffset"] = byteOffset;
    if (normalized) accessor["normalized"] = true;
    return push("accessors", accessor);
}

int GltfBuilder::addVec3(const std::vector<glm::vec3>& values, bool withMinMax) {
    const size_t offset = addBytes(values.data(), values.size() * sizeof(glm::vec3));
    const int view = addBufferView(offset, values.size() * sizeof(glm::vec3));
    const int accessor = addAccessor(view, kFloat, values.size(), "VEC3");
    if (withMinMax && !values.empty()) {
        glm::vec3 lo = values[0], hi = values[0];
        for (const glm::vec3& v : values) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
        doc_["accessors"][accessor]["min"] = {lo.x, lo.y, lo.z};
        doc_["accessors"][accessor]["max"] = {hi.x, hi.y, hi.z};
    }
    return accessor;
}

int GltfBuilder::addVec2(const std::vector<glm::vec2>& values) {
    const size_t offset = addBytes(values.data(), values.size() * sizeof(glm::vec2));
    return addAccessor(addBufferView(offset, values.size() * sizeof(glm::vec2)), kFloat, values.size(),
                       "VEC2");
}

int GltfBuilder::addVec4(const std::vector<glm::vec4>& values) {
    const size_t offset = addBytes(values.data(), values.size() * sizeof(glm::vec4));
    return addAccessor(addBufferView(offset, values.size() * sizeof(glm::vec4)), kFloat, values.size(),
                       "VEC4");
}

int GltfBuilder::addIndices(const std::vector<uint32_t>& indices, int componentType) {
    std::vector<uint8_t> bytes;
    const size_t width = componentType == kUnsignedByte ? 1 : componentType == kUnsignedShort ? 2 : 4;
    bytes.resize(indices.size() * width);
    for (size_t i = 0; i < indices.size(); ++i)
        std::memcpy(bytes.data() + i * width, &indices[i], width);  // little-endian
    const size_t offset = addBytes(bytes.data(), bytes.size());
    return addAccessor(addBufferView(offset, bytes.size()), componentType, indices.size(), "SCALAR");
}

nlohmann::json GltfBuilder::primitive(const std::map<std::string, int>& attributes, int indices, int material,
                                      int mode) {
    nlohmann::json prim = {{"attributes", attributes}};
    if (indices >= 0) prim["indices"] = indices;
    if (material >= 0) prim["material"] = material;
    if (mode >= 0) prim["mode"] = mode;
    return prim;
}

int GltfBuilder::addMesh(const std::vector<nlohmann::json>& primitives) {
    return push("meshes", {{"primitives", primitives}});
}

int GltfBuilder::addTriangleMesh(const std::vector<glm::vec3>& positions,
                                 const std::vector<uint32_t>& indices, int material) {
    const int pos = addVec3(positions, true);
    const int idx = indices.empty() ? -1 : addIndices(indices);
    return addMesh({primitive({{"POSITION", pos}}, idx, material)});
}

int GltfBuilder::addNode(const nlohmann::json& node) {
    return push("nodes", node);
}

int GltfBuilder::addScene(const std::vector<int>& roots, bool makeDefault) {
    const int scene = push("scenes", {{"nodes", roots}});
    if (makeDefault) doc_["scene"] = scene;
    return scene;
}

int GltfBuilder::addMaterial(const nlohmann::json& material) {
    return push("materials", material);
}

int GltfBuilder::addTexture(const std::vector<uint8_t>& png, const nlohmann::json& sampler) {
    const int view = addBufferView(addBytes(png.data(), png.size()), png.size());
    nlohmann::json texture = {{"source", push("images", {{"bufferView", view}, {"mimeType", "image/png"}})}};
    if (!sampler.is_null()) texture["sampler"] = push("samplers", sampler);
    return push("textures", texture);
}

nlohmann::json GltfBuilder::docWithBuffer(const std::string& uri) const {
    nlohmann::json doc = doc_;
    if (!bin_.empty() && !doc.contains("buffers")) {
        nlohmann::json buffer = {{"byteLength", bin_.size()}};
        if (!uri.empty()) buffer["uri"] = uri;
        doc["buffers"] = nlohmann::json::array({buffer});
    }
    return doc;
}

std::string GltfBuilder::gltfText() const {
    return docWithBuffer("data:application/octet-stream;base64," + base64(bin_.data(), bin_.size())).dump();
}

std::vector<uint8_t> GltfBuilder::glbBytes() const {
    std::string json = docWithBuffer("").dump();
    while (json.size() % 4 != 0) json.push_back(' ');
    std::vector<uint8_t> bin = bin_;
    while (bin.size() % 4 != 0) bin.push_back(0);
    auto put32 = [](std::vector<uint8_t>& out, uint32_t v) {
        for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
    };
    std::vector<uint8_t> out;
    const uint32_t total = static_cast<uint32_t>(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size()));
    put32(out, 0x46546C67);  // "glTF"
    put32(out, 2);
    put32(out, total);
    put32(out, static_cast<uint32_t>(json.size()));
    put32(out, 0x4E4F534A);  // "JSON"
    out.insert(out.end(), json.begin(), json.end());
    if (!bin.empty()) {
        put32(out, static_cast<uint32_t>(bin.size()));
        put32(out, 0x004E4942);  // "BIN\0"
        out.insert(out.end(), bin.begin(), bin.end());
    }
    return out;
}

void GltfBuilder::writeGltf(const std::filesystem::path& file) const {
    writeFile(file, gltfText());
}

void GltfBuilder::writeGltfWithBin(const std::filesystem::path& file) const {
    const std::string binName = file.stem().string() + ".bin";
    writeFile(file.parent_path() / binName, bin_);
    writeFile(file, docWithBuffer(binName).dump(2));
}

void GltfBuilder::writeGlb(const std::filesystem::path& file) const {
    writeFile(file, glbBytes());
}

std::string base64(const uint8_t* data, size_t size) {
    static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((size + 2) / 3 * 4);
    for (size_t i = 0; i < size; i += 3) {
        uint32_t chunk = uint32_t{data[i]} << 16;
        if (i + 1 < size) chunk |= uint32_t{data[i + 1]} << 8;
        if (i + 2 < size) chunk |= data[i + 2];
        out += kAlphabet[(chunk >> 18) & 63];
        out += kAlphabet[(chunk >> 12) & 63];
        out += i + 1 < size ? kAlphabet[(chunk >> 6) & 63] : '=';
        out += i + 2 < size ? kAlphabet[chunk & 63] : '=';
    }
    return out;
}

namespace {

uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc = 0) {
    crc = ~crc;
    for (size_t i = 0; i < size; ++i) {
        crc ^= data[i];
        for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

void putBigEndian(std::vector<uint8_t>& out, uint32_t value) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(value >> shift));
}

void putChunk(std::vector<uint8_t>& out, const char* type, const std::vector<uint8_t>& data) {
    putBigEndian(out, static_cast<uint32_t>(data.size()));
    std::vector<uint8_t> typed(type, type + 4);
    typed.insert(typed.end(), data.begin(), data.end());
    out.insert(out.end(), typed.begin(), typed.end());
    putBigEndian(out, crc32(typed.data(), typed.size()));
}

}  // namespace

std::vector<uint8_t> encodePng(uint32_t width, uint32_t height, const std::vector<uint8_t>& rgba) {
    if (width == 0 || height == 0 || rgba.size() != size_t{width} * height * 4)
        throw std::invalid_argument("encodePng: the pixels do not fill width x height");
    // Scanlines with filter type 0, wrapped in zlib "stored" deflate blocks of at most 65535 bytes.
    std::vector<uint8_t> raw;
    for (uint32_t y = 0; y < height; ++y) {
        raw.push_back(0);
        raw.insert(raw.end(), rgba.begin() + size_t{y} * width * 4, rgba.begin() + size_t{y + 1} * width * 4);
    }
    std::vector<uint8_t> zlib = {0x78, 0x01};
    for (size_t offset = 0; offset < raw.size(); offset += 65535) {
        const size_t length = std::min<size_t>(65535, raw.size() - offset);
        zlib.push_back(offset + length == raw.size() ? 1 : 0);
        zlib.push_back(static_cast<uint8_t>(length));
        zlib.push_back(static_cast<uint8_t>(length >> 8));
        zlib.push_back(static_cast<uint8_t>(~length));
        zlib.push_back(static_cast<uint8_t>(~length >> 8));
        zlib.insert(zlib.end(), raw.begin() + static_cast<std::ptrdiff_t>(offset),
                    raw.begin() + static_cast<std::ptrdiff_t>(offset + length));
    }
    uint32_t a = 1, b = 0;  // Adler-32
    for (uint8_t byte : raw) {
        a = (a + byte) % 65521;
        b = (b + a) % 65521;
    }
    putBigEndian(zlib, (b << 16) | a);
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    std::vector<uint8_t> header;
    putBigEndian(header, width);
    putBigEndian(header, height);
    header.insert(header.end(), {8, 6, 0, 0, 0});  // 8-bit RGBA, deflate, no filter choice, no interlace
    putChunk(png, "IHDR", header);
    putChunk(png, "IDAT", zlib);
    putChunk(png, "IEND", {});
    return png;
}

TempDir::TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("rt-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

rt::scene::Scene loadBuilt(const GltfBuilder& builder, const rt::scene::LoadOptions& options, bool glb) {
    if (glb) {
        const std::vector<uint8_t> bytes = builder.glbBytes();
        return rt::scene::loadSceneFromMemory(bytes, /* binary = */ true, "built.glb", "", options);
    }
    const std::string text = builder.gltfText();
    const auto* data = reinterpret_cast<const uint8_t*>(text.data());
    return rt::scene::loadSceneFromMemory({data, text.size()}, /* binary = */ false, "built.gltf", "",
                                          options);
}

std::string loadError(const GltfBuilder& builder, const rt::scene::LoadOptions& options, bool glb) {
    return errorOf([&] { loadBuilt(builder, options, glb); });
}

std::string errorOf(const std::function<void()>& load) {
    try {
        load();
    } catch (const rt::scene::SceneError& e) {
        return e.what();
    }
    return "";
}

std::filesystem::path sharedScene(const std::string& relative) {
    return std::filesystem::path(RT_SHARED_SCENES_DIR) / relative;
}

std::filesystem::path sourcePath(const std::string& relative) {
    return std::filesystem::path(RT_SOURCE_DIR) / relative;
}

void writeFile(const std::filesystem::path& file, const std::string& text) {
    std::ofstream out(file, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) throw std::runtime_error("cannot write " + file.string());
}

void writeFile(const std::filesystem::path& file, const std::vector<uint8_t>& bytes) {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace rt::test
