#include "engine/bvh/cpu_lbvh.h"

#include <algorithm>
#include <bit>
#include <numeric>
#include <stdexcept>

namespace rt {

std::vector<Aabb> triangleBoxes(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles) {
    std::vector<Aabb> boxes(triangles.size());
    for (size_t i = 0; i < triangles.size(); ++i) {
        const glm::vec3& a = positions[triangles[i].x];
        const glm::vec3& b = positions[triangles[i].y];
        const glm::vec3& c = positions[triangles[i].z];
        boxes[i].lo = glm::min(glm::min(a, b), c);
        boxes[i].hi = glm::max(glm::max(a, b), c);
    }
    return boxes;
}

std::vector<glm::vec3> triangleCentroids(std::span<const glm::vec3> positions,
                                         std::span<const glm::uvec3> triangles, CentroidKind kind) {
    std::vector<glm::vec3> centres(triangles.size());
    for (size_t i = 0; i < triangles.size(); ++i) {
        const glm::vec3& a = positions[triangles[i].x];
        const glm::vec3& b = positions[triangles[i].y];
        const glm::vec3& c = positions[triangles[i].z];
        if (kind == CentroidKind::BBox) {
            centres[i] = (glm::min(glm::min(a, b), c) + glm::max(glm::max(a, b), c)) * 0.5f;
        } else {
            centres[i] = (a + b + c) / 3.0f;
        }
    }
    return centres;
}

Aabb unionOf(std::span<const Aabb> boxes) {
    Aabb box;
    for (const Aabb& b : boxes) box.grow(b);
    return box;
}

glm::uvec3 mortonLattice(const glm::vec3& c, const Aabb& bounds, uint32_t mortonBits, MortonLattice lattice) {
    const float cells = static_cast<float>(1u << (mortonBits / 3));
    const glm::vec3 extents = bounds.hi - bounds.lo;
    const float longest = std::max(std::max(extents.x, extents.y), extents.z);
    glm::uvec3 q;
    for (int a = 0; a < 3; ++a) {
        float extent = lattice == MortonLattice::Cube ? longest : extents[a];
        float t = extent > 0.0f ? (c[a] - bounds.lo[a]) / extent : 0.0f;
        float s = t * cells;
        q[a] = static_cast<uint32_t>(std::clamp(s, 0.0f, cells - 1.0f));
    }
    return q;
}

uint64_t mortonEncode(const glm::uvec3& q, uint32_t mortonBits) {
    uint64_t code = 0;
    for (uint32_t bit = 0; bit < mortonBits / 3; ++bit) {
        code |= static_cast<uint64_t>((q.x >> bit) & 1u) << (3 * bit);
        code |= static_cast<uint64_t>((q.y >> bit) & 1u) << (3 * bit + 1);
        code |= static_cast<uint64_t>((q.z >> bit) & 1u) << (3 * bit + 2);
    }
    return code;
}

uint64_t mortonCode(const glm::vec3& c, const Aabb& bounds, uint32_t mortonBits, MortonLattice lattice) {
    return mortonEncode(mortonLattice(c, bounds, mortonBits, lattice), mortonBits);
}

uint32_t mortonPairLevel(uint64_t code, uint64_t nextCode, uint32_t i, uint32_t mortonBits) {
    uint64_t x = code ^ nextCode;
    if (x != 0) return static_cast<uint32_t>(std::countl_zero(x)) - (64 - mortonBits) + 1;
    return mortonBits + 1 + static_cast<uint32_t>(std::countl_zero(i ^ (i + 1)));
}

SortedCodes sortMortonCodes(std::span<const uint64_t> codes) {
    SortedCodes sorted;
    sorted.primIds.resize(codes.size());
    std::iota(sorted.primIds.begin(), sorted.primIds.end(), 0u);
    std::stable_sort(sorted.primIds.begin(), sorted.primIds.end(),
                     [&](uint32_t a, uint32_t b) { return codes[a] < codes[b]; });
    sorted.codes.resize(codes.size());
    for (size_t i = 0; i < codes.size(); ++i) sorted.codes[i] = codes[sorted.primIds[i]];
    return sorted;
}

namespace {

// Top-down construction: the node over [first, last] splits at the pair with the lowest level, which is
// unique (a binary radix tree splits each node at exactly one bit), into [first, split] and [split + 1,
// last].
class RadixTreeBuilder {
public:
    RadixTreeBuilder(const SortedCodes& sorted, std::span<const Aabb> primBoxes, uint32_t mortonBits)
        : sorted_(sorted), boxes_(primBoxes), bits_(mortonBits) {
        size_t n = sorted.codes.size();
        levels_.resize(n - 1);
        for (uint32_t i = 0; i + 1 < n; ++i)
            levels_[i] = mortonPairLevel(sorted.codes[i], sorted.codes[i + 1], i, bits_);
    }

    BvhHost build() {
        size_t n = sorted_.codes.size();
        bvh_.nodes.resize(n - 1);
        bvh_.parents.assign(n - 1, gpu::kBvhInvalidIndex);
        bvh_.primIndices = sorted_.primIds;
        rootSplit_ = splitOf(0, static_cast<uint32_t>(n - 1));
        build(0, static_cast<uint32_t>(n - 1), gpu::kBvhInvalidIndex);
        return std::move(bvh_);
    }

private:
    uint32_t splitOf(uint32_t first, uint32_t last) const {
        uint32_t best = first;
        for (uint32_t j = first + 1; j < last; ++j)
            if (levels_[j] < levels_[best]) best = j;
        return best;
    }
    uint32_t canonical(uint32_t split) const {
        return split == rootSplit_ ? 0u : (split == 0u ? rootSplit_ : split);
    }

    // parent: the parent's id | kBvhParentRightBit for a right child (bvh_node.h's parents encoding).
    BvhChild build(uint32_t first, uint32_t last, uint32_t parent) {
        if (first == last) return BvhChild{boxes_[sorted_.primIds[first]], first, 1};
        uint32_t split = splitOf(first, last);
        uint32_t id = canonical(split);
        bvh_.parents[id] = parent;
        BvhChild left = build(first, split, id);
        BvhChild right = build(split + 1, last, id | gpu::kBvhParentRightBit);
        setBvhChild(bvh_.nodes[id], 0, left);
        setBvhChild(bvh_.nodes[id], 1, right);
        BvhChild self{left.box, id, 0};
        self.box.grow(right.box);
        return self;
    }

    const SortedCodes& sorted_;
    std::span<const Aabb> boxes_;
    uint32_t bits_;
    std::vector<uint32_t> levels_;
    uint32_t rootSplit_ = 0;
    BvhHost bvh_;
};

}  // namespace

BvhHost buildRadixTreeCpu(const SortedCodes& sorted, std::span<const Aabb> primBoxes, uint32_t mortonBits) {
    if (sorted.codes.size() != primBoxes.size())
        throw std::invalid_argument("one code per triangle box expected");
    if (sorted.codes.size() < 2) {
        BvhHost bvh = makeTrivialBvh(primBoxes);
        return bvh;
    }
    return RadixTreeBuilder(sorted, primBoxes, mortonBits).build();
}

CpuLbvh buildLbvhCpu(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles,
                     const BuildOptions& options) {
    CpuLbvh out;
    out.primBoxes = triangleBoxes(positions, triangles);
    out.centroids = triangleCentroids(positions, triangles, options.centroid);
    out.sceneBox = unionOf(out.primBoxes);
    std::vector<uint64_t> codes(triangles.size());
    for (size_t i = 0; i < codes.size(); ++i)
        codes[i] = mortonCode(out.centroids[i], out.sceneBox, options.mortonBits, options.lattice);
    out.sorted = sortMortonCodes(codes);
    out.bvh =
        collapseLeaves(buildRadixTreeCpu(out.sorted, out.primBoxes, options.mortonBits), options.maxLeafSize);
    return out;
}

}  // namespace rt
