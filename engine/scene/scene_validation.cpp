#include "engine/scene/scene_validation.h"

#include <cmath>

namespace rt::scene {
namespace {

constexpr int kUnreached = -2;
constexpr int kRoot = -1;

std::string node(int index) {
    return "node " + std::to_string(index);
}

std::string reachedTwice(int index, int firstParent, int secondParent) {
    if (firstParent == secondParent && firstParent != kRoot) {
        return node(index) + " is listed twice among the children of " + node(firstParent);
    }
    auto as = [](int parent) {
        return parent == kRoot ? std::string("a root of the scene") : "a child of " + node(parent);
    };
    return node(index) + " is listed twice: " + as(firstParent) + " and " + as(secondParent);
}

// Visits one root's subtree; returns an error sentence or "".
std::string visitTree(const std::vector<std::vector<int>>& children, int root, std::vector<char>& onPath,
                      NodeForest& forest) {
    struct Frame {
        int node;
        size_t next;
    };
    std::vector<Frame> stack{{root, 0}};
    forest.parent[static_cast<size_t>(root)] = kRoot;
    forest.order.push_back(root);
    onPath[static_cast<size_t>(root)] = 1;
    const int count = static_cast<int>(children.size());
    while (!stack.empty()) {
        Frame& top = stack.back();
        const std::vector<int>& kids = children[static_cast<size_t>(top.node)];
        if (top.next == kids.size()) {
            onPath[static_cast<size_t>(top.node)] = 0;
            stack.pop_back();
            continue;
        }
        const int child = kids[top.next++];
        if (child < 0 || child >= count) {
            return node(top.node) + ": child " + std::to_string(child) + " does not exist (the file has " +
                   std::to_string(count) + " nodes)";
        }
        if (onPath[static_cast<size_t>(child)]) {
            return node(top.node) + ": child " + std::to_string(child) +
                   " is also its ancestor (cycle in the node graph)";
        }
        if (forest.parent[static_cast<size_t>(child)] != kUnreached) {
            return reachedTwice(child, forest.parent[static_cast<size_t>(child)], top.node);
        }
        forest.parent[static_cast<size_t>(child)] = top.node;
        forest.order.push_back(child);
        onPath[static_cast<size_t>(child)] = 1;
        stack.push_back({child, 0});
    }
    return "";
}

// A broken invariant tends to break everywhere at once; the first few cases are enough to debug it.
void report(std::vector<std::string>& problems, size_t& perKind, const std::string& what) {
    if (perKind++ < 3) problems.push_back(what);
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void checkArrays(const Scene& s, std::vector<std::string>& problems) {
    const size_t v = s.positions.size();
    const auto optional = [v](size_t size) { return size == 0 || size == v; };
    if (s.normals.size() != v || s.texcoords.size() != v || !optional(s.tangents.size()) ||
        !optional(s.colors.size()) || !optional(s.texcoords1.size())) {
        problems.push_back("per-vertex arrays differ in length");
    }
    if (s.triangleMaterials.size() != s.triangles.size())
        problems.push_back("triangleMaterials length differs");
    if (s.materials.empty()) problems.push_back("no materials");
}

void checkTriangles(const Scene& s, std::vector<std::string>& problems) {
    size_t bad = 0;
    const size_t v = s.positions.size();
    for (size_t t = 0; t < s.triangles.size(); ++t) {
        const glm::uvec3& tri = s.triangles[t];
        if (tri.x >= v || tri.y >= v || tri.z >= v)
            report(problems, bad, "triangle " + std::to_string(t) + " indexes past the vertices");
        if (t < s.triangleMaterials.size() && s.triangleMaterials[t] >= s.materials.size()) {
            report(problems, bad, "triangle " + std::to_string(t) + " has no valid material");
        }
    }
}

void checkVertices(const Scene& s, std::vector<std::string>& problems) {
    size_t bad = 0;
    for (size_t i = 0; i < s.positions.size(); ++i) {
        const glm::vec3& p = s.positions[i];
        if (!finite(p)) {
            report(problems, bad, "vertex " + std::to_string(i) + " is not finite");
        } else if (glm::any(glm::lessThan(p, s.boundsMin)) || glm::any(glm::greaterThan(p, s.boundsMax))) {
            report(problems, bad, "vertex " + std::to_string(i) + " lies outside the bounds");
        }
    }
}

void checkMaterials(const Scene& s, std::vector<std::string>& problems) {
    const int32_t textures = static_cast<int32_t>(s.textures.size());
    for (size_t m = 0; m < s.materials.size(); ++m) {
        const Material& mat = s.materials[m];
        for (int32_t t : {mat.baseColorTexture, mat.metallicRoughnessTexture, mat.emissiveTexture,
                          mat.normalTexture, mat.specularTexture, mat.specularColorTexture,
                          mat.transmissionTexture}) {
            if (t != kNoTexture && (t < 0 || t >= textures)) {
                problems.push_back("material " + std::to_string(m) + " names texture " + std::to_string(t));
            }
        }
    }
    for (size_t t = 0; t < s.textures.size(); ++t) {
        const Texture& tex = s.textures[t];
        if (tex.width == 0 || tex.height == 0 || tex.rgba8.size() != size_t{tex.width} * tex.height * 4) {
            problems.push_back("texture " + std::to_string(t) + " has " + std::to_string(tex.rgba8.size()) +
                               " bytes for " + std::to_string(tex.width) + "x" + std::to_string(tex.height));
        }
    }
    if (!s.tangents.empty() || s.materials.empty()) return;
    for (size_t m = 0; m < s.materials.size(); ++m) {
        if (s.materials[m].normalTexture != kNoTexture) {
            problems.push_back("material " + std::to_string(m) +
                               " has a normal texture but there are no tangents");
            return;
        }
    }
}

// The GPU's light table trusts these: a triangle that exists, emits, has power and appears once.
void checkEmitters(const Scene& s, std::vector<std::string>& problems) {
    size_t bad = 0;
    for (size_t i = 0; i < s.emitters.size(); ++i) {
        const Emitter& e = s.emitters[i];
        const std::string which = "emitter " + std::to_string(i);
        if (e.triangle >= s.triangles.size()) {
            report(problems, bad, which + " names triangle " + std::to_string(e.triangle) + " of " +
                                      std::to_string(s.triangles.size()));
            continue;
        }
        if (i > 0 && e.triangle <= s.emitters[i - 1].triangle)
            report(problems, bad, which + " is out of triangle order");
        if (!(e.power > 0.0f) || !std::isfinite(e.power))
            report(problems, bad, which + " has power " + std::to_string(e.power));
        if (!isEmissive(s.materials[s.triangleMaterials[e.triangle]]))
            report(problems, bad, which + ": the material of triangle " + std::to_string(e.triangle) +
                                      " does not emit");
    }
}

}  // namespace

NodeForest checkNodeForest(const std::vector<std::vector<int>>& children, const std::vector<int>& roots) {
    NodeForest forest;
    forest.parent.assign(children.size(), kUnreached);
    std::vector<char> onPath(children.size(), 0);
    const int count = static_cast<int>(children.size());
    for (int root : roots) {
        if (root < 0 || root >= count) {
            forest.error = node(root) + " does not exist (the file has " + std::to_string(count) + " nodes)";
        } else if (forest.parent[static_cast<size_t>(root)] != kUnreached) {
            forest.error = reachedTwice(root, forest.parent[static_cast<size_t>(root)], kRoot);
        } else {
            forest.error = visitTree(children, root, onPath, forest);
        }
        if (!forest.error.empty()) return forest;
    }
    return forest;
}

std::vector<std::string> findSceneProblems(const Scene& scene) {
    std::vector<std::string> problems;
    checkArrays(scene, problems);
    if (!problems.empty()) return problems;  // the other checks index these arrays in parallel
    checkTriangles(scene, problems);
    checkVertices(scene, problems);
    checkMaterials(scene, problems);
    if (problems.empty()) checkEmitters(scene, problems);  // needs valid triangles and materials
    return problems;
}

}  // namespace rt::scene
