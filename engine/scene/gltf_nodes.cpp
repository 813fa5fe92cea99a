#include "engine/scene/gltf_nodes.h"

#include <tiny_gltf.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>

#include "engine/scene/scene_validation.h"

namespace rt::scene::detail {
namespace {

bool allFinite(const std::vector<double>& values) {
    for (double v : values) {
        if (!std::isfinite(v)) return false;
    }
    return true;
}

void requireSize(const std::vector<double>& values, size_t expected, const char* name, const Loc& loc) {
    if (!values.empty() && values.size() != expected) {
        loc.fail(std::string(name) + " has " + std::to_string(values.size()) + " numbers, expected " +
                 std::to_string(expected));
    }
    if (!allFinite(values)) loc.fail(std::string(name) + " is NaN or infinite");
}

bool fitsFloat(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!(std::abs(m[c][r]) <= std::numeric_limits<float>::max())) return false;
        }
    }
    return true;
}

// Keeps an optional per-vertex array parallel to the positions: `values` when the primitive has them,
// else `fill`; an array no primitive has needed yet stays empty.
template <typename T>
void appendOptional(std::vector<T>& out, const std::vector<T>& values, size_t verticesAfter, T fill) {
    if (values.empty() && out.empty()) return;
    out.resize(verticesAfter - values.size(), fill);
    out.insert(out.end(), values.begin(), values.end());
}

glm::mat3 cofactor(const glm::mat3& m) {
    // Columns of det(M) * M^-T: normals transform by it without dividing by a tiny determinant.
    return glm::mat3(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
}

}  // namespace

glm::dmat4 localTransform(const tinygltf::Node& node, const Loc& loc) {
    if (!node.matrix.empty()) {
        requireSize(node.matrix, 16, "matrix", loc);
        return glm::make_mat4(node.matrix.data());  // both column-major
    }
    requireSize(node.translation, 3, "translation", loc);
    requireSize(node.rotation, 4, "rotation", loc);
    requireSize(node.scale, 3, "scale", loc);
    glm::dmat4 m(1.0);
    if (!node.translation.empty()) m = glm::translate(m, glm::make_vec3(node.translation.data()));
    if (!node.rotation.empty()) {
        const std::vector<double>& r = node.rotation;
        glm::dquat q(r[3], r[0], r[1], r[2]);  // glTF stores x, y, z, w
        double len = glm::length(q);
        if (!(len > 1e-12)) loc.fail("rotation quaternion has zero length");
        m *= glm::mat4_cast(q / len);
    }
    if (!node.scale.empty()) m = glm::scale(m, glm::make_vec3(node.scale.data()));
    return m;
}

SceneNodes collectSceneNodes(const tinygltf::Model& model, const std::vector<int>& roots,
                             const Loc& sceneLoc) {
    std::vector<std::vector<int>> children(model.nodes.size());
    for (size_t i = 0; i < model.nodes.size(); ++i) children[i] = model.nodes[i].children;
    NodeForest forest = checkNodeForest(children, roots);
    if (!forest.error.empty()) sceneLoc.fail(forest.error);
    SceneNodes nodes;
    nodes.order = std::move(forest.order);
    nodes.worldFromNode.assign(model.nodes.size(), glm::dmat4(1.0));
    for (int n : nodes.order) {
        const size_t i = static_cast<size_t>(n);
        glm::dmat4 local = localTransform(model.nodes[i], Loc().with("node", n));
        const int parent = forest.parent[i];
        nodes.worldFromNode[i] =
            parent < 0 ? local : nodes.worldFromNode[static_cast<size_t>(parent)] * local;
        if (!fitsFloat(nodes.worldFromNode[i]))
            Loc().with("node", n).fail("world transform is not finite in single precision");
    }
    return nodes;
}

bool appendInstance(Scene& scene, const MeshGeometry& geometry, const glm::dmat4& worldFromObject,
                    bool withTangents) {
    bool finite = true;
    const glm::mat4 m(worldFromObject);
    const glm::mat3 linear(m);
    const float det = static_cast<float>(glm::determinant(glm::dmat3(worldFromObject)));
    const glm::mat3 normalMatrix = cofactor(linear) * (det < 0.0f ? -1.0f : 1.0f);
    const bool mirrored = det < 0.0f;
    for (const PrimitiveGeometry& prim : geometry.primitives) {
        const MeshData& mesh = prim.mesh;
        const uint32_t base = static_cast<uint32_t>(scene.positions.size());
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            const glm::vec3 p(m * glm::vec4(mesh.positions[v], 1.0f));
            finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
            scene.positions.push_back(p);
            glm::vec3 n = normalMatrix * mesh.normals[v];
            float len2 = glm::dot(n, n);
            scene.normals.push_back(len2 > 0.0f && std::isfinite(len2) ? n / std::sqrt(len2)
                                                                       : glm::vec3(0, 0, 1));
            scene.texcoords.push_back(mesh.texcoords[v]);
        }
        appendOptional(scene.colors, mesh.colors, scene.positions.size(), glm::vec4(1.0f));
        appendOptional(scene.texcoords1, mesh.texcoords1, scene.positions.size(), glm::vec2(0.0f));
        if (withTangents) {
            for (size_t v = 0; v < mesh.positions.size(); ++v) {
                glm::vec4 t = mesh.tangents.empty() ? glm::vec4(anyPerpendicular(mesh.normals[v]), 1.0f)
                                                    : mesh.tangents[v];
                glm::vec3 world = linear * glm::vec3(t);
                float len2 = glm::dot(world, world);
                world = len2 > 0.0f && std::isfinite(len2) ? world / std::sqrt(len2)
                                                           : anyPerpendicular(scene.normals[base + v]);
                scene.tangents.push_back(glm::vec4(world, mirrored ? -t.w : t.w));
            }
        }
        for (const glm::uvec3& t : mesh.triangles) {
            scene.triangles.push_back(mirrored ? glm::uvec3(base + t.x, base + t.z, base + t.y) : t + base);
            scene.triangleMaterials.push_back(prim.material);
        }
    }
    return finite;
}

}  // namespace rt::scene::detail
