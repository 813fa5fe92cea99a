#include "engine/scene/gltf_loader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <string_view>

#include "engine/scene/diagnostics.h"
#include "engine/scene/emitters.h"
#include "engine/scene/gltf_geometry.h"
#include "engine/scene/gltf_json_prepass.h"
#include "engine/scene/gltf_materials.h"
#include "engine/scene/gltf_nodes.h"
#include "engine/scene/gltf_scene_parts.h"
#include "engine/scene/gltf_unrendered.h"
#include "engine/scene/scene_validation.h"

namespace rt::scene {

using detail::Diagnostics;
using detail::InputError;
using detail::Loc;

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string lowercase(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

// Reads a regular file of at most maxBytes; devices and FIFOs are refused so a URI cannot hang the load
// or stream without end.
bool readBounded(const std::filesystem::path& path, uint64_t maxBytes, std::vector<unsigned char>& out,
                 std::string& why) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        why = std::filesystem::exists(path, ec) ? "not a regular file" : "no such file";
        return false;
    }
    const uint64_t size = std::filesystem::file_size(path, ec);
    if (ec) {
        why = ec.message();
        return false;
    }
    if (size > maxBytes) {
        why = std::to_string(size) + " bytes exceed what is left of the limit on bytes read (" +
              std::to_string(maxBytes) + ")";
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    out.resize(size);
    if (!in || !in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(size))) {
        why = "read error";
        return false;
    }
    return true;
}

// One budget for everything a load reads from disk: a file that lists the same big .bin under a hundred
// buffers (or images) must not make a hundred copies of it.
struct FsContext {
    uint64_t budgetBytes = 0;
    uint64_t bytesRead = 0;
};

bool fsFileExists(const std::string& path, void*) {
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

std::string fsExpandPath(const std::string& path, void*) {
    return path;
}

bool fsReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto* fs = static_cast<FsContext*>(user);
    std::string why;
    if (!readBounded(path, fs->budgetBytes - fs->bytesRead, *out, why)) {
        if (err) *err = why;
        return false;
    }
    fs->bytesRead += out->size();
    return true;
}

bool fsWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "rendertool never writes glTF files";
    return false;
}

// tinygltf decodes images inside parsing and fails the whole load on a bad one; this callback only keeps
// the bytes of URI images (buffer-view images are read later through checked ranges), so a missing or
// corrupt texture becomes a warning and only textures that are used get decoded.
bool captureImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                  const unsigned char* bytes, int size, void* user) {
    if (image->bufferView >= 0 || bytes == nullptr || size <= 0) return true;
    auto* encoded = static_cast<detail::EncodedImages*>(user);
    (*encoded)[index].assign(bytes, bytes + size);
    return true;
}

// tinygltf turns JSON into its Value type recursively (extras, extensions): a file nested a million levels
// deep would overflow the stack. Counts brackets outside strings.
void checkJsonNesting(std::span<const uint8_t> text) {
    int depth = 0;
    bool inString = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const uint8_t c = text[i];
        if (inString) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                inString = false;
            continue;
        }
        if (c == '"')
            inString = true;
        else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonNesting) {
                throw InputError("JSON nested deeper than " + std::to_string(kMaxJsonNesting) + " levels");
            }
        } else if (c == ']' || c == '}')
            --depth;
    }
}

// The JSON chunk of a GLB, when the header is sane enough to find it (tinygltf reports the rest).
std::span<const uint8_t> glbJson(std::span<const uint8_t> bytes) {
    if (bytes.size() < 20) return {};
    uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    if (length > bytes.size() - 20) return {};
    return bytes.subspan(20, length);
}

std::string oneLine(std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    while (!text.empty() && text.back() == ' ') text.pop_back();
    // tinygltf quotes whole data URIs in some messages; a megabyte of base64 helps nobody.
    constexpr size_t kMaxLength = 240;
    if (text.size() > kMaxLength) text = text.substr(0, kMaxLength) + "...";
    return text;
}

bool contains(const std::string& text, const char* part) {
    return text.find(part) != std::string::npos;
}

// tinygltf's own words, with the glTF object named where it can be told: tinygltf stops at the first
// buffer it cannot load, so the buffers already parsed say which one that was.
std::string describeParseError(const std::string& err, const tinygltf::Model& partial) {
    const bool bufferError = contains(err, "File not found") || contains(err, "File size mismatch") ||
                             contains(err, "File read error") || contains(err, "File is empty") ||
                             contains(err, "in Buffer") || contains(err, "binary size") ||
                             contains(err, "non binary glTF file buffer") || contains(err, "empty BIN chunk");
    if (!bufferError)
        return "not a valid glTF file: " + (err.empty() ? std::string("unknown parse error") : oneLine(err));
    const std::string buffer = "buffer " + std::to_string(partial.buffers.size());
    if (contains(err, "Failed to decode 'uri'"))
        return buffer + ": its data URI does not decode to byteLength bytes";
    if (contains(err, "File size mismatch"))
        return buffer + ": file size differs from byteLength (truncated?): " + oneLine(err);
    return buffer + ": " + oneLine(err);
}

// What tinygltf says about a cut-off GLB ("Invalid glTF binary.") does not say why.
void checkGlbHeader(std::span<const uint8_t> bytes) {
    if (bytes.size() < 12 || std::memcmp(bytes.data(), "glTF", 4) != 0)
        throw InputError("not a GLB file (no glTF magic)");
    uint32_t version = 0, length = 0;
    std::memcpy(&version, bytes.data() + 4, 4);
    std::memcpy(&length, bytes.data() + 8, 4);
    if (version != 2) throw InputError("GLB version " + std::to_string(version) + " is not 2");
    if (length > bytes.size()) {
        throw InputError("GLB header says " + std::to_string(length) + " bytes but the file has " +
                         std::to_string(bytes.size()) + " (truncated)");
    }
}

struct Parsed {
    tinygltf::Model model;
    detail::EncodedImages images;
    uint64_t externalBytes = 0;
    std::string recoveredErrors;
};

void checkExtensions(const tinygltf::Model& model, Diagnostics& diag);

// tinygltf fails on some files that need an extension we cannot decode before checkExtensions could
// name it (a Draco primitive's index accessor has no bufferView), so extensionsRequired, read from the
// JSON alone, gets the same check first.
void checkRequiredExtensionsFirst(const std::vector<std::string>& required) {
    if (required.empty()) return;
    tinygltf::Model onlyRequired;
    onlyRequired.extensionsRequired = required;
    Diagnostics unused;  // no extensionsUsed, so nothing to warn about
    checkExtensions(onlyRequired, unused);
}

void parse(std::span<const uint8_t> bytes, bool binary, const std::filesystem::path& baseDir,
           uint64_t maxFileBytes, Parsed& out) {
    if (bytes.size() > std::numeric_limits<uint32_t>::max()) throw InputError("file larger than 4 GiB");
    if (binary) checkGlbHeader(bytes);
    const std::span<const uint8_t> jsonBytes = binary ? glbJson(bytes) : bytes;
    checkJsonNesting(jsonBytes);
    const detail::JsonPrepass prepass = detail::prepassJson(
        std::string_view(reinterpret_cast<const char*>(jsonBytes.data()), jsonBytes.size()));
    checkRequiredExtensionsFirst(prepass.extensionsRequired);
    // Index accessors without a bufferView: tinygltf parses a copy with a placeholder view (see
    // gltf_json_prepass.h); the read budget still counts the file as it is on disk.
    const uint64_t fileBytes = bytes.size();
    std::vector<uint8_t> patchedGlb;
    if (!prepass.patchedJson.empty()) {
        if (binary) {
            patchedGlb = detail::replaceGlbJson(bytes, prepass.patchedJson);
            bytes = patchedGlb;
        } else {
            bytes = {reinterpret_cast<const uint8_t*>(prepass.patchedJson.data()), prepass.patchedJson.size()};
        }
        if (bytes.size() > std::numeric_limits<uint32_t>::max()) throw InputError("file larger than 4 GiB");
    }
    FsContext fsContext{maxFileBytes > fileBytes ? maxFileBytes - fileBytes : 0, 0};
    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(&captureImage, &out.images);
    gltf.SetFsCallbacks({&fsFileExists, &fsExpandPath, &fsReadWholeFile, &fsWriteWholeFile, &fsContext});
    std::string err, warn;
    const std::string base = baseDir.empty() ? std::string(".") : baseDir.string();
    const auto length = static_cast<unsigned int>(bytes.size());
    const bool ok = binary
                        ? gltf.LoadBinaryFromMemory(&out.model, &err, &warn, bytes.data(), length, base)
                        : gltf.LoadASCIIFromString(&out.model, &err, &warn,
                                                   reinterpret_cast<const char*>(bytes.data()), length, base);
    // tinygltf's warnings are all about images, which the texture stage reports in its own words.
    if (!ok) throw InputError(describeParseError(err, out.model));
    detail::undoPlaceholders(prepass, out.model);
    // tinygltf also reports problems it recovered from (e.g. a malformed factor left at its default).
    out.recoveredErrors = err;
    out.externalBytes = fsContext.bytesRead;
}

struct UnsupportedExtension {
    const char* name;
    const char* why;
};

constexpr UnsupportedExtension kKnownUnsupported[] = {
    {"KHR_draco_mesh_compression", "Draco-compressed meshes cannot be decoded"},
    {"EXT_meshopt_compression", "meshopt-compressed buffers cannot be decoded"},
    {"KHR_meshopt_compression", "meshopt-compressed buffers cannot be decoded"},
    {"KHR_texture_basisu", "KTX2/Basis textures cannot be decoded"},
    {"EXT_texture_webp", "WebP textures cannot be decoded"},
};

void checkExtensions(const tinygltf::Model& model, Diagnostics& diag) {
    const auto& supported = supportedRequiredExtensions();
    for (const std::string& ext : model.extensionsRequired) {
        if (std::find(supported.begin(), supported.end(), ext) != supported.end()) continue;
        std::string why = "rendertool does not implement it";
        for (const auto& known : kKnownUnsupported) {
            if (ext == known.name) why = known.why;
        }
        throw InputError("extension " + ext + " is required but not supported: " + why);
    }
    // One warning per extension the file uses and we do not render; KHR_materials_variants has its own,
    // which says what is shown instead (gltf_unrendered.cpp).
    for (const std::string& ext : model.extensionsUsed) {
        if (std::find(supported.begin(), supported.end(), ext) != supported.end()) continue;
        if (ext == "KHR_materials_variants") continue;
        diag.warn(Loc("extension " + ext), "used by the file but not rendered; ignored");
    }
}

struct ChosenScene {
    int index = -1;
    std::vector<int> roots;
    Loc loc;
};

ChosenScene chooseScene(const tinygltf::Model& model, const LoadOptions& options, Diagnostics& diag) {
    const size_t count = model.scenes.size();
    ChosenScene chosen;
    if (options.sceneIndex) {
        chosen.index = *options.sceneIndex;
        if (chosen.index < 0 || static_cast<size_t>(chosen.index) >= count) {
            Loc("--scene-index " + std::to_string(chosen.index))
                .fail("the file has " + std::to_string(count) + " scenes");
        }
    } else if (model.defaultScene >= 0) {
        chosen.index = model.defaultScene;
        if (static_cast<size_t>(chosen.index) >= count) {
            Loc().fail("default scene " + std::to_string(chosen.index) + " does not exist (the file has " +
                       std::to_string(count) + ")");
        }
    } else if (count > 0) {
        chosen.index = 0;
    }
    if (chosen.index >= 0) {
        chosen.loc = Loc().with("scene", chosen.index);
        chosen.roots = model.scenes[static_cast<size_t>(chosen.index)].nodes;
    } else {
        // glTF leaves a file without scenes undefined; showing every root node is the useful reading.
        std::vector<bool> isChild(model.nodes.size(), false);
        for (const auto& node : model.nodes) {
            for (int c : node.children) {
                if (c >= 0 && static_cast<size_t>(c) < isChild.size()) isChild[static_cast<size_t>(c)] = true;
            }
        }
        for (size_t n = 0; n < model.nodes.size(); ++n) {
            if (!isChild[n]) chosen.roots.push_back(static_cast<int>(n));
        }
        if (!model.nodes.empty()) diag.warn(Loc(), "the file has no scenes; all root nodes are shown");
    }
    if (chosen.roots.empty())
        chosen.loc.fail(chosen.index >= 0 ? "the scene has no nodes" : "the file has no scenes and no nodes");
    return chosen;
}

struct Instance {
    const detail::MeshGeometry* geometry;
    glm::dmat4 worldFromObject;
    int node;
    int mesh;
};

struct PlacedGeometry {
    std::map<int, detail::MeshGeometry> shared;                // meshes at their own weights, decoded once
    std::vector<std::unique_ptr<detail::MeshGeometry>> owned;  // meshes at a node's own morph weights
    std::vector<Instance> instances;
    uint64_t triangles = 0;
    uint64_t vertices = 0;
    uint64_t sourceTriangles = 0;  // these three count every instance
    uint64_t droppedNonFinite = 0;
    uint64_t droppedDegenerate = 0;
};

const detail::MeshGeometry& meshFor(const tinygltf::Model& model, const tinygltf::Node& node,
                                    const detail::MaterialUse& use, PlacedGeometry& placed,
                                    Diagnostics& diag) {
    const std::vector<double>& meshWeights = model.meshes[static_cast<size_t>(node.mesh)].weights;
    if (!node.weights.empty()) {
        placed.owned.push_back(std::make_unique<detail::MeshGeometry>(
            detail::decodeMesh(model, node.mesh, node.weights, use, diag)));
        return *placed.owned.back();
    }
    auto it = placed.shared.find(node.mesh);
    if (it == placed.shared.end()) {
        it = placed.shared.emplace(node.mesh, detail::decodeMesh(model, node.mesh, meshWeights, use, diag))
                 .first;
    }
    return it->second;
}

PlacedGeometry placeMeshes(const tinygltf::Model& model, const detail::SceneNodes& nodes,
                           const detail::MaterialUse& use, const LoadOptions& options, Diagnostics& diag) {
    PlacedGeometry placed;
    for (int n : nodes.order) {
        const tinygltf::Node& node = model.nodes[static_cast<size_t>(n)];
        if (node.mesh < 0) continue;
        Loc loc = Loc().with("node", n);
        if (static_cast<size_t>(node.mesh) >= model.meshes.size()) {
            loc.fail("mesh " + std::to_string(node.mesh) + " does not exist (the file has " +
                     std::to_string(model.meshes.size()) + ")");
        }
        const glm::dmat4& world = nodes.worldFromNode[static_cast<size_t>(n)];
        const double det = glm::determinant(glm::dmat3(world));
        if (!(std::abs(det) > 0.0) || !std::isfinite(det)) {
            diag.warn(
                loc, "singular transform (a scale of 0?); mesh " + std::to_string(node.mesh) + " not placed");
            continue;
        }
        const detail::MeshGeometry& geometry = meshFor(model, node, use, placed, diag);
        placed.triangles += geometry.triangleCount;
        placed.vertices += geometry.vertexCount;
        placed.sourceTriangles += geometry.sourceTriangleCount;
        placed.droppedNonFinite += geometry.droppedNonFinite;
        placed.droppedDegenerate += geometry.droppedDegenerate;
        if (placed.triangles > options.maxTriangles) {
            loc.fail("the scene has more than " + std::to_string(options.maxTriangles) +
                     " triangles (the limit) once mesh " + std::to_string(node.mesh) + " is placed here");
        }
        placed.instances.push_back({&geometry, world, n, node.mesh});
    }
    return placed;
}

bool anyTangents(const PlacedGeometry& placed, const detail::MaterialUse& use) {
    for (const Instance& instance : placed.instances) {
        for (const auto& prim : instance.geometry->primitives) {
            if (use.needsTangents[prim.material]) return true;
        }
    }
    return false;
}

void flatten(const PlacedGeometry& placed, const detail::MaterialUse& use, Scene& scene) {
    const bool tangents = anyTangents(placed, use);
    scene.positions.reserve(placed.vertices);
    scene.normals.reserve(placed.vertices);
    scene.texcoords.reserve(placed.vertices);
    if (tangents) scene.tangents.reserve(placed.vertices);
    scene.triangles.reserve(placed.triangles);
    scene.triangleMaterials.reserve(placed.triangles);
    for (const Instance& instance : placed.instances) {
        if (!detail::appendInstance(scene, *instance.geometry, instance.worldFromObject, tangents)) {
            Loc()
                .with("node", instance.node)
                .fail("mesh " + std::to_string(instance.mesh) + " placed here leaves the float range");
        }
    }
}

void computeBounds(Scene& scene) {
    glm::vec3 lo(std::numeric_limits<float>::max());
    glm::vec3 hi(std::numeric_limits<float>::lowest());
    for (const glm::vec3& p : scene.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    scene.boundsMin = lo;
    scene.boundsMax = hi;
}

[[noreturn]] void failEmpty(const ChosenScene& chosen, const PlacedGeometry& placed) {
    if (placed.droppedNonFinite + placed.droppedDegenerate > 0) {
        chosen.loc.fail("no triangles left: " + std::to_string(placed.droppedNonFinite) +
                        " dropped for NaN or infinite positions, " +
                        std::to_string(placed.droppedDegenerate) + " for zero area");
    }
    chosen.loc.fail("nothing to render: no node places a mesh with triangles");
}

void fillStats(Scene& scene, const detail::SceneNodes& nodes, const PlacedGeometry& placed,
               uint64_t fileBytes) {
    LoadStats& s = scene.stats;
    s.triangleCount = scene.triangles.size();
    s.vertexCount = scene.positions.size();
    s.meshCount = static_cast<uint32_t>(placed.shared.size() + placed.owned.size());
    s.meshInstanceCount = static_cast<uint32_t>(placed.instances.size());
    s.nodeCount = static_cast<uint32_t>(nodes.order.size());
    s.materialCount = static_cast<uint32_t>(scene.materials.size());
    s.textureCount = static_cast<uint32_t>(scene.textures.size());
    s.punctualLightCount = static_cast<uint32_t>(scene.lights.size());
    s.sourceTriangleCount = placed.sourceTriangles;
    s.droppedNonFiniteTriangles = placed.droppedNonFinite;
    s.droppedDegenerateTriangles = placed.droppedDegenerate;
    s.fileBytes = fileBytes;
}

Scene buildScene(std::span<const uint8_t> bytes, bool binary, const std::filesystem::path& name,
                 const std::filesystem::path& baseDir, const LoadOptions& options, Clock::time_point start,
                 double readMs) {
    Scene scene;
    scene.sourcePath = name;
    LoadPhaseTimes& times = scene.stats.times;
    times.readMs = readMs;
    Diagnostics diag;

    Clock::time_point phase = Clock::now();
    Parsed parsed;
    parse(bytes, binary, baseDir, options.maxFileBytes, parsed);
    const tinygltf::Model& model = parsed.model;
    if (!parsed.recoveredErrors.empty())
        diag.warn(Loc(), "glTF problems ignored: " + oneLine(parsed.recoveredErrors));
    checkExtensions(model, diag);
    ChosenScene chosen = chooseScene(model, options, diag);
    scene.gltfScene = chosen.index;
    detail::SceneNodes nodes = detail::collectSceneNodes(model, chosen.roots, chosen.loc);
    times.parseMs = msSince(phase);

    phase = Clock::now();
    detail::TextureBuilder textures(model, parsed.images, options.maxTextureBytes, scene.textures, diag);
    detail::MaterialUse use = detail::convertMaterials(model, textures, scene.materials, diag);
    times.texturesMs = msSince(phase);

    phase = Clock::now();
    PlacedGeometry placed = placeMeshes(model, nodes, use, options, diag);
    if (placed.triangles == 0) failEmpty(chosen, placed);
    flatten(placed, use, scene);
    times.geometryMs = msSince(phase);

    phase = Clock::now();
    computeBounds(scene);
    scene.lights = detail::placeLights(model, nodes, diag);
    scene.emitters = findEmitters(scene);
    scene.stats.emissiveTriangleCount = scene.emitters.size();
    scene.camera = detail::chooseCamera(model, nodes, scene, options, chosen.index, diag);
    detail::warnUnrendered(model, nodes, scene.camera, diag);
    scene.environment = detail::chooseEnvironment(scene, options, diag);
    fillStats(scene, nodes, placed, bytes.size() + parsed.externalBytes);
    diag.finish();
    for (const std::string& warning : diag.warnings) scene.warnings.push_back(name.string() + ": " + warning);
    if (std::vector<std::string> problems = findSceneProblems(scene); !problems.empty()) {
        throw InputError("internal error, the loaded scene is inconsistent: " + problems.front());
    }
    times.finishMs = msSince(phase);
    times.totalMs = msSince(start);
    return scene;
}

Scene loadGuarded(std::span<const uint8_t> bytes, bool binary, const std::filesystem::path& name,
                  const std::filesystem::path& baseDir, const LoadOptions& options, Clock::time_point start,
                  double readMs) {
    // Everything below may throw; this is the one place where it becomes a single SceneError line.
    try {
        return buildScene(bytes, binary, name, baseDir, options, start, readMs);
    } catch (const SceneError&) {
        throw;
    } catch (const InputError& e) {
        throw SceneError(name, e.what());
    } catch (const std::bad_alloc&) {
        throw SceneError(name, "out of memory while loading");
    } catch (const std::exception& e) {
        throw SceneError(name, std::string("unexpected error: ") + e.what());
    } catch (...) {
        throw SceneError(name, "unexpected error");
    }
}

}  // namespace

// Everything the loader reads and the renderer shows; KHR_materials_volume only as far as thin-walled or
// not (thicknessFactor), which is what a surface renderer can show of it.
const std::vector<std::string>& supportedRequiredExtensions() {
    static const std::vector<std::string> kSupported = {
        "KHR_mesh_quantization",      "KHR_lights_punctual",    "KHR_texture_transform",
        "KHR_materials_emissive_strength",                      "KHR_materials_unlit",
        "KHR_materials_specular",     "KHR_materials_transmission",
        "KHR_materials_ior",          "KHR_materials_volume"};
    return kSupported;
}

Scene loadSceneFromMemory(std::span<const uint8_t> bytes, bool binary, const std::filesystem::path& name,
                          const std::filesystem::path& baseDir, const LoadOptions& options) {
    return loadGuarded(bytes, binary, name, baseDir, options, Clock::now(), 0.0);
}

Scene loadScene(const std::filesystem::path& file, const LoadOptions& options) {
    const Clock::time_point start = Clock::now();
    const std::string ext = lowercase(file.extension().string());
    if (ext != ".gltf" && ext != ".glb") {
        throw SceneError(
            file, "unsupported file type \"" + file.extension().string() + "\" (expected .gltf or .glb)");
    }
    std::vector<unsigned char> bytes;
    std::string why;
    try {
        if (!readBounded(file, options.maxFileBytes, bytes, why))
            throw SceneError(file, "cannot read: " + why);
    } catch (const std::bad_alloc&) {
        throw SceneError(file, "out of memory while reading");
    }
    const double readMs = msSince(start);
    return loadGuarded(bytes, ext == ".glb", file, file.parent_path(), options, start, readMs);
}

}  // namespace rt::scene
