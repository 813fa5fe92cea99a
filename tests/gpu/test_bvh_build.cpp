// The whole GPU BVH build (engine/bvh/lbvh_builder) against the CPU reference (engine/bvh/cpu_lbvh):
// boxes, centre points and scene box, Morton codes, the sorted order, both radix-tree builders node for
// node, the PLOC builder's invariants and quality, degenerate scenes, the stage scopes, and closest hits
// on random rays.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <map>
#include <memory>
#include <random>
#include <tuple>

#include "engine/bvh/cpu_lbvh.h"
#include "engine/bvh/cpu_ray.h"
#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/bvh/lbvh_builder.h"
#include "engine/bvh/ploc_hierarchy.h"
#include "engine/prims/radix_sort.h"
#include "engine/stats/stage_times.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/gpu_profiler.h"
#include "shaders/shared/bvh_build.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

struct Soup {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;
};

// count small random triangles inside [0, extent]^3. With pinCorners the first triangle spans the
// corners, so the scene box is exactly [0, extent]^3 and, for a power-of-two extent, every division in
// the Morton lattice is exact (GPU and CPU codes must then match bit for bit).
Soup randomSoup(uint32_t count, uint32_t seed, float extent = 8.0f, bool pinCorners = true) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, extent);
    std::uniform_real_distribution<float> offset(-0.02f * extent, 0.02f * extent);
    Soup s;
    for (uint32_t i = 0; i < count; ++i) {
        glm::vec3 c(unit(rng), unit(rng), unit(rng));
        for (int v = 0; v < 3; ++v)
            s.positions.push_back(
                glm::clamp(c + glm::vec3(offset(rng), offset(rng), offset(rng)), 0.0f, extent));
        s.triangles.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    }
    if (pinCorners && count > 0) {
        s.positions[0] = glm::vec3(0.0f);
        s.positions[1] = glm::vec3(extent);
        s.positions[2] = glm::vec3(0.0f, extent, 0.0f);
    }
    return s;
}

struct GpuBuild {
    BvhHost bvh;
    std::vector<Aabb> primBoxes;
    SortedCodes sorted;
    gpu::BvhBuildHeader header{};
    StageTimes times;
};

// One builder per option set, reused across scenes (its buffers grow): pipelines are built once.
std::map<std::tuple<int, uint32_t, int, uint32_t, int, bool>, std::unique_ptr<LbvhBuilder>>& builderCache() {
    static std::map<std::tuple<int, uint32_t, int, uint32_t, int, bool>, std::unique_ptr<LbvhBuilder>> cache;
    return cache;
}

// Builds with parent links unless told otherwise (withParents = false): the checks below cover them.
GpuBuild buildOnGpu(Context& ctx, const Soup& s, BuildOptions options, bool withParents = true) {
    options.parentLinks = withParents;
    GpuSceneGeometry geometry = GpuSceneGeometry::upload(ctx, s.positions, s.triangles);
    auto& slot = builderCache()[{static_cast<int>(options.builder), options.mortonBits,
                                 static_cast<int>(options.centroid), options.maxLeafSize,
                                 static_cast<int>(options.lattice), options.parentLinks}];
    if (!slot) slot = std::make_unique<LbvhBuilder>(ctx, options);
    LbvhBuilder& builder = *slot;
    GpuProfiler profiler(ctx);
    CommandRecorder rec(ctx, &profiler);
    builder.record(rec, geometry);
    GpuBuild out;
    rec.submitAndWait(&out.times);
    const uint32_t n = geometry.triangleCount;
    out.bvh = builder.download();
    // The build stores no triangle boxes or centre points (its passes recompute them from the geometry
    // texels): the CPU's boxes, from the same floats, are what the tree must bound, and the codes, compared
    // bit for bit, check the centre points.
    out.primBoxes = triangleBoxes(s.positions, s.triangles);
    std::vector<uint64_t> keys = builder.sortedKeys().download<uint64_t>(n);
    out.sorted.primIds = builder.sortedPrimIds().download<uint32_t>(n);
    if (options.mortonBits == 30) {
        // code | id << 32; the hierarchy wrote the ids out for traversal as well.
        for (uint32_t p = 0; p < n; ++p) {
            out.sorted.codes.push_back(keys[p] & 0xFFFFFFFFu);
            EXPECT_EQ(keys[p] >> 32, out.sorted.primIds[p]) << "position " << p;
        }
    } else {
        out.sorted.codes = keys;
    }
    builder.header().download(&out.header, sizeof(out.header));
    return out;
}

float fromOrderedKey(uint32_t k) {
    return std::bit_cast<float>((k & 0x80000000u) ? (k & 0x7FFFFFFFu) : ~k);
}

void expectSameNodes(const BvhHost& a, const BvhHost& b, const std::string& what) {
    ASSERT_EQ(a.nodes.size(), b.nodes.size()) << what;
    EXPECT_EQ(a.primIndices, b.primIndices) << what;
    EXPECT_EQ(a.parents, b.parents) << what;
    for (size_t i = 0; i < a.nodes.size(); ++i) {
        for (int side = 0; side < 2; ++side) {
            BvhChild ca = bvhChild(a.nodes[i], side), cb = bvhChild(b.nodes[i], side);
            ASSERT_TRUE(ca.box == cb.box && ca.index == cb.index && ca.count == cb.count)
                << what << ": node " << i << " side " << side << " differs: index " << ca.index << " vs "
                << cb.index << ", count " << ca.count << " vs " << cb.count;
        }
    }
}

class BvhBuildTest : public test::GpuTest {
protected:
    static void TearDownTestSuite() { builderCache().clear(); }
};

TEST_F(BvhBuildTest, SceneBoxCodesAndSortMatchTheCpu) {
    const Soup s = randomSoup(40000, 1);
    for (uint32_t bits : {30u, 63u}) {
        for (CentroidKind centroid : {CentroidKind::Barycenter, CentroidKind::BBox}) {
            SCOPED_TRACE(std::to_string(bits) + " bits, " + toString(centroid));
            // The soup's box is not a cube: the two lattices give different codes.
            BuildOptions options{BuilderKind::Karras, bits, centroid};
            options.lattice = bits == 30 ? MortonLattice::Box : MortonLattice::Cube;
            GpuBuild g = buildOnGpu(ctx(), s, options);
            CpuLbvh cpu = buildLbvhCpu(s.positions, s.triangles, options);
            for (int a = 0; a < 3; ++a) {
                EXPECT_EQ(fromOrderedKey(g.header.sceneMinKey[a]), cpu.sceneBox.lo[a]);
                EXPECT_EQ(fromOrderedKey(g.header.sceneMaxKey[a]), cpu.sceneBox.hi[a]);
            }
            // Exact: the extent is a power of two. The sort is stable: equal codes keep ascending ids.
            EXPECT_EQ(g.sorted.codes, cpu.sorted.codes);
            EXPECT_EQ(g.sorted.primIds, cpu.sorted.primIds);
        }
    }
}

// bvh/bounds reduces over the vertices only when every vertex is a triangle's corner; an unused vertex
// far away must not widen the scene box.
TEST_F(BvhBuildTest, SceneBoxIgnoresUnusedVertices) {
    for (bool unusedVertex : {false, true}) {
        SCOPED_TRACE(unusedVertex ? "one unused vertex" : "every vertex used");
        Soup s = randomSoup(3000, 7, 2.5f, false);
        if (unusedVertex) s.positions.push_back(glm::vec3(1000.0f, -1000.0f, 1000.0f));
        EXPECT_EQ(GpuSceneGeometry::upload(ctx(), s.positions, s.triangles).everyVertexUsed, !unusedVertex);
        GpuBuild g = buildOnGpu(ctx(), s, BuildOptions{});
        Aabb expected = unionOf(triangleBoxes(s.positions, s.triangles));
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(fromOrderedKey(g.header.sceneMinKey[a]), expected.lo[a]);
            EXPECT_EQ(fromOrderedKey(g.header.sceneMaxKey[a]), expected.hi[a]);
        }
        EXPECT_EQ(g.sorted.codes, buildLbvhCpu(s.positions, s.triangles, BuildOptions{}).sorted.codes);
    }
}

TEST_F(BvhBuildTest, CodesOnAnArbitraryBoxAreTheCpuCodesOfTheGpuBox) {
    // A box that is not a power of two: the codes follow from the scene box the GPU reduced.
    Soup s = randomSoup(20000, 2, 3.7f, false);
    for (glm::vec3& p : s.positions) p = p * glm::vec3(1.0f, 0.3f, 2.1f) - glm::vec3(5.0f, -1.0f, 0.25f);
    for (MortonLattice lattice : {MortonLattice::Cube, MortonLattice::Box}) {
        SCOPED_TRACE(toString(lattice));
        BuildOptions options{BuilderKind::Karras, 63};
        options.lattice = lattice;
        GpuBuild g = buildOnGpu(ctx(), s, options);
        Aabb box{{fromOrderedKey(g.header.sceneMinKey[0]), fromOrderedKey(g.header.sceneMinKey[1]),
                  fromOrderedKey(g.header.sceneMinKey[2])},
                 {fromOrderedKey(g.header.sceneMaxKey[0]), fromOrderedKey(g.header.sceneMaxKey[1]),
                  fromOrderedKey(g.header.sceneMaxKey[2])}};
        EXPECT_EQ(box, unionOf(triangleBoxes(s.positions, s.triangles)));
        std::vector<glm::vec3> centres = triangleCentroids(s.positions, s.triangles, options.centroid);
        for (size_t p = 0; p < g.sorted.codes.size(); ++p) {
            ASSERT_EQ(g.sorted.codes[p], mortonCode(centres[g.sorted.primIds[p]], box, 63, lattice))
                << "position " << p;
            if (p > 0) {
                ASSERT_LE(g.sorted.codes[p - 1], g.sorted.codes[p]);
            }
        }
    }
}

TEST_F(BvhBuildTest, RadixTreeBuildersMatchTheCpuTreeNodeForNode) {
    // Sizes around the workgroup (256) and a million: lavapipe caps each lane group's loop iterations,
    // so per-invocation loops must stay short at any size.
    for (uint32_t n : {2u, 3u, 255u, 256u, 257u, 1000u, 100003u, 1u << 20}) {
        const Soup s = randomSoup(n, 100 + n);
        for (uint32_t bits : {30u, 63u}) {
            if (n == (1u << 20) && bits == 63) continue;  // one million-triangle case keeps the suite short
            BvhHost karras;
            for (BuilderKind builder :
                 {BuilderKind::Karras, BuilderKind::KarrasTopDown, BuilderKind::SplitList}) {
                SCOPED_TRACE(std::to_string(n) + " triangles, " + std::to_string(bits) + " bits, " +
                             toString(builder));
                GpuBuild g = buildOnGpu(ctx(), s, BuildOptions{builder, bits});
                BvhStats stats;
                ASSERT_EQ(validateBvh(g.bvh, g.primBoxes, &stats), "");
                EXPECT_EQ(stats.leaves, n);
                EXPECT_EQ(g.header.treeHeight, stats.maxDepth);
                EXPECT_LE(stats.maxDepth, bits + 32);
                // The reference tree from the GPU's own codes: same topology, ids, boxes and parents.
                expectSameNodes(g.bvh, buildRadixTreeCpu(g.sorted, g.primBoxes, bits), "vs CPU");
                if (builder == BuilderKind::Karras) {
                    karras = g.bvh;
                } else {
                    expectSameNodes(g.bvh, karras, toString(builder) + " vs karras");
                }
            }
        }
    }
}

TEST_F(BvhBuildTest, ParentLinksOnlyWhenAskedForAndTheTreeIsTheSame) {
    for (uint32_t n : {2u, 257u, 100003u}) {
        const Soup s = randomSoup(n, 500 + n);
        for (BuildOptions options :
             {BuildOptions{BuilderKind::Karras, 30}, BuildOptions{BuilderKind::Karras, 63},
              BuildOptions{BuilderKind::SplitList, 30}, BuildOptions{BuilderKind::Ploc, 30},
              BuildOptions{BuilderKind::Karras, 30, CentroidKind::BBox, 4}}) {
            SCOPED_TRACE(std::to_string(n) + " triangles, " + toString(options.builder) + ", " +
                         std::to_string(options.mortonBits) +
                         " bits, leaves <= " + std::to_string(options.maxLeafSize));
            GpuBuild with = buildOnGpu(ctx(), s, options, /* withParents = */ true);
            GpuBuild without = buildOnGpu(ctx(), s, options, /* withParents = */ false);
            ASSERT_EQ(with.bvh.parents.size(), with.bvh.nodes.size());
            EXPECT_TRUE(without.bvh.parents.empty());
            ASSERT_EQ(validateBvh(without.bvh, without.primBoxes), "");
            with.bvh.parents.clear();
            expectSameNodes(without.bvh, with.bvh, "without vs with parent links");
            EXPECT_EQ(without.header.treeHeight, with.header.treeHeight);
        }
    }
    GpuSceneGeometry geometry =
        GpuSceneGeometry::upload(ctx(), randomSoup(100, 9).positions, randomSoup(100, 9).triangles);
    for (bool parentLinks : {false, true}) {
        LbvhBuilder builder(ctx(), BuildOptions{.parentLinks = parentLinks});
        GpuProfiler profiler(ctx());
        CommandRecorder rec(ctx(), &profiler);
        builder.record(rec, geometry);
        rec.submitAndWait();
        EXPECT_EQ(builder.bvh().parents != 0, parentLinks);
    }
}

// GpuSceneGeometry::fromBoxes: the karras passes read each box's corners without the triangle texels; the
// tree must be the one the same corners give as plain triangles, and with box centres the one the
// original triangles give.
TEST_F(BvhBuildTest, BoxGeometryBuildsTheTreeOfItsBoxes) {
    for (uint32_t n : {0u, 1u, 2u, 3u, 257u, 100003u}) {
        const Soup s = randomSoup(n, 700 + n);
        const std::vector<Aabb> boxes = triangleBoxes(s.positions, s.triangles);
        Soup corners;
        for (uint32_t i = 0; i < n; ++i) {
            corners.positions.push_back(boxes[i].lo);
            corners.positions.push_back(boxes[i].hi);
            corners.triangles.push_back({2 * i, 2 * i + 1, 2 * i});
        }
        GpuSceneGeometry geometry = GpuSceneGeometry::fromBoxes(ctx(), boxes);
        ASSERT_TRUE(geometry.boxPairs);
        for (uint32_t bits : {30u, 63u}) {
            for (CentroidKind centroid : {CentroidKind::BBox, CentroidKind::Barycenter}) {
                SCOPED_TRACE(std::to_string(n) + " boxes, " + std::to_string(bits) + " bits, " +
                             (centroid == CentroidKind::BBox ? "box centres" : "barycentres"));
                BuildOptions options{BuilderKind::Karras, bits, centroid};
                options.parentLinks = true;
                LbvhBuilder builder(ctx(), options);
                GpuProfiler profiler(ctx());
                CommandRecorder rec(ctx(), &profiler);
                builder.record(rec, geometry);
                rec.submitAndWait();
                BvhHost fromBoxes = builder.download();
                ASSERT_EQ(validateBvh(fromBoxes, boxes), "");
                expectSameNodes(fromBoxes, buildOnGpu(ctx(), corners, options).bvh,
                                "vs the corners as triangles");
                if (centroid == CentroidKind::BBox)
                    expectSameNodes(fromBoxes, buildOnGpu(ctx(), s, options).bvh, "vs the triangles");
            }
        }
        for (BuilderKind other : {BuilderKind::SplitList, BuilderKind::Ploc}) {
            LbvhBuilder builder(ctx(), BuildOptions{other, 30});
            GpuProfiler profiler(ctx());
            CommandRecorder rec(ctx(), &profiler);
            builder.record(rec, geometry);
            rec.submitAndWait();
            EXPECT_EQ(validateBvh(builder.download(), boxes), "") << toString(other);
        }
    }
    std::vector<Aabb> inverted{Aabb{glm::vec3(1.0f), glm::vec3(0.0f)}};
    EXPECT_THROW(GpuSceneGeometry::fromBoxes(ctx(), inverted), std::invalid_argument);
    std::vector<Aabb> nan{Aabb{glm::vec3(0.0f), glm::vec3(std::nanf(""), 1.0f, 1.0f)}};
    EXPECT_THROW(GpuSceneGeometry::fromBoxes(ctx(), nan), std::invalid_argument);
}

// The CPU-device build (LbvhBuilderTuning's defaults there: bvh/morton counts the sort's first digits;
// bvh/sort and bvh/hierarchy read the codes, and the climb the sibling slots, through texel views; two rows
// of leaves per subgroup) against the one GPUs run (none of these) must give the same sorted keys and tree,
// at sizes that pick different sort chunks (RadixSort::chunkSizeFor) and leave the second row empty,
// partial or full.
TEST_F(BvhBuildTest, CpuDevicePathsGiveTheSameTree) {
    LbvhBuilderTuning badRows;
    badRows.hierarchyRowsPerSubgroup = 3;
    EXPECT_THROW(LbvhBuilder(ctx(), BuildOptions{BuilderKind::Karras, 30}, badRows), std::invalid_argument);
    for (uint32_t n : {1u, 2u, 9u, 17u, 1000u, 100003u, 300007u}) {
        const Soup s = randomSoup(n, 900 + n);
        GpuSceneGeometry geometry = GpuSceneGeometry::upload(ctx(), s.positions, s.triangles);
        for (uint32_t bits : {30u, 63u}) {
            SCOPED_TRACE(std::to_string(n) + " triangles, " + std::to_string(bits) + " bits");
            std::vector<uint64_t> keys[2];
            BvhHost trees[2];
            for (int fused = 0; fused < 2; ++fused) {
                LbvhBuilderTuning tuning;
                tuning.fuseSortHistogram = fused == 1;
                tuning.sortKeysFromTexels = fused == 1;
                tuning.hierarchyKeysFromTexels = fused == 1;
                tuning.hierarchySiblingsFromTexels = fused == 1;
                tuning.hierarchyVisitsAsTexels = fused == 1;
                tuning.hierarchyRowsPerSubgroup = fused == 1 ? 2 : 1;
                LbvhBuilder builder(ctx(), BuildOptions{BuilderKind::Karras, bits}, tuning);
                GpuProfiler profiler(ctx());
                CommandRecorder rec(ctx(), &profiler);
                builder.record(rec, geometry);
                StageTimes times;
                rec.submitAndWait(&times);
                keys[fused] = builder.sortedKeys().download<uint64_t>(n);
                trees[fused] = builder.download();
                // The fused build has one histogram kernel fewer per build.
                const StageStat* histogram = times.find("bvh/sort/histogram");
                ASSERT_NE(histogram, nullptr);
                RadixSort sort(ctx(), RadixSortOptions{.digitBits = defaultSortDigitBits(ctx(), bits)});
                EXPECT_EQ(histogram->count, sort.passCount(bits) - (fused ? 1u : 0u));
            }
            EXPECT_TRUE(std::is_sorted(keys[1].begin(), keys[1].end(), [&](uint64_t a, uint64_t b) {
                return bits == 30 ? (a & 0xFFFFFFFFu) < (b & 0xFFFFFFFFu) : a < b;
            }));
            EXPECT_EQ(keys[0], keys[1]);
            expectSameNodes(trees[0], trees[1], "fused vs separate");
            // karras-top-down's searches read the keys by address or as texels; the same tree either way.
            for (bool keyTexels : {false, true}) {
                LbvhBuilderTuning tuning;
                tuning.hierarchyKeysFromTexels = keyTexels;
                LbvhBuilder builder(ctx(), BuildOptions{BuilderKind::KarrasTopDown, bits}, tuning);
                CommandRecorder rec(ctx());
                builder.record(rec, geometry);
                rec.submitAndWait();
                expectSameNodes(builder.download(), trees[1],
                                keyTexels ? "top-down, keys as texels" : "top-down, keys by address");
            }
        }
    }
}

TEST_F(BvhBuildTest, DegenerateScenes) {
    Soup one = randomSoup(1, 7);
    Soup point;  // every centre at one point: all codes equal
    for (uint32_t i = 0; i < 5000; ++i) {
        point.positions.insert(point.positions.end(), {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
        point.triangles.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    }
    Soup flat = randomSoup(7000, 8);  // flat on z: the lattice's z is 0 for all
    for (glm::vec3& p : flat.positions) p.z = 1.5f;
    Soup line = randomSoup(3000, 9);  // flat on two axes
    for (glm::vec3& p : line.positions) p.x = p.y = -2.0f;
    Soup empty;
    struct Case {
        const char* name;
        const Soup* soup;
    };
    for (Case c : {Case{"empty", &empty}, Case{"one", &one}, Case{"point", &point}, Case{"flat", &flat},
                   Case{"line", &line}}) {
        for (BuilderKind builder :
             {BuilderKind::Karras, BuilderKind::KarrasTopDown, BuilderKind::SplitList}) {
            for (uint32_t bits : {30u, 63u}) {
                SCOPED_TRACE(std::string(c.name) + ", " + toString(builder) + ", " + std::to_string(bits));
                GpuBuild g = buildOnGpu(ctx(), *c.soup, BuildOptions{builder, bits});
                ASSERT_EQ(validateBvh(g.bvh, g.primBoxes), "");
                CpuLbvh cpu = buildLbvhCpu(c.soup->positions, c.soup->triangles, BuildOptions{builder, bits});
                expectSameNodes(g.bvh, cpu.bvh, "vs CPU");
            }
        }
        for (uint32_t bits : {30u, 63u}) {
            SCOPED_TRACE(std::string(c.name) + ", ploc, " + std::to_string(bits));
            GpuBuild g = buildOnGpu(ctx(), *c.soup, BuildOptions{BuilderKind::Ploc, bits});
            ASSERT_EQ(validateBvh(g.bvh, g.primBoxes), "");
        }
    }
}

// PLOC (--bvh ploc) has no CPU twin to match node for node; it is held to the tree invariants, to its
// depth bound, to determinism and to a lower SAH cost than the radix tree over the same codes.
TEST_F(BvhBuildTest, PlocBuildsValidShallowTreesOfLowerSahCost) {
    for (uint32_t n : {2u, 3u, 5u, 1000u, 65537u}) {
        const Soup s = randomSoup(n, 500 + n);
        for (uint32_t bits : {30u, 63u}) {
            SCOPED_TRACE(std::to_string(n) + " triangles, " + std::to_string(bits) + "-bit codes");
            GpuBuild g = buildOnGpu(ctx(), s, BuildOptions{BuilderKind::Ploc, bits});
            BvhStats stats;
            ASSERT_EQ(validateBvh(g.bvh, g.primBoxes, &stats), "");
            EXPECT_EQ(stats.innerNodes, n - 1);
            EXPECT_EQ(g.header.treeHeight, stats.maxDepth);
            EXPECT_LE(g.header.treeHeight, PlocHierarchy::depthBound(n));
            EXPECT_GE(g.header.treeHeight, std::bit_width(n - 1));  // a binary tree over n leaves
            // The leaves are the sorted order, so primIndices is the sort's permutation.
            EXPECT_EQ(g.bvh.primIndices, g.sorted.primIds);
            GpuBuild again = buildOnGpu(ctx(), s, BuildOptions{BuilderKind::Ploc, bits});
            expectSameNodes(again.bvh, g.bvh, "second build");
            if (n >= 1000) {
                GpuBuild karras = buildOnGpu(ctx(), s, BuildOptions{BuilderKind::Karras, bits});
                EXPECT_LT(sahCost(g.bvh), 0.97 * sahCost(karras.bvh));
            }
        }
    }
}

TEST_F(BvhBuildTest, PlocPairsEqualBoxesUpEvenly) {
    // 5000 identical triangles: every union has the same area, so only the tie-break decides; it must
    // pair (2a, 2a + 1) and halve the clusters each iteration, giving the balanced height 13.
    Soup point;
    for (uint32_t i = 0; i < 5000; ++i) {
        point.positions.insert(point.positions.end(), {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
        point.triangles.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    }
    GpuBuild g = buildOnGpu(ctx(), point, BuildOptions{BuilderKind::Ploc, 30});
    ASSERT_EQ(validateBvh(g.bvh, g.primBoxes), "");
    EXPECT_EQ(g.header.treeHeight, 13u);
}

TEST_F(BvhBuildTest, PlocRefusesLeafCollapse) {
    EXPECT_THROW(LbvhBuilder(ctx(), BuildOptions{BuilderKind::Ploc, 30, CentroidKind::BBox, 4}),
                 std::invalid_argument);
}

TEST_F(BvhBuildTest, MaxLeafSizeCollapsesSmallSubtrees) {
    for (uint32_t n : {2u, 5u, 3000u, 65537u}) {
        const Soup s = randomSoup(n, 300 + n);
        for (uint32_t maxLeaf : {2u, 4u, 7u}) {
            for (BuilderKind builder :
                 {BuilderKind::Karras, BuilderKind::KarrasTopDown, BuilderKind::SplitList}) {
                SCOPED_TRACE(std::to_string(n) + " triangles, leaves <= " + std::to_string(maxLeaf) + ", " +
                             toString(builder));
                GpuBuild g =
                    buildOnGpu(ctx(), s, BuildOptions{builder, 30, CentroidKind::Barycenter, maxLeaf});
                BvhStats stats;
                ASSERT_EQ(validateBvh(g.bvh, g.primBoxes, &stats), "");
                EXPECT_LE(stats.maxLeafSize, maxLeaf);
                EXPECT_EQ(stats.innerNodes, g.bvh.nodes.size());
                if (n > 2 * maxLeaf) {
                    EXPECT_LT(g.bvh.nodes.size(), n - 1);
                }
                BvhHost full = buildRadixTreeCpu(g.sorted, g.primBoxes, 30);
                expectSameNodes(g.bvh, collapseLeaves(full, maxLeaf), "vs CPU");
            }
        }
    }
}

TEST_F(BvhBuildTest, StagesAreTimedUnderBvh) {
    for (BuilderKind builder :
         {BuilderKind::Karras, BuilderKind::KarrasTopDown, BuilderKind::SplitList, BuilderKind::Ploc}) {
        GpuBuild g = buildOnGpu(ctx(), randomSoup(5000, 3), BuildOptions{builder});
        for (const char* stage :
             {"bvh", "bvh/bounds", "bvh/morton", "bvh/sort", "bvh/hierarchy", "bvh/boxes", "bvh/layout"}) {
            const StageStat* stat = g.times.find(stage);
            ASSERT_NE(stat, nullptr) << stage << " for " << toString(builder);
            EXPECT_EQ(stat->count, 1u);
            EXPECT_GE(stat->totalMs, 0.0);
        }
    }
}

TEST_F(BvhBuildTest, ClosestHitsThroughTheGpuBvhEqualBruteForce) {
    const Soup s = randomSoup(20000, 21);
    std::mt19937 rng(22);
    std::uniform_real_distribution<float> coord(-1.0f, 9.0f);
    std::vector<Ray> rays(1500);
    for (Ray& ray : rays) {
        ray.origin = glm::vec3(coord(rng), coord(rng), coord(rng));
        ray.direction = glm::normalize(glm::vec3(coord(rng), coord(rng), coord(rng)) - ray.origin);
    }
    for (BuilderKind builder : {BuilderKind::Karras, BuilderKind::SplitList, BuilderKind::Ploc}) {
        GpuBuild g = buildOnGpu(ctx(), s, BuildOptions{builder, 30});
        int hits = 0;
        for (size_t r = 0; r < rays.size(); ++r) {
            RayHit brute = closestHitBruteForce(rays[r], s.positions, s.triangles);
            RayHit viaBvh = closestHitBvh(rays[r], g.bvh, s.positions, s.triangles);
            ASSERT_EQ(viaBvh.prim, brute.prim) << "ray " << r << ", " << toString(builder);
            ASSERT_EQ(viaBvh.t, brute.t) << "ray " << r;
            hits += brute.hit();
        }
        EXPECT_GT(hits, 500);
    }
}

}  // namespace
}  // namespace rt
