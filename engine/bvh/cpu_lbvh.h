#pragma once
// CPU reference for the GPU LBVH build (issue 5): triangle boxes and centre points, the scene box, the
// seed's Morton codes and the binary radix tree over the sorted codes, written independently of both GPU
// builders (top-down, splitting each range at its lowest split level, as the seed's recursive formulation
// describes). Its floating-point steps follow the shaders operation by operation, so for the same input
// the GPU tree must match it bit for bit. No Vulkan here.
#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "engine/bvh/build_options.h"
#include "engine/bvh/bvh_host.h"

namespace rt {

std::vector<Aabb> triangleBoxes(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles);
std::vector<glm::vec3> triangleCentroids(std::span<const glm::vec3> positions,
                                         std::span<const glm::uvec3> triangles, CentroidKind kind);
Aabb unionOf(std::span<const Aabb> boxes);

// The lattice cell of c on the 2^k grid over `bounds` scaled to the unit cube, k = mortonBits / 3, or with
// MortonLattice::Cube over the cube of the box's longest extent from bounds.lo
// (shaders/lib/morton.glsl: mortonLattice).
glm::uvec3 mortonLattice(const glm::vec3& c, const Aabb& bounds, uint32_t mortonBits,
                         MortonLattice lattice = MortonLattice::Box);
// m(p) = b_z,k b_y,k b_x,k ... b_z,1 b_y,1 b_x,1: bit 3j + 2 is z's bit j, 3j + 1 y's, 3j x's. Written as
// a loop over bits here (the shader uses magic-number spreading), so the two are independent.
uint64_t mortonEncode(const glm::uvec3& q, uint32_t mortonBits);
uint64_t mortonCode(const glm::vec3& c, const Aabb& bounds, uint32_t mortonBits,
                    MortonLattice lattice = MortonLattice::Box);
// The seed's split level of adjacent keys: the first differing bit from the left, counted from 1 (1..3k),
// or 3k + 1 + the first differing bit of the 32-bit indices i and i + 1 when the codes are equal.
uint32_t mortonPairLevel(uint64_t code, uint64_t nextCode, uint32_t i, uint32_t mortonBits);

struct SortedCodes {
    std::vector<uint64_t> codes;    // ascending
    std::vector<uint32_t> primIds;  // triangle of each code; equal codes keep ascending ids (stable)
};
SortedCodes sortMortonCodes(std::span<const uint64_t> codes);

// The binary radix tree over sorted codes in the traversal layout, with the node numbering of
// bvh_node.h (split positions, the root swapped with 0) and parents.
BvhHost buildRadixTreeCpu(const SortedCodes& sorted, std::span<const Aabb> primBoxes, uint32_t mortonBits);

// The whole reference pipeline: boxes, centre points, scene box, codes, stable sort, radix tree and, for
// maxLeafSize > 1, collapseLeaves.
struct CpuLbvh {
    std::vector<Aabb> primBoxes;
    std::vector<glm::vec3> centroids;
    Aabb sceneBox;
    SortedCodes sorted;
    BvhHost bvh;
};
CpuLbvh buildLbvhCpu(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles,
                     const BuildOptions& options);

}  // namespace rt
