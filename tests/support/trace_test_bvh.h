#pragma once
// Test-only trees and geometry for the traversal tests (tests/gpu/test_trace*.cpp): a median-split BVH
// builder writing the layout of shaders/shared/bvh_node.h (so traversal is testable without the BVH
// builders of engine/bvh), a deliberately deep tree, and procedural meshes and rays.
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "engine/trace/cpu_trace.h"
#include "shaders/shared/bvh_node.h"
#include "shaders/shared/ray.h"

namespace rt::test {

struct TestMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;
    trace::TriangleMesh view() const { return {positions, triangles}; }
};

struct TestBvh {
    std::vector<gpu::BvhNode> nodes;
    std::vector<uint32_t> primIndices;
    uint32_t depth = 0;  // inner nodes on the longest root-to-leaf path
};

// Object-median split on the longest axis of the centroid box, leaves of at most maxLeafSize triangles.
// An empty mesh gives an empty tree; a single triangle gives a root with one leaf and one empty child.
TestBvh buildMedianBvh(const TestMesh& mesh, uint32_t maxLeafSize = 4);

// `layers` unit quads (2 triangles each) stacked along z at z = 1 .. layers, and a tree that nests
// them as deeply as possible: node k holds quad k in an inner child of two leaves and quads k+1.. in its
// other child. A ray travelling along -z from above the stack visits the deep side first and pushes
// every quad's node: the stack needs layers - 2 entries (the tree is layers deep).
void makeDeepStack(uint32_t layers, TestMesh& mesh, TestBvh& bvh);

// A closed UV sphere with shared vertices (every edge belongs to exactly two triangles, poles included).
TestMesh makeSphere(glm::vec3 center, float radius, uint32_t rings, uint32_t segments);
// `count` random triangles in the unit cube, each with edges of up to `size`.
TestMesh makeRandomTriangles(uint32_t count, float size, uint32_t seed);
// Appends `other` to `mesh`.
void appendMesh(TestMesh& mesh, const TestMesh& other);

// Random rays: origins uniform in [lo, hi], directions uniform on the sphere, tMin = 0, tMax = +inf.
std::vector<gpu::Ray> makeRandomRays(uint32_t count, glm::vec3 lo, glm::vec3 hi, uint32_t seed);

// Names of the shared scenes (../shared/scenes/*/*.gltf|glb), for parameterised tests.
std::vector<std::string> sharedScenePaths();

}  // namespace rt::test
