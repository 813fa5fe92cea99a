#pragma once
// The traversal layout (shaders/shared/bvh_node.h) on the CPU: what the GPU builders' output is
// downloaded into and what the CPU reference builders (cpu_lbvh, cpu_sah_builder) and the Embree
// comparison in rendertool-bench produce, so that validation, SAH cost and the CPU ray test are written
// once. No Vulkan here.
#include <cstdint>
#include <glm/glm.hpp>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "shaders/shared/bvh_node.h"

namespace rt {

struct Aabb {
    glm::vec3 lo{std::numeric_limits<float>::infinity()};
    glm::vec3 hi{-std::numeric_limits<float>::infinity()};

    bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    void grow(const glm::vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void grow(const Aabb& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    // Surface area; 0 for an empty box.
    float area() const {
        if (empty()) return 0.0f;
        glm::vec3 e = hi - lo;
        return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
    }
    friend bool operator==(const Aabb& a, const Aabb& b) { return a.lo == b.lo && a.hi == b.hi; }
};

// One side of a BvhNode, decoded.
struct BvhChild {
    Aabb box;
    uint32_t index = gpu::kBvhInvalidIndex;  // inner node index, or first primIndices slot of a leaf
    uint32_t count = 0;                      // 0 = inner node (or empty child), >= 1 = leaf
    bool isLeaf() const { return count > 0; }
    bool isEmpty() const { return count == 0 && index == gpu::kBvhInvalidIndex; }
};

BvhChild bvhChild(const gpu::BvhNode& node, int side);  // side 0 = left, 1 = right
void setBvhChild(gpu::BvhNode& node, int side, const BvhChild& child);

struct BvhHost {
    std::vector<gpu::BvhNode> nodes;    // nodes[kBvhRootIndex] is the root; never empty
    std::vector<uint32_t> primIndices;  // leaf slot -> triangle id
    std::vector<uint32_t> parents;      // optional: parent | kBvhParentRightBit, kBvhInvalidIndex at the root

    Aabb rootBox() const;
    uint64_t sizeBytes() const { return nodes.size() * sizeof(gpu::BvhNode) + primIndices.size() * 4; }
};

// The tree of 0 triangles (one node, two empty children) and of 1 triangle (one leaf on the left).
BvhHost makeTrivialBvh(std::span<const Aabb> primBoxes);

// Turns every subtree of at most maxLeafSize triangles (except the root) into one leaf over its range of
// primIndices, which must be contiguous (true of the radix-tree builders and the CPU SAH builder, not of
// PLOC, which refuses --max-leaf-size above 1). The nodes that stay keep their
// relative order, so the root stays node 0 (what bvh/collapse does on the GPU).
BvhHost collapseLeaves(const BvhHost& bvh, uint32_t maxLeafSize);

struct SahConstants {
    double traversal = 1.0;     // C_t per inner node visited
    double intersection = 1.0;  // C_i per triangle tested
};

// SAH cost normalised by the root's area (MacDonald & Booth 1990): sum over inner nodes of C_t A(n) plus
// sum over leaves of C_i N(l) A(l), divided by A(root). The root counts as an inner node.
double sahCost(const BvhHost& bvh, const SahConstants& constants = {});

struct BvhStats {
    uint32_t innerNodes = 0;
    uint32_t leaves = 0;
    uint32_t maxDepth = 0;  // inner nodes on the longest root-to-leaf path
    uint32_t maxLeafSize = 0;
};

// Checks the invariants of issue 5 and returns "" or the first violation as one sentence: every node
// reachable exactly once from the root, two non-empty children per inner node (for 2+ triangles), every
// primIndices slot in exactly one leaf and primIndices a permutation of the triangles, every child box
// equal to the union of its children's (or of its triangles' boxes for a leaf), and parents (if present)
// consistent with the child links.
std::string validateBvh(const BvhHost& bvh, std::span<const Aabb> primBoxes, BvhStats* stats = nullptr);

}  // namespace rt
