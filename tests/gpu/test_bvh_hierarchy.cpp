// Both hierarchy builders (bvh/hierarchy: the seed's split list and Karras 2012) on hand-made sorted codes,
// fed through LbvhBuilder::recordFromSortedCodes: duplicate codes, runs of equal codes, all codes equal,
// codes that differ only in the first or last bit, and 2 or 3 triangles. Each tree must equal the CPU
// reference node for node (so the two builders give the same tree and leaf order) and pass validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <tuple>

#include "engine/bvh/cpu_lbvh.h"
#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/bvh/lbvh_builder.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "shaders/shared/bvh_build.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

class BvhHierarchyTest : public test::GpuTest {
protected:
    static void TearDownTestSuite() { builders().clear(); }

    // How karras reaches the child slots: one storage-buffer binding, the device address (the path for node
    // arrays above two bindings' range), or two bindings split at kSplitSlots slots (the path for arrays
    // above one binding's range, forced here for small trees: 4096 and more codes use both).
    enum class NodeAccess { Binding, Address, SplitBindings };
    static constexpr uint32_t kSplitSlots = 4096;

    // One builder per (builder, width, node access), reused across cases: the buffers grow as needed.
    static std::map<std::tuple<int, uint32_t, int>, std::unique_ptr<LbvhBuilder>>& builders() {
        static std::map<std::tuple<int, uint32_t, int>, std::unique_ptr<LbvhBuilder>> map;
        return map;
    }
    LbvhBuilder& builder(BuilderKind kind, uint32_t bits, NodeAccess access) {
        auto& slot = builders()[{static_cast<int>(kind), bits, static_cast<int>(access)}];
        if (!slot) {
            LbvhBuilderTuning tuning;
            tuning.nodesByAddress = access == NodeAccess::Address;
            tuning.slotsPerBinding = access == NodeAccess::SplitBindings ? kSplitSlots : 0;
            slot = std::make_unique<LbvhBuilder>(
                ctx(), BuildOptions{.builder = kind, .mortonBits = bits, .parentLinks = true}, tuning);
        }
        return *slot;
    }

    // Uploads codes (sorted ascending), a random permutation as triangle ids and random boxes, builds both
    // trees and compares each with the CPU reference.
    void check(const std::vector<uint64_t>& codes, uint32_t bits, uint32_t seed) {
        ASSERT_TRUE(std::is_sorted(codes.begin(), codes.end()));
        const uint32_t n = static_cast<uint32_t>(codes.size());
        std::mt19937 rng(seed);
        SortedCodes sorted;
        sorted.codes = codes;
        sorted.primIds.resize(n);
        std::iota(sorted.primIds.begin(), sorted.primIds.end(), 0u);
        std::shuffle(sorted.primIds.begin(), sorted.primIds.end(), rng);
        std::uniform_real_distribution<float> coord(-10.0f, 10.0f), size(0.0f, 1.0f);
        // Random boxes, each as the degenerate triangle (lo, hi, lo) whose box it is exactly: the leaf steps
        // read their boxes from the geometry.
        std::vector<Aabb> boxes(n);
        std::vector<glm::vec3> corners(2 * size_t(n));
        std::vector<glm::uvec3> triangles(n);
        for (uint32_t i = 0; i < n; ++i) {
            glm::vec3 lo(coord(rng), coord(rng), coord(rng));
            boxes[i] = Aabb{lo, lo + glm::vec3(size(rng), size(rng), size(rng))};
            corners[2 * i] = boxes[i].lo;
            corners[2 * i + 1] = boxes[i].hi;
            triangles[i] = glm::uvec3(2 * i, 2 * i + 1, 2 * i);
        }
        GpuSceneGeometry geometry = GpuSceneGeometry::upload(ctx(), corners, triangles);
        BvhHost expected = buildRadixTreeCpu(sorted, boxes, bits);
        ASSERT_EQ(validateBvh(expected, boxes), "");
        // Karras three times, one per NodeAccess.
        const std::pair<BuilderKind, NodeAccess> configs[] = {
            {BuilderKind::Karras, NodeAccess::Binding},
            {BuilderKind::Karras, NodeAccess::Address},
            {BuilderKind::Karras, NodeAccess::SplitBindings},
            {BuilderKind::KarrasTopDown, NodeAccess::Binding},
            {BuilderKind::SplitList, NodeAccess::Binding}};
        for (auto [kind, access] : configs) {
            const char* accessName = access == NodeAccess::Address         ? " (nodes by address)"
                                     : access == NodeAccess::SplitBindings ? " (nodes in two bindings)"
                                                                           : "";
            SCOPED_TRACE(toString(kind) + accessName + ", " + std::to_string(bits) + " bits, " +
                         std::to_string(n) + " codes");
            LbvhBuilder& b = builder(kind, bits, access);
            b.reserve(n);
            if (bits == 30) {
                // 30-bit keys carry their triangle id in the high word (LbvhBuilder::sortedKeys).
                std::vector<uint64_t> packed(n);
                for (uint32_t p = 0; p < n; ++p) packed[p] = codes[p] | (uint64_t(sorted.primIds[p]) << 32);
                b.sortedKeys().upload(packed);
                b.sortedPrimIds().upload(std::vector<uint32_t>(n, 0xDEADBEEFu));  // the build writes them
            } else {
                b.sortedKeys().upload(codes);
                b.sortedPrimIds().upload(sorted.primIds);
            }
            CommandRecorder rec(ctx());
            b.recordFromSortedCodes(rec, geometry, n);
            rec.submitAndWait();
            BvhHost got = b.download();
            ASSERT_EQ(validateBvh(got, boxes), "");
            ASSERT_EQ(got.primIndices, expected.primIndices) << "leaf order";
            ASSERT_EQ(got.parents, expected.parents);
            ASSERT_EQ(got.nodes.size(), expected.nodes.size());
            for (size_t i = 0; i < got.nodes.size(); ++i)
                ASSERT_EQ(std::memcmp(&got.nodes[i], &expected.nodes[i], sizeof(gpu::BvhNode)), 0)
                    << "node " << i;
        }
    }
};

// n sorted codes drawn from `distinct` random values of `bits` bits.
std::vector<uint64_t> randomCodes(uint32_t n, uint32_t bits, uint32_t distinct, uint32_t seed) {
    std::mt19937_64 rng(seed);
    uint64_t mask = (uint64_t(1) << bits) - 1;
    std::vector<uint64_t> palette(distinct);
    for (uint64_t& c : palette) c = rng() & mask;
    std::vector<uint64_t> codes(n);
    for (uint64_t& c : codes) c = palette[rng() % distinct];
    std::sort(codes.begin(), codes.end());
    return codes;
}

TEST_F(BvhHierarchyTest, TwoAndThreeTriangles) {
    for (uint32_t bits : {30u, 63u}) {
        check({5, 5}, bits, 1);
        check({5, 9}, bits, 2);
        check({1, 1, 1}, bits, 3);
        check({0, 1, 1}, bits, 4);
        check({0, 0, uint64_t(1) << (bits - 1)}, bits, 5);
    }
}

TEST_F(BvhHierarchyTest, AllCodesEqual) {
    for (uint32_t bits : {30u, 63u}) {
        check(std::vector<uint64_t>(777, 12345), bits, 6);
        check(std::vector<uint64_t>(4096, 0), bits, 7);  // a power of two: a perfect positional tree
    }
}

TEST_F(BvhHierarchyTest, RunsOfDuplicateCodes) {
    for (uint32_t bits : {30u, 63u}) {
        check(randomCodes(5000, bits, 40, 8), bits, 9);
        check(randomCodes(3001, bits, 3000, 10), bits, 11);  // mostly distinct, some pairs
    }
}

TEST_F(BvhHierarchyTest, DistinctCodesOverTheFullWidth) {
    for (uint32_t bits : {30u, 63u}) {
        std::vector<uint64_t> codes = randomCodes(30000, bits, 30000, 12);
        codes.erase(std::unique(codes.begin(), codes.end()), codes.end());
        check(codes, bits, 13);
    }
}

TEST_F(BvhHierarchyTest, CodesDifferingOnlyInTheFirstOrLastBit) {
    for (uint32_t bits : {30u, 63u}) {
        uint64_t top = uint64_t(1) << (bits - 1);
        std::vector<uint64_t> halves(1000, 0);
        std::fill(halves.begin() + 333, halves.end(), top);  // one split at level 1, two equal runs
        check(halves, bits, 14);
        std::vector<uint64_t> last;  // a chain of codes 2m, 2m + 1: splits at level 3k
        for (uint64_t m = 0; m < 600; ++m) last.insert(last.end(), {top | (m << 1), top | (m << 1) | 1});
        check(last, bits, 15);
    }
}

}  // namespace
}  // namespace rt
