#pragma once

// glTF 2.0 (.gltf with external files or data URIs, and .glb) to a flattened Scene.
//
// Policies for bad input (each error is one SceneError line naming the file and the glTF object):
//  - errors: unreadable or truncated files and buffers, accessors or buffer views out of bounds, count x
//    stride beyond the view, indices out of range, cycles in the node graph, a node listed twice, a
//    scene with no nodes or no triangles left, a required extension we cannot decode (named), malformed
//    transforms or factors (wrong length, NaN), more triangles than LoadOptions::maxTriangles.
//  - warnings (the load goes on): triangles with a NaN or infinite corner and zero-area triangles are
//    dropped, counted once per primitive; points and lines are skipped; NaN or zero normals are
//    recomputed; a texture whose image is missing, corrupt or too large is dropped and the material keeps
//    its factor; a node with a singular transform places nothing; what is loaded but not rendered as the
//    file means it gets one warning per object (gltf_unrendered.h) and per extension used but ignored.
//  - defaults: no camera -> frame the bounds (or stand inside an interior); no punctual light and
//    emitters too weak to light the scene -> a constant white environment (chooseEnvironment in
//    gltf_scene_parts.cpp has the rule); no material -> the glTF default material.
//  - skinned meshes render in their bind pose: vertices as stored, placed by their node's transform
//    (the joints are not evaluated); morph targets are applied at the node's weights, else the mesh's;
//    animations are not played.

#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace rt::scene {

inline constexpr uint64_t kDefaultMaxTriangles = uint64_t{1} << 25;        // 33.5 M, ~4 GiB of host arrays
inline constexpr uint64_t kDefaultMaxFileBytes = (uint64_t{4} << 30) - 1;  // tinygltf's lengths are 32-bit
inline constexpr uint64_t kDefaultMaxTextureBytes = uint64_t{2} << 30;     // decoded RGBA8, all textures
inline constexpr int kMaxJsonNesting = 256;  // tinygltf converts JSON to its Value type recursively

struct LoadOptions {
    std::optional<int> sceneIndex;   // --scene-index; default: the file's default scene, else scene 0
    std::optional<int> cameraIndex;  // --camera-index; default: the first camera placed in the scene
    std::optional<glm::vec3> lookFrom;
    std::optional<glm::vec3> lookAt;
    std::optional<glm::vec3> up;
    std::optional<float> fovDegrees;
    std::optional<glm::vec3> envColor;            // --env R,G,B (scales envMap when both are given)
    std::optional<std::filesystem::path> envMap;  // --env FILE.exr, read by the renderer
    bool envNone = false;  // --env none: a black environment whatever the scene's lights (wins over the two)
    float aspect = 1.0f;                          // image width / height, for the default framing
    uint64_t maxTriangles = kDefaultMaxTriangles;
    uint64_t maxFileBytes = kDefaultMaxFileBytes;  // all one load reads: the file, its buffers, its images
    uint64_t maxTextureBytes = kDefaultMaxTextureBytes;
};

// Dispatches on the extension (.gltf or .glb, any case); throws SceneError for anything else.
Scene loadScene(const std::filesystem::path& file, const LoadOptions& options = {});

// The same from bytes in memory (the fuzzer's entry point). `binary` selects GLB. URIs of external
// files resolve against `baseDir`; `name` is what messages call the file.
Scene loadSceneFromMemory(std::span<const uint8_t> bytes, bool binary, const std::filesystem::path& name,
                          const std::filesystem::path& baseDir, const LoadOptions& options = {});

// Extensions a file may list in extensionsRequired.
const std::vector<std::string>& supportedRequiredExtensions();

}  // namespace rt::scene
