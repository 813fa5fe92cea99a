#pragma once

// glTF meshes to object-space MeshData, one per triangle primitive: attributes read through the checked
// accessors (COLOR_0 and TEXCOORD_1 included), morph targets applied at their weights, strips and fans
// triangulated, bad triangles dropped, normals and (where a normal map needs them) tangents completed.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/scene/diagnostics.h"
#include "engine/scene/mesh_ops.h"

namespace tinygltf {
class Model;
}

namespace rt::scene::detail {

struct PrimitiveGeometry {
    // texcoords always filled (zeros when the file has none); colors and texcoords1 empty when the file
    // has none, except that texcoords1 is a copy of texcoords when the material reads a TEXCOORD_1 the
    // primitive lacks.
    MeshData mesh;
    uint32_t material = 0;  // index into Scene::materials
};

struct MeshGeometry {
    std::vector<PrimitiveGeometry> primitives;
    uint64_t triangleCount = 0;
    uint64_t vertexCount = 0;
    uint64_t sourceTriangleCount = 0;  // before dropping: what the file describes
    uint64_t droppedNonFinite = 0;
    uint64_t droppedDegenerate = 0;
};

struct MaterialUse {
    uint32_t defaultMaterial = 0;     // the appended glTF default material
    std::vector<bool> needsTangents;  // per file material: it has a normal texture
    // Per file material: the texture slots that read TEXCOORD_1 ("baseColorTexture, emissiveTexture"),
    // empty when all read TEXCOORD_0. Named in the warning for a primitive that has no TEXCOORD_1.
    std::vector<std::string> texcoord1Slots;
};

// `weights` are the morph weights in force (the node's, else the mesh's); missing entries count as 0.
MeshGeometry decodeMesh(const tinygltf::Model& model, int meshIndex, const std::vector<double>& weights,
                        const MaterialUse& materials, Diagnostics& diag);

}  // namespace rt::scene::detail
