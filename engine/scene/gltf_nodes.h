#pragma once

// The chosen glTF scene's node hierarchy: validated as a forest, each node's local transform checked and
// composed into world space, and mesh instances appended to the Scene as world-space triangles.

#include <glm/glm.hpp>
#include <vector>

#include "engine/scene/diagnostics.h"
#include "engine/scene/gltf_geometry.h"
#include "engine/scene/scene.h"

namespace tinygltf {
class Model;
class Node;
}  // namespace tinygltf

namespace rt::scene::detail {

struct SceneNodes {
    std::vector<int> order;                 // reachable nodes, parents first
    std::vector<glm::dmat4> worldFromNode;  // per file node; identity for unreachable ones
};

// Fails on cycles, nodes listed twice, missing children, malformed or non-finite transforms.
SceneNodes collectSceneNodes(const tinygltf::Model& model, const std::vector<int>& roots,
                             const Loc& sceneLoc);

glm::dmat4 localTransform(const tinygltf::Node& node, const Loc& loc);

// Appends one placement of `geometry`. A mirroring transform (negative determinant) swaps two corners
// of every triangle so the winding stays counter-clockwise around the shading normal. `withTangents`:
// the scene carries tangents (primitives without any get one perpendicular to the normal). Colours and
// TEXCOORD_1 start as soon as one primitive has them: the vertices before it get white and (0, 0), as
// do later primitives without them. Returns false when a transformed position left the float range.
bool appendInstance(Scene& scene, const MeshGeometry& geometry, const glm::dmat4& worldFromObject,
                    bool withTangents);

}  // namespace rt::scene::detail
