// The CPU ray casting behind the default camera (engine/scene/enclosure.h): the grid and the pinhole
// view must find exactly the hits a loop over every triangle finds.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "engine/scene/enclosure.h"

namespace rt::scene {
namespace {

struct Soup {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::uvec3> triangles;
};

// Small random triangles in the unit cube, a few big ones across it, and normals that face a random
// side, so that both facings and every grid path (one cell, several cells, a slanted sheet) occur.
Soup randomSoup(uint32_t count, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), offset(-0.04f, 0.04f);
    Soup s;
    for (uint32_t i = 0; i < count; ++i) {
        const bool big = i % 97 == 0;
        const glm::vec3 a(unit(rng), unit(rng), unit(rng));
        glm::vec3 b, c;
        if (big) {
            b = glm::vec3(unit(rng), unit(rng), unit(rng));
            c = glm::vec3(unit(rng), unit(rng), unit(rng));
        } else {
            b = a + glm::vec3(offset(rng), offset(rng), offset(rng));
            c = a + glm::vec3(offset(rng), offset(rng), offset(rng));
        }
        glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        if (rng() % 2) n = -n;
        const auto base = static_cast<uint32_t>(s.positions.size());
        s.positions.insert(s.positions.end(), {a, b, c});
        s.normals.insert(s.normals.end(), 3, n);
        s.triangles.push_back({base, base + 1, base + 2});
    }
    return s;
}

// Moller-Trumbore over every triangle, written out again here as the reference.
bool bruteForce(const Soup& s, const glm::vec3& o, const glm::vec3& d, float tMin, EnclosureHit& best) {
    best.t = std::numeric_limits<float>::infinity();
    bool found = false;
    for (uint32_t i = 0; i < s.triangles.size(); ++i) {
        const glm::vec3 a = s.positions[s.triangles[i].x];
        const glm::vec3 e1 = s.positions[s.triangles[i].y] - a, e2 = s.positions[s.triangles[i].z] - a;
        const glm::vec3 p = glm::cross(d, e2);
        const float det = glm::dot(e1, p);
        if (det == 0.0f) continue;
        const glm::vec3 q = glm::cross(o - a, e1);
        const float u = glm::dot(o - a, p) / det, v = glm::dot(d, q) / det, t = glm::dot(e2, q) / det;
        if (u < 0 || v < 0 || u + v > 1 || !(t > tMin) || !(t < best.t)) continue;
        best.t = t;
        best.triangle = i;
        best.frontFacing = glm::dot(s.normals[s.triangles[i].x], d) < 0.0f;
        found = true;
    }
    return found;
}

void expectSameHit(bool found, const EnclosureHit& hit, bool wantFound, const EnclosureHit& want) {
    ASSERT_EQ(found, wantFound);
    if (!found) return;
    EXPECT_NEAR(hit.t, want.t, 1e-5f);
    if (hit.triangle != want.triangle) {
        EXPECT_NEAR(hit.t, want.t, 1e-6f) << "a different triangle only where both lie at the same t";
    } else {
        EXPECT_EQ(hit.frontFacing, want.frontFacing);
    }
}

TEST(SceneEnclosure, TheGridFindsWhatEveryTriangleFinds) {
    const Soup s = randomSoup(1500, 7);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), wide(-0.5f, 1.5f);
    const std::vector<glm::vec3> directions = sphereDirections(200);
    // One triangle per reference, and (maxGroups 100) groups of 15 referenced by their boxes.
    for (uint64_t maxGroups : {kMaxGroups, uint64_t{100}}) {
        for (uint64_t targetCells : {uint64_t{1}, uint64_t{4096}, uint64_t{1} << 18}) {
            SCOPED_TRACE(testing::Message() << "maxGroups " << maxGroups << ", targetCells " << targetCells);
            const TriangleGrid grid(s.positions, s.normals, s.triangles, targetCells, maxGroups);
            EXPECT_EQ(grid.groupSize(), maxGroups == kMaxGroups ? 1u : 15u);
            for (int k = 0; k < 20; ++k) {
                // Origins inside the cube and outside it (the grid is entered through its box).
                const glm::vec3 o = k % 2 ? glm::vec3(unit(rng), unit(rng), unit(rng))
                                          : glm::vec3(wide(rng), wide(rng), wide(rng));
                for (size_t d = static_cast<size_t>(k); d < directions.size(); d += 7) {
                    EnclosureHit hit, want;
                    const bool found = grid.closestHit(o, directions[d], 1e-6f, hit);
                    expectSameHit(found, hit, bruteForce(s, o, directions[d], 1e-6f, want), want);
                }
            }
        }
    }
}

TEST(SceneEnclosure, AxisAlignedRaysAndPointsOnTheBoundsStillHit) {
    // A room's walls lie on its bounds, and rays along an axis have zero components.
    Soup s;
    s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    s.normals.assign(4, glm::vec3(0, 0, 1));
    s.triangles = {{0, 1, 2}, {0, 2, 3}};
    const TriangleGrid grid(s.positions, s.normals, s.triangles, 4096);
    EnclosureHit hit;
    ASSERT_TRUE(grid.closestHit({0.5f, 0.5f, 2.0f}, {0, 0, -1}, 1e-6f, hit));
    EXPECT_FLOAT_EQ(hit.t, 2.0f);
    EXPECT_TRUE(hit.frontFacing);
    ASSERT_TRUE(grid.closestHit({0.25f, 0.75f, -1.0f}, {0, 0, 1}, 1e-6f, hit));
    EXPECT_FALSE(hit.frontFacing) << "seen from behind";
    EXPECT_FALSE(grid.closestHit({0.5f, 0.5f, 2.0f}, {0, 0, 1}, 1e-6f, hit));
    EXPECT_FALSE(grid.closestHit({2.0f, 0.5f, 0.0f}, {0, 1, 0}, 1e-6f, hit)) << "parallel, beside it";
}

TEST(SceneEnclosure, ThePinholeViewMatchesARayPerPixel) {
    Soup s = randomSoup(2000, 3);
    // Two triangles that reach behind the camera, which the projection cannot bound.
    const auto base = static_cast<uint32_t>(s.positions.size());
    s.positions.insert(s.positions.end(), {{-5, -5, 5}, {5, -5, 5}, {0.5f, 0.6f, 0.2f}, {0.4f, 0.4f, 4}});
    s.normals.insert(s.normals.end(), 4, glm::vec3(0, 1, 0));
    s.triangles.push_back({base, base + 1, base + 2});
    s.triangles.push_back({base + 3, base, base + 2});
    PinholeView view;
    view.position = {0.5f, 0.5f, 3.0f};
    view.forward = {0, 0, -1};
    view.right = {1, 0, 0};
    view.up = {0, 1, 0};
    view.halfHeight = std::tan(0.3f);
    view.halfWidth = view.halfHeight * 1.5f;
    constexpr uint32_t kColumns = 30, kRows = 20;
    const ViewCoverage seen = measureView(s.positions, s.normals, s.triangles, view, kColumns, kRows, 1e-6f);
    ViewCoverage want;
    want.rays = kColumns * kRows;
    for (uint32_t j = 0; j < kRows; ++j) {
        for (uint32_t i = 0; i < kColumns; ++i) {
            const float x = (2.0f * (static_cast<float>(i) + 0.5f) / kColumns - 1.0f) * view.halfWidth;
            const float y = (2.0f * (static_cast<float>(j) + 0.5f) / kRows - 1.0f) * view.halfHeight;
            EnclosureHit hit;
            if (bruteForce(s, view.position, glm::normalize(view.forward + x * view.right + y * view.up), 1e-6f, hit))
                (hit.frontFacing ? want.front : want.back) += 1;
        }
    }
    EXPECT_EQ(seen.rays, want.rays);
    EXPECT_EQ(seen.front, want.front);
    EXPECT_EQ(seen.back, want.back);
    EXPECT_GT(want.front + want.back, want.rays / 4) << "the fixture must put something in view";
}

TEST(SceneEnclosure, DirectionsAreUnitAndEvenlySpread) {
    const std::vector<glm::vec3> d = sphereDirections(512);
    ASSERT_EQ(d.size(), 512u);
    glm::vec3 sum(0.0f);
    int octants[8] = {};
    for (const glm::vec3& v : d) {
        EXPECT_NEAR(glm::length(v), 1.0f, 1e-5f);
        sum += v;
        ++octants[(v.x > 0) + 2 * (v.y > 0) + 4 * (v.z > 0)];
    }
    EXPECT_LT(glm::length(sum) / 512.0f, 0.01f);
    for (int count : octants) EXPECT_NEAR(count, 64, 8);
}

TEST(SceneEnclosure, EnclosureCountsFacingHitsAndEscapes) {
    // Two opposite faces of a cube around the origin: each spans a sixth of the directions from its
    // centre; one faces the centre, the other is turned away, and the other four sixths escape.
    Soup s;
    s.positions = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
    s.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    s.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
    const TriangleGrid grid(s.positions, s.normals, s.triangles, 4096);
    const Enclosure e = measureEnclosure(grid, glm::vec3(0.0f), sphereDirections(2048), 1e-6f);
    EXPECT_NEAR(e.front, 1.0f / 6.0f, 0.02f) << "the z = -1 face, its normal towards the centre";
    EXPECT_NEAR(e.back, 1.0f / 6.0f, 0.02f) << "the z = +1 face, its normal away";
}

}  // namespace
}  // namespace rt::scene
