#include "engine/scene/gltf_geometry.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/scene/gltf_accessors.h"

namespace rt::scene::detail {
namespace {

const char* modeName(int mode) {
    switch (mode) {
        case TINYGLTF_MODE_POINTS:
            return "POINTS";
        case TINYGLTF_MODE_LINE:
            return "LINES";
        case TINYGLTF_MODE_LINE_LOOP:
            return "LINE_LOOP";
        case TINYGLTF_MODE_LINE_STRIP:
            return "LINE_STRIP";
        default:
            return "?";
    }
}

int findAttribute(const std::map<std::string, int>& attributes, const char* name) {
    auto it = attributes.find(name);
    return it == attributes.end() ? -1 : it->second;
}

// Every attribute of a primitive must have one element per vertex.
void requireCount(uint64_t got, uint64_t vertices, const char* semantic, int accessor, const Loc& loc) {
    if (got != vertices) {
        loc.with("accessor", accessor)
            .fail(std::string(semantic) + " has " + std::to_string(got) + " elements but POSITION has " +
                  std::to_string(vertices));
    }
}

template <typename Vec>
void addScaled(std::vector<Vec>& base, const std::vector<glm::vec3>& delta, float weight) {
    for (size_t i = 0; i < base.size(); ++i) {
        for (int c = 0; c < 3; ++c) base[i][c] += weight * delta[i][c];
    }
}

void applyMorphTargets(const tinygltf::Model& model, const tinygltf::Primitive& prim,
                       const std::vector<double>& weights, MeshData& mesh, const Loc& loc) {
    for (size_t t = 0; t < prim.targets.size(); ++t) {
        const float weight = t < weights.size() ? static_cast<float>(weights[t]) : 0.0f;
        if (weight == 0.0f || !std::isfinite(weight)) continue;
        Loc targetLoc = loc.with("target", static_cast<int64_t>(t));
        const auto& target = prim.targets[t];
        struct Channel {
            const char* name;
            bool present;
        };
        for (const Channel& ch : {Channel{"POSITION", true}, Channel{"NORMAL", !mesh.normals.empty()},
                                  Channel{"TANGENT", !mesh.tangents.empty()}}) {
            int accessor = findAttribute(target, ch.name);
            if (accessor < 0 || !ch.present) continue;
            std::vector<glm::vec3> delta = readVec3(model, accessor, ch.name, targetLoc);
            requireCount(delta.size(), mesh.positions.size(), ch.name, accessor, targetLoc);
            if (ch.name[0] == 'P') addScaled(mesh.positions, delta, weight);
            if (ch.name[0] == 'N') addScaled(mesh.normals, delta, weight);
            if (ch.name[0] == 'T') addScaled(mesh.tangents, delta, weight);
        }
    }
}

// COLOR_0 as linear RGBA (glTF vertex colours are linear): VEC3 or VEC4 of floats or of normalized
// unsigned bytes or shorts. Integers the file forgot to mark normalized are read as if it had (what
// exporters mean); any other encoding is ignored with a warning. Empty when ignored.
std::vector<glm::vec4> readColors(const tinygltf::Model& model, int accessor, const Loc& loc,
                                  Diagnostics& diag) {
    const AccessorView view = viewAccessor(model, accessor, loc);
    Loc accessorLoc = loc.with("accessor", accessor);
    const int type = view.componentType;
    const bool integer = type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                         type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    if ((type != TINYGLTF_COMPONENT_TYPE_FLOAT && !integer) ||
        (view.components != 3 && view.components != 4)) {
        diag.warnCapped("unusable COLOR_0", accessorLoc,
                        "COLOR_0 must be VEC3 or VEC4 of floats or normalized unsigned bytes or shorts; "
                        "ignored");
        return {};
    }
    std::vector<glm::vec4> colors;
    if (view.components == 4) {
        colors = readVec4(model, accessor, "COLOR_0", loc);
    } else {
        const std::vector<glm::vec3> rgb = readVec3(model, accessor, "COLOR_0", loc);
        colors.reserve(rgb.size());
        for (const glm::vec3& c : rgb) colors.emplace_back(c, 1.0f);
    }
    if (integer && !view.normalized) {
        diag.warnCapped("COLOR_0 not marked normalized", accessorLoc,
                        "COLOR_0 of unsigned integers is not marked normalized; read as normalized");
        const float scale = type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 1.0f / 255.0f : 1.0f / 65535.0f;
        for (glm::vec4& c : colors) {
            c = glm::vec4(glm::vec3(c) * scale, view.components == 4 ? c.a * scale : 1.0f);
        }
    }
    for (glm::vec4& c : colors) {
        for (int i = 0; i < 4; ++i) c[i] = std::isfinite(c[i]) ? std::clamp(c[i], 0.0f, 1.0f) : 1.0f;
    }
    return colors;
}

void readAttributes(const tinygltf::Model& model, const tinygltf::Primitive& prim, int positionAccessor,
                    MeshData& mesh, Diagnostics& diag, const Loc& loc) {
    mesh.positions = readVec3(model, positionAccessor, "POSITION", loc);
    const uint64_t n = mesh.positions.size();
    if (int a = findAttribute(prim.attributes, "NORMAL"); a >= 0) {
        mesh.normals = readVec3(model, a, "NORMAL", loc);
        requireCount(mesh.normals.size(), n, "NORMAL", a, loc);
    }
    if (int a = findAttribute(prim.attributes, "TEXCOORD_0"); a >= 0) {
        mesh.texcoords = readVec2(model, a, "TEXCOORD_0", loc);
        requireCount(mesh.texcoords.size(), n, "TEXCOORD_0", a, loc);
    }
    if (int a = findAttribute(prim.attributes, "TANGENT"); a >= 0) {
        mesh.tangents = readVec4(model, a, "TANGENT", loc);
        requireCount(mesh.tangents.size(), n, "TANGENT", a, loc);
    }
    if (int a = findAttribute(prim.attributes, "TEXCOORD_1"); a >= 0) {
        mesh.texcoords1 = readVec2(model, a, "TEXCOORD_1", loc);
        requireCount(mesh.texcoords1.size(), n, "TEXCOORD_1", a, loc);
    }
    if (int a = findAttribute(prim.attributes, "COLOR_0"); a >= 0) {
        mesh.colors = readColors(model, a, loc, diag);
        if (!mesh.colors.empty()) requireCount(mesh.colors.size(), n, "COLOR_0", a, loc);
    }
}

std::vector<uint32_t> readCheckedIndices(const tinygltf::Model& model, const tinygltf::Primitive& prim,
                                         uint64_t vertexCount, const Loc& loc) {
    if (prim.indices < 0) {
        std::vector<uint32_t> sequence(vertexCount);
        std::iota(sequence.begin(), sequence.end(), 0u);
        return sequence;
    }
    std::vector<uint32_t> indices = readIndices(model, prim.indices, loc);
    for (uint32_t index : indices) {
        if (index >= vertexCount) {
            loc.with("accessor", prim.indices)
                .fail("index " + std::to_string(index) + " out of range for " + std::to_string(vertexCount) +
                      " vertices");
        }
    }
    return indices;
}

uint32_t primitiveMaterial(const tinygltf::Model& model, const tinygltf::Primitive& prim,
                           const MaterialUse& materials, const Loc& loc) {
    if (prim.material < 0) return materials.defaultMaterial;
    if (static_cast<size_t>(prim.material) >= model.materials.size()) {
        loc.fail("material " + std::to_string(prim.material) + " does not exist (the file has " +
                 std::to_string(model.materials.size()) + ")");
    }
    return static_cast<uint32_t>(prim.material);
}

void sanitizeTexcoordsAndTangents(MeshData& mesh) {
    for (std::vector<glm::vec2>* set : {&mesh.texcoords, &mesh.texcoords1}) {
        for (glm::vec2& uv : *set) {
            if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = glm::vec2(0.0f);
        }
    }
    for (size_t i = 0; i < mesh.tangents.size(); ++i) {
        glm::vec3 t(mesh.tangents[i]);
        float len2 = glm::dot(t, t);
        if (!(len2 > 1e-12f) || !std::isfinite(len2)) {
            mesh.tangents[i] = glm::vec4(anyPerpendicular(mesh.normals[i]), 1.0f);
        } else {
            mesh.tangents[i] = glm::vec4(t / std::sqrt(len2), mesh.tangents[i].w < 0.0f ? -1.0f : 1.0f);
        }
    }
}

void warnDropped(const DropCounts& dropped, int positionAccessor, Diagnostics& diag, const Loc& loc) {
    Loc accessorLoc = loc.with("accessor", positionAccessor);
    if (dropped.nonFinite > 0) {
        diag.warnCapped(
            "NaN or infinite positions", accessorLoc,
            std::to_string(dropped.nonFinite) + " triangles dropped: a corner's POSITION is NaN or infinite");
    }
    if (dropped.degenerate > 0) {
        diag.warnCapped("zero-area triangles", accessorLoc,
                        std::to_string(dropped.degenerate) + " zero-area triangles dropped");
    }
}

// Finishes normals, texcoords and tangents once the triangle list is final. Compacting matters beyond
// dropped triangles: exporters often let many primitives index one shared vertex accessor, and each
// instance would otherwise copy all of it.
void completeVertices(MeshData& mesh, bool needsTangents, const std::string& texcoord1Slots,
                      Diagnostics& diag, const Loc& loc) {
    if (mesh.normals.empty()) {
        makeFlatNormals(mesh);
    } else {
        compactVertices(mesh);
        if (uint64_t fixed = repairNormals(mesh); fixed > 0) {
            diag.warnCapped(
                "bad normals", loc,
                std::to_string(fixed) + " NaN, infinite or zero NORMALs replaced by face averages");
        }
    }
    if (mesh.texcoords.empty()) mesh.texcoords.assign(mesh.positions.size(), glm::vec2(0.0f));
    if (!texcoord1Slots.empty() && mesh.texcoords1.empty()) {
        // The material reads set 1 (for this primitive only the file can be wrong): set 0 stands in.
        diag.warnCapped("no TEXCOORD_1 for their material", loc,
                        "the material's " + texcoord1Slots +
                            " reads TEXCOORD_1, which the primitive lacks; TEXCOORD_0 used");
        mesh.texcoords1 = mesh.texcoords;
    }
    sanitizeTexcoordsAndTangents(mesh);
    if (needsTangents && mesh.tangents.empty()) computeTangents(mesh);
}

bool decodePrimitive(const tinygltf::Model& model, const tinygltf::Primitive& prim,
                     const std::vector<double>& weights, const MaterialUse& materials, Diagnostics& diag,
                     MeshGeometry& counts, const Loc& loc, PrimitiveGeometry& out) {
    if (prim.mode >= TINYGLTF_MODE_POINTS && prim.mode <= TINYGLTF_MODE_LINE_STRIP) {
        diag.warn(loc, std::string("mode ") + modeName(prim.mode) + " is not rendered; primitive skipped");
        return false;
    }
    if (prim.mode < TINYGLTF_MODE_TRIANGLES || prim.mode > TINYGLTF_MODE_TRIANGLE_FAN) {
        loc.fail("mode " + std::to_string(prim.mode) + " is not a glTF primitive mode");
    }
    const int positionAccessor = findAttribute(prim.attributes, "POSITION");
    if (positionAccessor < 0) {
        diag.warn(loc, "no POSITION attribute; primitive skipped");
        return false;
    }
    out.material = primitiveMaterial(model, prim, materials, loc);
    MeshData& mesh = out.mesh;
    readAttributes(model, prim, positionAccessor, mesh, diag, loc);
    applyMorphTargets(model, prim, weights, mesh, loc);
    uint64_t ignored = 0;
    mesh.triangles =
        triangulate(prim.mode, readCheckedIndices(model, prim, mesh.positions.size(), loc), &ignored);
    if (ignored > 0) diag.warn(loc, std::to_string(ignored) + " trailing indices make no triangle; ignored");
    counts.sourceTriangleCount += mesh.triangles.size();
    DropCounts dropped = dropBadTriangles(mesh.positions, mesh.triangles);
    warnDropped(dropped, positionAccessor, diag, loc);
    counts.droppedNonFinite += dropped.nonFinite;
    counts.droppedDegenerate += dropped.degenerate;
    if (mesh.triangles.empty()) return false;
    const bool needsTangents =
        out.material < materials.needsTangents.size() && materials.needsTangents[out.material];
    const std::string noSlots;
    const std::string& texcoord1Slots = out.material < materials.texcoord1Slots.size()
                                            ? materials.texcoord1Slots[out.material]
                                            : noSlots;
    completeVertices(mesh, needsTangents, texcoord1Slots, diag, loc);
    return true;
}

}  // namespace

MeshGeometry decodeMesh(const tinygltf::Model& model, int meshIndex, const std::vector<double>& weights,
                        const MaterialUse& materials, Diagnostics& diag) {
    const tinygltf::Mesh& gltfMesh = model.meshes[static_cast<size_t>(meshIndex)];
    Loc meshLoc = Loc().with("mesh", meshIndex);
    if (!weights.empty() && gltfMesh.primitives.size() > 0 &&
        weights.size() != gltfMesh.primitives.front().targets.size()) {
        diag.warn(meshLoc, std::to_string(weights.size()) + " morph weights for " +
                               std::to_string(gltfMesh.primitives.front().targets.size()) + " targets");
    }
    MeshGeometry geometry;
    for (size_t p = 0; p < gltfMesh.primitives.size(); ++p) {
        PrimitiveGeometry prim;
        Loc loc = meshLoc.with("primitive", static_cast<int64_t>(p));
        if (!decodePrimitive(model, gltfMesh.primitives[p], weights, materials, diag, geometry, loc, prim))
            continue;
        geometry.triangleCount += prim.mesh.triangles.size();
        geometry.vertexCount += prim.mesh.positions.size();
        geometry.primitives.push_back(std::move(prim));
    }
    return geometry;
}

}  // namespace rt::scene::detail
