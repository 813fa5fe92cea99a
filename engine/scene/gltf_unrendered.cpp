#include "engine/scene/gltf_unrendered.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cstdio>
#include <set>

namespace rt::scene::detail {
namespace {

// Lists that can be long (weights, variant names) show this many entries and then "...".
constexpr size_t kListedEntries = 8;

std::string weightList(const std::vector<double>& weights) {
    std::string text = "(";
    for (size_t i = 0; i < weights.size() && i < kListedEntries; ++i) {
        char number[32];
        std::snprintf(number, sizeof number, "%g", weights[i]);
        text += (i > 0 ? ", " : "") + std::string(number);
    }
    return text + (weights.size() > kListedEntries ? ", ...)" : ")");
}

bool hasMorphTargets(const tinygltf::Mesh& mesh) {
    for (const tinygltf::Primitive& prim : mesh.primitives) {
        if (!prim.targets.empty()) return true;
    }
    return false;
}

const tinygltf::Mesh* placedMesh(const tinygltf::Model& model, const tinygltf::Node& node) {
    if (node.mesh < 0 || static_cast<size_t>(node.mesh) >= model.meshes.size()) return nullptr;
    return &model.meshes[static_cast<size_t>(node.mesh)];
}

// The loader applies morph targets at the node's weights, else the mesh's (glTF's rule for a static
// pose); what animations would set is never seen.
void warnMorphTargets(const tinygltf::Model& model, const SceneNodes& nodes, Diagnostics& diag) {
    std::set<int> meshesAtDefaultWeights;
    for (int n : nodes.order) {
        const tinygltf::Node& node = model.nodes[static_cast<size_t>(n)];
        const tinygltf::Mesh* mesh = placedMesh(model, node);
        if (mesh == nullptr || !hasMorphTargets(*mesh)) continue;
        if (!node.weights.empty()) {
            diag.warn(Loc().with("node", n).with("mesh", node.mesh),
                      "morph targets are shown at the node's weights " + weightList(node.weights) +
                          "; animated weights are not applied");
        } else if (meshesAtDefaultWeights.insert(node.mesh).second) {
            diag.warn(Loc().with("mesh", node.mesh),
                      mesh->weights.empty()
                          ? std::string("morph targets are shown at weight 0 (the mesh gives no default "
                                        "weights), so the base shape; animated weights are not applied")
                          : "morph targets are shown at the mesh's default weights " +
                                weightList(mesh->weights) + "; animated weights are not applied");
        }
    }
}

void warnSkins(const tinygltf::Model& model, const SceneNodes& nodes, Diagnostics& diag) {
    for (int n : nodes.order) {
        const tinygltf::Node& node = model.nodes[static_cast<size_t>(n)];
        if (node.skin < 0 || placedMesh(model, node) == nullptr) continue;
        diag.warn(Loc().with("node", n).with("skin", node.skin),
                  "the skin is not evaluated: mesh " + std::to_string(node.mesh) +
                      " is shown in its bind pose, placed by the node's transform");
    }
}

void warnAnimations(const tinygltf::Model& model, Diagnostics& diag) {
    const size_t count = model.animations.size();
    for (size_t a = 0; a < count && a < kListedEntries; ++a) {
        const std::string& name = model.animations[a].name;
        diag.warn(Loc().with("animation", static_cast<int64_t>(a)),
                  (name.empty() ? std::string() : "\"" + name + "\" ") +
                      "is not played; nodes keep their static transforms");
    }
    if (count > kListedEntries) {
        diag.warn(Loc(),
                  std::to_string(count - kListedEntries) + " more animations are not played (not listed)");
    }
}

std::string cameraInUse(const Camera& camera) {
    if (camera.fromFile) {
        return "glTF camera " + std::to_string(camera.gltfCamera) + " (node " +
               std::to_string(camera.gltfNode) + ")";
    }
    return camera.framedInside ? "the default camera inside the scene"
                               : "the default camera framing the bounds";
}

void warnOrthographicCameras(const tinygltf::Model& model, const SceneNodes& nodes, const Camera& camera,
                             Diagnostics& diag) {
    for (int n : nodes.order) {
        const int index = model.nodes[static_cast<size_t>(n)].camera;
        if (index < 0 || static_cast<size_t>(index) >= model.cameras.size()) continue;
        if (model.cameras[static_cast<size_t>(index)].type != "orthographic") continue;
        diag.warn(Loc().with("node", n).with("camera", index),
                  "type \"orthographic\" is not supported; " + cameraInUse(camera) + " is used instead");
    }
}

void warnVariants(const tinygltf::Model& model, Diagnostics& diag) {
    auto it = model.extensions.find("KHR_materials_variants");
    const bool used = std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(),
                                "KHR_materials_variants") != model.extensionsUsed.end();
    if (it == model.extensions.end() && !used) return;
    std::string names;
    size_t count = 0;
    if (it != model.extensions.end() && it->second.IsObject() && it->second.Get("variants").IsArray()) {
        const tinygltf::Value& variants = it->second.Get("variants");
        count = variants.ArrayLen();
        for (size_t v = 0; v < count && v < kListedEntries; ++v) {
            const tinygltf::Value& variant = variants.Get(static_cast<int>(v));
            const bool named = variant.IsObject() && variant.Get("name").IsString();
            names += (v > 0 ? ", " : "") +
                     (named ? "\"" + variant.Get("name").Get<std::string>() + "\"" : std::string("unnamed"));
        }
        if (count > kListedEntries) names += ", ...";
    }
    diag.warn(Loc("KHR_materials_variants"),
              std::to_string(count) + " material variants" + (names.empty() ? "" : " (" + names + ")") +
                  " cannot be chosen; every primitive shows its default material");
}

}  // namespace

void warnUnrendered(const tinygltf::Model& model, const SceneNodes& nodes, const Camera& camera,
                    Diagnostics& diag) {
    warnSkins(model, nodes, diag);
    warnMorphTargets(model, nodes, diag);
    warnAnimations(model, diag);
    warnOrthographicCameras(model, nodes, camera, diag);
    warnVariants(model, diag);
}

}  // namespace rt::scene::detail
