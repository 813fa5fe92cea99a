// The CPU side of the BVH work (engine/bvh): the reference radix tree, the binned-SAH builder, SAH cost,
// the validator (including that it catches broken trees) and the CPU ray queries.
#include <gtest/gtest.h>

#include <bit>
#include <random>

#include "engine/bvh/cpu_lbvh.h"
#include "engine/bvh/cpu_ray.h"
#include "engine/bvh/cpu_sah_builder.h"

namespace rt {
namespace {

struct Soup {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;
};

Soup randomSoup(uint32_t count, uint32_t seed, float size = 0.05f) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::uniform_real_distribution<float> offset(-size, size);
    Soup s;
    for (uint32_t i = 0; i < count; ++i) {
        glm::vec3 c(unit(rng), unit(rng), unit(rng));
        for (int v = 0; v < 3; ++v)
            s.positions.push_back(c + glm::vec3(offset(rng), offset(rng), offset(rng)));
        s.triangles.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    }
    return s;
}

TEST(CpuBvh, RadixTreeIsValidForManySizes) {
    for (uint32_t n : {0u, 1u, 2u, 3u, 7u, 64u, 65u, 1000u}) {
        Soup s = randomSoup(n, n + 1);
        for (uint32_t bits : {30u, 63u}) {
            CpuLbvh lbvh = buildLbvhCpu(s.positions, s.triangles, BuildOptions{BuilderKind::Karras, bits});
            BvhStats stats;
            EXPECT_EQ(validateBvh(lbvh.bvh, lbvh.primBoxes, &stats), "")
                << n << " triangles, " << bits << " bits";
            EXPECT_EQ(lbvh.bvh.nodes.size(), std::max(n, 2u) - 1);
            EXPECT_EQ(stats.leaves, n);
            EXPECT_LE(stats.maxDepth, bits + 32);
            // Leaves appear in sorted (z-curve) order from left to right: primIndices is the sorted order.
            EXPECT_EQ(lbvh.bvh.primIndices, lbvh.sorted.primIds);
        }
    }
}

TEST(CpuBvh, RadixTreeSplitsDuplicateCodesByPosition) {
    SortedCodes sorted;
    std::vector<Aabb> boxes;
    for (uint32_t i = 0; i < 9; ++i) {
        sorted.codes.push_back(i < 8 ? 42 : 43);  // a run of eight equal codes
        sorted.primIds.push_back(i);
        boxes.push_back(Aabb{glm::vec3(float(i)), glm::vec3(float(i) + 1.0f)});
    }
    BvhHost bvh = buildRadixTreeCpu(sorted, boxes, 30);
    BvhStats stats;
    ASSERT_EQ(validateBvh(bvh, boxes, &stats), "");
    // The root splits between the run and the 43 (at 7); the run of 8 becomes a perfect tree of depth 3.
    BvhChild left = bvhChild(bvh.nodes[0], 0);
    BvhChild right = bvhChild(bvh.nodes[0], 1);
    EXPECT_EQ(right.count, 1u);
    EXPECT_EQ(right.index, 8u);
    EXPECT_EQ(left.count, 0u);
    EXPECT_EQ(left.index, 3u) << "the run's root splits at position 3";
    EXPECT_EQ(stats.maxDepth, 4u);
}

TEST(CpuBvh, SahCostOfAHandMadeTree) {
    // Root over two unit boxes side by side: root area 2 (1*2 + 2*1 + 1*1) = 10, leaves 6 each.
    std::vector<Aabb> boxes = {{glm::vec3(0), glm::vec3(1)}, {glm::vec3(1, 0, 0), glm::vec3(2, 1, 1)}};
    BvhHost bvh;
    bvh.nodes.resize(1);
    setBvhChild(bvh.nodes[0], 0, BvhChild{boxes[0], 0, 1});
    setBvhChild(bvh.nodes[0], 1, BvhChild{boxes[1], 1, 1});
    bvh.primIndices = {0, 1};
    EXPECT_DOUBLE_EQ(sahCost(bvh), (10.0 + 6.0 + 6.0) / 10.0);
    EXPECT_DOUBLE_EQ(sahCost(bvh, SahConstants{2.0, 0.5}), (20.0 + 3.0 + 3.0) / 10.0);
    EXPECT_EQ(validateBvh(bvh, boxes), "");
}

TEST(CpuBvh, BinnedSahIsValidAndCheaperThanTheRadixTree) {
    Soup s = randomSoup(20000, 3);
    CpuLbvh lbvh = buildLbvhCpu(s.positions, s.triangles, BuildOptions{});
    BvhHost sah = buildBinnedSahCpu(lbvh.primBoxes);
    BvhStats stats;
    ASSERT_EQ(validateBvh(sah, lbvh.primBoxes, &stats), "");
    EXPECT_EQ(stats.maxLeafSize, 1u);
    EXPECT_LT(sahCost(sah), sahCost(lbvh.bvh));
    BvhHost wide = buildBinnedSahCpu(lbvh.primBoxes, SahBuildOptions{16, 4});
    ASSERT_EQ(validateBvh(wide, lbvh.primBoxes, &stats), "");
    EXPECT_LE(stats.maxLeafSize, 4u);
    EXPECT_GT(stats.maxLeafSize, 1u);
}

TEST(CpuBvh, BinnedSahHandlesCoincidentCentres) {
    std::vector<Aabb> boxes(100, Aabb{glm::vec3(-1), glm::vec3(1)});
    BvhHost sah = buildBinnedSahCpu(boxes);
    BvhStats stats;
    ASSERT_EQ(validateBvh(sah, boxes, &stats), "");
    EXPECT_LE(stats.maxDepth, 8u) << "median splits keep the tree balanced";
}

TEST(CpuBvh, ValidatorCatchesBrokenTrees) {
    Soup s = randomSoup(50, 9);
    CpuLbvh lbvh = buildLbvhCpu(s.positions, s.triangles, BuildOptions{});
    ASSERT_EQ(validateBvh(lbvh.bvh, lbvh.primBoxes), "");
    auto broken = [&](auto&& edit) {
        BvhHost b = lbvh.bvh;
        edit(b);
        return validateBvh(b, lbvh.primBoxes);
    };
    EXPECT_NE(broken([](BvhHost& b) { b.nodes[0].leftMin.x -= 1.0f; }), "");  // box not the union
    EXPECT_NE(broken([](BvhHost& b) { std::swap(b.primIndices[0], b.primIndices[1]); }), "");  // leaf boxes
    EXPECT_NE(broken([](BvhHost& b) { b.primIndices[3] = b.primIndices[4]; }), "");  // not a permutation
    EXPECT_NE(broken([](BvhHost& b) { b.parents[5] = 7; }), "");
    EXPECT_NE(broken([](BvhHost& b) {
                  BvhChild l = bvhChild(b.nodes[0], 0);
                  setBvhChild(b.nodes[0], 1, l);  // a node reached twice, half the tree unreachable
              }),
              "");
    EXPECT_NE(broken([](BvhHost& b) { setBvhChild(b.nodes[0], 1, BvhChild{}); }), "");  // one child
}

TEST(CpuBvh, CollapseLeavesKeepsATreeOfSmallLeaves) {
    Soup s = randomSoup(5000, 4);
    CpuLbvh lbvh = buildLbvhCpu(s.positions, s.triangles, BuildOptions{});
    for (uint32_t maxLeaf : {2u, 4u, 16u}) {
        BvhHost collapsed = collapseLeaves(lbvh.bvh, maxLeaf);
        BvhStats stats;
        ASSERT_EQ(validateBvh(collapsed, lbvh.primBoxes, &stats), "") << maxLeaf;
        EXPECT_LE(stats.maxLeafSize, maxLeaf);
        EXPECT_GE(stats.maxLeafSize, 2u);
        EXPECT_LT(collapsed.nodes.size(), lbvh.bvh.nodes.size());
        EXPECT_EQ(collapsed.primIndices, lbvh.bvh.primIndices);
    }
    // Two triangles and a leaf size of 4: the root stays a node with two leaf children.
    Soup two = randomSoup(2, 5);
    CpuLbvh small = buildLbvhCpu(two.positions, two.triangles,
                                 BuildOptions{BuilderKind::Karras, 30, CentroidKind::Barycenter, 4});
    EXPECT_EQ(small.bvh.nodes.size(), 1u);
    EXPECT_EQ(validateBvh(small.bvh, small.primBoxes), "");
}

TEST(CpuBvh, ClosestHitThroughTheBvhEqualsBruteForce) {
    Soup s = randomSoup(3000, 11, 0.08f);
    CpuLbvh lbvh = buildLbvhCpu(s.positions, s.triangles, BuildOptions{});
    BvhHost sah = buildBinnedSahCpu(lbvh.primBoxes);
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> unit(-0.2f, 1.2f);
    int hits = 0;
    for (int r = 0; r < 500; ++r) {
        Ray ray;
        ray.origin = glm::vec3(unit(rng), unit(rng), unit(rng));
        ray.direction = glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)) - ray.origin);
        if (r % 10 == 0) ray.direction = glm::vec3(0, 0, 1);  // axis-parallel rays: infinite inverse
        RayHit brute = closestHitBruteForce(ray, s.positions, s.triangles);
        for (const BvhHost* bvh : {&lbvh.bvh, &sah}) {
            RayHit viaBvh = closestHitBvh(ray, *bvh, s.positions, s.triangles);
            EXPECT_EQ(viaBvh.prim, brute.prim) << "ray " << r;
            EXPECT_EQ(viaBvh.t, brute.t) << "ray " << r;
        }
        hits += brute.hit();
    }
    EXPECT_GT(hits, 100);
}

}  // namespace
}  // namespace rt
