// The seed's Morton codes (engine/bvh/cpu_lbvh): bit order and the properties the seed states, checked
// against an independent geometric model of the binary tree over the grid.
#include <gtest/gtest.h>

#include <random>

#include "engine/bvh/cpu_lbvh.h"

namespace rt {
namespace {

const Aabb kUnitCube{glm::vec3(0.0f), glm::vec3(1.0f)};

TEST(Morton, BitOrderIsZYXFromTheTop) {
    for (uint32_t bits : {30u, 63u}) {
        uint32_t k = bits / 3;
        EXPECT_EQ(mortonEncode({1, 0, 0}, bits), 1u);
        EXPECT_EQ(mortonEncode({0, 1, 0}, bits), 2u);
        EXPECT_EQ(mortonEncode({0, 0, 1}, bits), 4u);
        EXPECT_EQ(mortonEncode({2, 0, 0}, bits), 8u);
        uint32_t top = 1u << (k - 1);
        EXPECT_EQ(mortonEncode({0, 0, top}, bits), uint64_t(1) << (bits - 1)) << "b_z,k is the first bit";
        EXPECT_EQ(mortonEncode({0, top, 0}, bits), uint64_t(1) << (bits - 2));
        EXPECT_EQ(mortonEncode({top, 0, 0}, bits), uint64_t(1) << (bits - 3));
        uint32_t all = (1u << k) - 1;
        EXPECT_EQ(mortonEncode({all, all, all}, bits), (uint64_t(1) << bits) - 1);
    }
}

TEST(Morton, SeedExampleGridOfTwoBitsPerAxisIn2D) {
    // The seed's 4x4 table is the xy plane: with z = 0 the codes of x = 0..3, y = 0..3 read 0000, 0001,
    // 0100, 0101 along the bottom row once z's bits are dropped.
    auto code2d = [](uint32_t x, uint32_t y) {
        uint64_t c = mortonEncode({x, y, 0}, 30);
        uint64_t out = 0;  // drop every z bit: 3-bit groups (z y x) become 2-bit groups (y x)
        for (int g = 0; g < 2; ++g) out |= ((c >> (3 * g)) & 3u) << (2 * g);
        return out;
    };
    EXPECT_EQ(code2d(0, 0), 0b0000u);
    EXPECT_EQ(code2d(1, 0), 0b0001u);
    EXPECT_EQ(code2d(2, 0), 0b0100u);
    EXPECT_EQ(code2d(3, 0), 0b0101u);
    EXPECT_EQ(code2d(0, 1), 0b0010u);
    EXPECT_EQ(code2d(1, 1), 0b0011u);
    EXPECT_EQ(code2d(3, 3), 0b1111u);
}

TEST(Morton, LatticeClampsAndHandlesFlatAxes) {
    Aabb flat{glm::vec3(0.0f, 2.0f, 0.0f), glm::vec3(4.0f, 2.0f, 4.0f)};
    glm::uvec3 q = mortonLattice({4.0f, 2.0f, 0.0f}, flat, 30);
    EXPECT_EQ(q, glm::uvec3(1023, 0, 0));
    q = mortonLattice({2.0f, 2.0f, 1.0f}, flat, 63);
    EXPECT_EQ(q, glm::uvec3(1u << 20, 0, 1u << 19));
    EXPECT_EQ(mortonLattice({-1.0f, 5.0f, 9.0f}, flat, 30), glm::uvec3(0, 0, 1023));
}

// Cubic cells: every axis is measured in the longest extent, so a short axis uses fewer cells.
TEST(Morton, CubeLatticeUsesTheLongestExtentOnEveryAxis) {
    Aabb slab{glm::vec3(0.0f, 0.0f, 0.0f), glm::vec3(8.0f, 2.0f, 0.0f)};
    EXPECT_EQ(mortonLattice({4.0f, 1.0f, 0.0f}, slab, 30, MortonLattice::Box), glm::uvec3(512, 512, 0));
    EXPECT_EQ(mortonLattice({4.0f, 1.0f, 0.0f}, slab, 30, MortonLattice::Cube), glm::uvec3(512, 128, 0));
    // The far corner: x reaches the last cell, y only the first quarter of the lattice.
    EXPECT_EQ(mortonLattice({8.0f, 2.0f, 0.0f}, slab, 30, MortonLattice::Cube), glm::uvec3(1023, 256, 0));
    // A cube box gives the same cells either way; a single point gives cell 0.
    Aabb cube{glm::vec3(-1.0f), glm::vec3(1.0f)};
    glm::vec3 p(0.3f, -0.7f, 0.9f);
    EXPECT_EQ(mortonLattice(p, cube, 63, MortonLattice::Cube), mortonLattice(p, cube, 63, MortonLattice::Box));
    Aabb point{glm::vec3(2.0f), glm::vec3(2.0f)};
    EXPECT_EQ(mortonLattice(glm::vec3(2.0f), point, 30, MortonLattice::Cube), glm::uvec3(0));
    EXPECT_EQ(parseMortonLattice("cube"), MortonLattice::Cube);
    EXPECT_EQ(parseMortonLattice("box"), MortonLattice::Box);
    EXPECT_THROW(parseMortonLattice("sphere"), std::invalid_argument);
}

// The cell of p at level L of the binary tree over the grid: level 1 halves z, 2 halves y, 3 halves x,
// 4 halves z again, ... so after L levels axis a has been split s_a(L) times.
glm::uvec3 treeCell(const glm::vec3& p, uint32_t level) {
    glm::uvec3 splits(level / 3 + (level % 3 >= 3 ? 1 : 0), level / 3 + (level % 3 >= 2 ? 1 : 0),
                      level / 3 + (level % 3 >= 1 ? 1 : 0));
    glm::uvec3 cell;
    for (int a = 0; a < 3; ++a)
        cell[a] = static_cast<uint32_t>(std::floor(p[a] * std::ldexp(1.0, splits[a])));
    return cell;
}

TEST(Morton, SeedPropertiesHoldOnRandomPoints) {
    std::mt19937 rng(5);
    // Points on the centres of lattice cells, so that floating-point rounding cannot move one across a
    // cell boundary in either model.
    for (uint32_t bits : {30u, 63u}) {
        uint32_t k = bits / 3;
        std::uniform_int_distribution<uint32_t> coord(0, (1u << k) - 1);
        auto randomPoint = [&] {
            glm::uvec3 q(coord(rng), coord(rng), coord(rng));
            return (glm::vec3(q) + 0.5f) / static_cast<float>(1u << k);
        };
        for (int trial = 0; trial < 2000; ++trial) {
            glm::vec3 p = randomPoint();
            uint64_t m = mortonCode(p, kUnitCube, bits);
            // "All points with m(p) = 0xxx lie below the plane z = 1/2."
            EXPECT_EQ((m >> (bits - 1)) == 0, p.z < 0.5f);
            // "All points with m(p) = 111xxx lie in the upper right quadrant of the cube."
            EXPECT_EQ((m >> (bits - 3)) == 7, p.x >= 0.5f && p.y >= 0.5f && p.z >= 0.5f);
            // "The codes of two points differ for the first time at bit h <=> their paths split at level h."
            glm::vec3 p2 = trial % 4 == 0 ? p : randomPoint();
            if (trial % 8 == 1) p2.x = p.x;  // share some coordinates for long common prefixes
            uint64_t m2 = mortonCode(p2, kUnitCube, bits);
            uint32_t h = mortonPairLevel(m, m2, 7, bits);
            if (m == m2) {
                EXPECT_GT(h, bits);
                EXPECT_EQ(treeCell(p, bits), treeCell(p2, bits));
                continue;
            }
            ASSERT_GE(h, 1u);
            ASSERT_LE(h, bits);
            EXPECT_EQ(treeCell(p, h - 1), treeCell(p2, h - 1)) << "same node above level h";
            EXPECT_NE(treeCell(p, h), treeCell(p2, h)) << "different nodes at level h";
        }
    }
}

TEST(Morton, PairLevelOfEqualCodesContinuesWithTheIndexBits) {
    // Equal codes split below level 3k by the positions' bits, like Karras 2012's index tie-break.
    EXPECT_EQ(mortonPairLevel(5, 5, 0, 30), 30u + 1 + 31);  // 0 vs 1 differ in the last bit
    EXPECT_EQ(mortonPairLevel(5, 5, 1, 30), 30u + 1 + 30);  // 1 vs 2
    EXPECT_EQ(mortonPairLevel(5, 5, 3, 63), 63u + 1 + 29);  // 3 vs 4
    EXPECT_EQ(mortonPairLevel(0, 1, 0, 30), 30u);
    EXPECT_EQ(mortonPairLevel(0, uint64_t(1) << 62, 0, 63), 1u);
}

}  // namespace
}  // namespace rt
