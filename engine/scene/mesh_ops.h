#pragma once

// Triangle-mesh operations the glTF loader needs, free of tinygltf so they can be tested on their own.
// A MeshData is one primitive in object space: parallel per-vertex arrays plus a triangle list.

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace rt::scene {

struct MeshData {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;    // empty = not given
    std::vector<glm::vec2> texcoords;  // empty = not given
    std::vector<glm::vec4> tangents;   // empty = not given
    std::vector<glm::vec4> colors;      // COLOR_0 as linear RGBA; empty = not given
    std::vector<glm::vec2> texcoords1;  // TEXCOORD_1; empty = not given
    std::vector<glm::uvec3> triangles;
};

// glTF primitive modes 4 (TRIANGLES), 5 (TRIANGLE_STRIP) and 6 (TRIANGLE_FAN) to a triangle list, with the
// winding rules of the glTF specification (section 3.7.2.1). Trailing indices that make no whole
// triangle are ignored; *ignored says how many.
std::vector<glm::uvec3> triangulate(int mode, const std::vector<uint32_t>& indices, uint64_t* ignored);

struct DropCounts {
    uint64_t nonFinite = 0;   // a vertex position is NaN or infinite
    uint64_t degenerate = 0;  // two indices equal, or the corners are collinear (zero area)
};

// Removes the triangles that would break watertight intersection or give no normal. Indices must already
// be in range.
DropCounts dropBadTriangles(const std::vector<glm::vec3>& positions, std::vector<glm::uvec3>& triangles);

// Removes vertices that no triangle uses and renumbers the triangles; keeps all per-vertex arrays parallel.
void compactVertices(MeshData& mesh);

// Gives every triangle its own three vertices with the face normal, as glTF asks for when NORMAL is
// missing ("flat normals").
void makeFlatNormals(MeshData& mesh);

// Replaces NaN, infinite or zero normals by the area-weighted average of the adjacent face normals.
// Returns how many were replaced.
uint64_t repairNormals(MeshData& mesh);

// Per-vertex tangents from texture-coordinate gradients (Lengyel 2001), orthogonalised against the normal,
// w = handedness. Needs normals; without texcoords, or where the gradient is degenerate, any unit vector
// perpendicular to the normal is used. Not MikkTSpace: baked normal maps may show faint seams.
void computeTangents(MeshData& mesh);

glm::vec3 anyPerpendicular(const glm::vec3& n);

}  // namespace rt::scene
