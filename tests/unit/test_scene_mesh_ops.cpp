// The tinygltf-free mesh operations: triangulation, dropping, compaction, normals and tangents.

#include <gtest/gtest.h>

#include <cmath>

#include "engine/scene/mesh_ops.h"

namespace rt::scene {
namespace {

TEST(MeshOps, TriangulateFollowsTheGltfWindingRules) {
    uint64_t ignored = 0;
    EXPECT_EQ(triangulate(4, {0, 1, 2, 3, 4, 5, 6}, &ignored),
              (std::vector<glm::uvec3>{{0, 1, 2}, {3, 4, 5}}));
    EXPECT_EQ(ignored, 1u);
    EXPECT_EQ(triangulate(5, {0, 1, 2, 3, 4}, &ignored),
              (std::vector<glm::uvec3>{{0, 1, 2}, {1, 3, 2}, {2, 3, 4}}));
    EXPECT_EQ(ignored, 0u);
    EXPECT_EQ(triangulate(6, {0, 1, 2, 3, 4}, &ignored),
              (std::vector<glm::uvec3>{{1, 2, 0}, {2, 3, 0}, {3, 4, 0}}));
    EXPECT_TRUE(triangulate(5, {0, 1}, &ignored).empty());
    EXPECT_EQ(ignored, 2u);
}

TEST(MeshOps, BadTrianglesAreDroppedAndCounted) {
    const float inf = INFINITY;
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {inf, 0, 0}};
    std::vector<glm::uvec3> tris = {{0, 1, 2}, {0, 1, 3}, {1, 1, 2}, {0, 4, 2}, {2, 1, 0}};
    const DropCounts counts = dropBadTriangles(p, tris);
    EXPECT_EQ(counts.nonFinite, 1u);
    EXPECT_EQ(counts.degenerate, 2u);
    EXPECT_EQ(tris, (std::vector<glm::uvec3>{{0, 1, 2}, {2, 1, 0}}));
}

TEST(MeshOps, CompactionKeepsArraysParallel) {
    MeshData m;
    m.positions = {{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.normals = {{1, 0, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    m.texcoords = {{9, 9}, {0, 0}, {1, 0}, {0, 1}};
    m.triangles = {{1, 2, 3}};
    compactVertices(m);
    EXPECT_EQ(m.positions, (std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
    EXPECT_EQ(m.texcoords, (std::vector<glm::vec2>{{0, 0}, {1, 0}, {0, 1}}));
    EXPECT_EQ(m.normals.size(), 3u);
    EXPECT_EQ(m.triangles, (std::vector<glm::uvec3>{{0, 1, 2}}));
}

TEST(MeshOps, BadNormalsAreRepairedFromTheFaces) {
    MeshData m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.normals = {{0, 0, 0}, {NAN, 0, 0}, {0, 0, 1}};
    m.triangles = {{0, 1, 2}};
    EXPECT_EQ(repairNormals(m), 2u);
    for (const glm::vec3& n : m.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
}

TEST(MeshOps, TangentsFollowTheTextureGradient) {
    MeshData m;
    m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    m.texcoords = {{0, 0}, {1, 0}, {0, 1}};
    m.triangles = {{0, 1, 2}};
    computeTangents(m);
    for (const glm::vec4& t : m.tangents) EXPECT_EQ(t, glm::vec4(1, 0, 0, 1));
    m.texcoords = {{0, 0}, {1, 0}, {0, -1}};  // v mirrored: the bitangent flips
    m.tangents.clear();
    computeTangents(m);
    for (const glm::vec4& t : m.tangents) EXPECT_EQ(t.w, -1.0f);
    m.texcoords = {{0, 0}, {0, 0}, {0, 0}};  // no gradient: any unit perpendicular
    m.tangents.clear();
    computeTangents(m);
    for (const glm::vec4& t : m.tangents) {
        EXPECT_NEAR(glm::length(glm::vec3(t)), 1.0f, 1e-6f);
        EXPECT_NEAR(t.z, 0.0f, 1e-6f);
    }
}

}  // namespace
}  // namespace rt::scene
