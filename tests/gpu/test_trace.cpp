// Closest-hit and any-hit traversal (shaders/lib/traverse.glsl) against brute force over every triangle
// with the same watertight test (engine/trace/cpu_trace): random scenes under every loop structure, and
// the degenerate cases: axis-aligned rays and zero direction components, rays starting on a surface,
// tMax = 0, an empty scene and a single triangle.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "engine/passes/trace_closest_pass.h"
#include "tests/support/gpu_test_env.h"
#include "tests/support/trace_test_gpu.h"

namespace rt {
namespace {

using test::TestMesh;
constexpr float kInf = std::numeric_limits<float>::infinity();

class TraceTest : public test::GpuTest {};
class TraceLoopTest : public test::GpuTest, public ::testing::WithParamInterface<uint32_t> {};

// Random triangles plus a sphere: overlapping boxes, leaves of 1-4 triangles, rays from inside and out.
TestMesh mixedScene() {
    TestMesh m = test::makeRandomTriangles(3000, 0.08f, 11);
    test::appendMesh(m, test::makeSphere({0.5f, 0.5f, 0.5f}, 0.3f, 16, 24));
    return m;
}

TEST_P(TraceLoopTest, ClosestHitEqualsBruteForce) {
    TestMesh mesh = mixedScene();
    for (uint32_t leaf : {1u, 4u}) {
        test::TestBvh bvh = test::buildMedianBvh(mesh, leaf);
        TraceGeometry geometry = test::makeGeometry(ctx(), mesh, bvh);
        std::vector<gpu::Ray> rays = test::makeRandomRays(3000, glm::vec3(-0.2f), glm::vec3(1.2f), 5 + leaf);
        TracePassOptions options;
        options.loop = GetParam();
        test::GpuTraceResult got = test::traceClosestOnGpu(ctx(), geometry, rays, options);
        EXPECT_EQ(got.truncated, 0u);
        EXPECT_EQ(test::describeHitMismatches(got.hits, test::bruteForceClosestAll(mesh, rays), rays), "")
            << "leaf size " << leaf;
    }
}

TEST_P(TraceLoopTest, AnyHitAgreesWithClosestHitAboutHitOrMiss) {
    TestMesh mesh = mixedScene();
    test::TestBvh bvh = test::buildMedianBvh(mesh, 2);
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, bvh);
    std::vector<gpu::Ray> rays = test::makeRandomRays(3000, glm::vec3(-0.2f), glm::vec3(1.2f), 21);
    // Finite tMax so that some rays end before their closest hit.
    std::mt19937 rng(3);
    for (gpu::Ray& r : rays) r.directionTMax.w = std::uniform_real_distribution<float>(0.0f, 0.6f)(rng);
    TracePassOptions options;
    options.loop = GetParam();
    test::GpuTraceResult closest = test::traceClosestOnGpu(ctx(), geometry, rays, options);
    test::GpuTraceResult any = test::traceAnyOnGpu(ctx(), geometry, rays, options);
    EXPECT_EQ(any.truncated, 0u);
    uint32_t hits = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        bool closestHit = closest.hits[i].triangle != gpu::kHitMiss;
        ASSERT_EQ(any.occluders[i] != gpu::kHitMiss, closestHit) << "ray " << i;
        if (!closestHit) continue;
        ++hits;
        // The occluder really is hit within (tMin, tMax).
        const glm::uvec3& t = mesh.triangles[any.occluders[i]];
        float tHit;
        glm::vec2 bary;
        EXPECT_TRUE(trace::intersectTriangle(trace::shearRay(rays[i]), mesh.positions[t.x],
                                             mesh.positions[t.y], mesh.positions[t.z],
                                             rays[i].directionTMax.w, tHit, bary))
            << "ray " << i;
    }
    EXPECT_GT(hits, 300u);
    EXPECT_LT(hits, 2700u);
}

std::string loopName(const ::testing::TestParamInfo<uint32_t>& info) {
    const char* names[] = {"WhileWhile", "IfIf", "Speculative", "StepLeaves", "Packet"};
    return names[info.param];
}

INSTANTIATE_TEST_SUITE_P(Loops, TraceLoopTest,
                         ::testing::Values(gpu::kTraceLoopWhileWhile, gpu::kTraceLoopIfIf,
                                           gpu::kTraceLoopSpeculative, gpu::kTraceLoopStepLeaves,
                                           gpu::kTraceLoopPacket),
                         loopName);

// A 16 x 16 grid of unit squares in the z = 0 plane, each two triangles sharing a diagonal, plus a
// perpendicular grid in x = 0.5: many shared edges and vertices at exactly representable coordinates.
TestMesh gridScene() {
    TestMesh m;
    auto addGrid = [&m](auto place) {
        uint32_t base = static_cast<uint32_t>(m.positions.size());
        for (uint32_t y = 0; y <= 16; ++y)
            for (uint32_t x = 0; x <= 16; ++x)
                m.positions.push_back(place(float(x) * 0.25f - 2.0f, float(y) * 0.25f - 2.0f));
        for (uint32_t y = 0; y < 16; ++y)
            for (uint32_t x = 0; x < 16; ++x) {
                uint32_t a = base + y * 17 + x;
                m.triangles.push_back({a, a + 1, a + 18});
                m.triangles.push_back({a, a + 18, a + 17});
            }
    };
    addGrid([](float u, float v) { return glm::vec3(u, v, 0.0f); });
    addGrid([](float u, float v) { return glm::vec3(0.5f, u, v); });
    return m;
}

TEST_F(TraceTest, AxisAlignedRaysAndZeroDirectionComponents) {
    TestMesh mesh = gridScene();
    test::TestBvh bvh = test::buildMedianBvh(mesh, 2);
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, bvh);
    std::vector<gpu::Ray> rays;
    std::vector<bool> mustHit;
    // Through vertices, edge midpoints and cell interiors, along each axis both ways and along directions
    // with one or two zero components, including -0.0.
    const glm::vec3 dirs[] = {{0, 0, 1},  {0, 0, -1},        {1, 0, 0},    {-1, 0, 0},
                              {0, 1, 0},  {0, -1, 0},        {1, 1, 0},    {1, 0, 1},
                              {0, 1, -1}, {-0.0f, 0.0f, -1}, {0.3f, 0, 1}, {0, -0.4f, -1}};
    for (const glm::vec3& d : dirs)
        for (float a = -2.125f; a <= 2.125f; a += 0.125f)
            for (float b = -2.125f; b <= 2.125f; b += 0.375f) {
                glm::vec3 dir = glm::normalize(d);
                if (std::signbit(d.x)) dir.x = -0.0f;
                // Start 3 units back along the direction from a point on one of the two grids.
                bool onX = std::abs(d.x) > 0.5f;
                glm::vec3 target = onX ? glm::vec3(0.5f, a, b) : glm::vec3(a, b, 0.0f);
                rays.push_back({glm::vec4(target - 3.0f * dir, 0.0f), glm::vec4(dir, kInf)});
                // Watertight: a ray crossing a grid's plane inside it hits, through edges and vertices too
                // (on the outer border, rounding of the origin may legitimately move the crossing outside).
                bool crosses = onX ? dir.x != 0.0f : dir.z != 0.0f;
                mustHit.push_back(crosses && std::abs(a) < 2.0f && std::abs(b) < 2.0f);
            }
    test::GpuTraceResult got = test::traceClosestOnGpu(ctx(), geometry, rays);
    std::vector<gpu::Hit> want = test::bruteForceClosestAll(mesh, rays);
    EXPECT_EQ(test::describeHitMismatches(got.hits, want, rays), "");
    uint32_t required = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        if (!mustHit[i]) continue;
        ++required;
        EXPECT_NE(got.hits[i].triangle, gpu::kHitMiss) << "ray " << i;
    }
    EXPECT_GT(required, rays.size() / 2);
}

TEST_F(TraceTest, TiesGoToTheSmallestTriangleIdWhateverTheTreeAndLoop) {
    // Rays down through the grid's vertices and edges hit 2 to 8 triangles at exactly the same t. The
    // closest hit must not depend on the order traversal meets them in: the smallest id wins (as in the
    // brute force, which tries triangles in id order), on differently shaped trees and in every loop.
    TestMesh mesh = gridScene();
    std::vector<gpu::Ray> rays;
    for (float x = -1.75f; x <= 1.75f; x += 0.125f)
        for (float y = -1.75f; y <= 1.75f; y += 0.125f)
            rays.push_back({glm::vec4(x, y, 3.0f, 0.0f), glm::vec4(0.0f, 0.0f, -1.0f, kInf)});
    std::vector<gpu::Hit> want = test::bruteForceClosestAll(mesh, rays);
    for (uint32_t leafSize : {1u, 2u, 7u}) {
        TraceGeometry geometry = test::makeGeometry(ctx(), mesh, test::buildMedianBvh(mesh, leafSize));
        for (uint32_t loop : {gpu::kTraceLoopWhileWhile, gpu::kTraceLoopIfIf, gpu::kTraceLoopSpeculative,
                              gpu::kTraceLoopStepLeaves, gpu::kTraceLoopPacket}) {
            TracePassOptions options;
            options.loop = loop;
            test::GpuTraceResult got = test::traceClosestOnGpu(ctx(), geometry, rays, options);
            uint32_t differ = 0;
            for (size_t i = 0; i < rays.size(); ++i)
                differ += got.hits[i].triangle != want[i].triangle || got.hits[i].t != want[i].t;
            EXPECT_EQ(differ, 0u) << "leaf size " << leafSize << ", loop " << loop;
        }
    }
}

TEST_F(TraceTest, RaysStartingOnASurface) {
    TestMesh mesh = mixedScene();
    test::TestBvh bvh = test::buildMedianBvh(mesh, 4);
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, bvh);
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<gpu::Ray> rays;
    for (uint32_t i = 0; i < 2000; ++i) {
        uint32_t tri = i % static_cast<uint32_t>(mesh.triangles.size());
        float u = unit(rng), v = unit(rng) * (1.0f - u);
        gpu::Hit h{0, tri, {u, v}};
        glm::vec3 p = trace::hitPosition(mesh.view(), h);
        std::vector<gpu::Ray> one = test::makeRandomRays(1, p, p, i);
        // Half start exactly on the surface (tMin = 0), half offset along the normal (RTG chapter 6).
        if (i % 2)
            one[0].originTMin = glm::vec4(
                trace::offsetRayOrigin(p, trace::geometricNormal(mesh.view(), tri) *
                                              (glm::dot(glm::vec3(one[0].directionTMax),
                                                        trace::geometricNormal(mesh.view(), tri)) < 0
                                                   ? -1.0f
                                                   : 1.0f)),
                0.0f);
        rays.push_back(one[0]);
    }
    test::GpuTraceResult got = test::traceClosestOnGpu(ctx(), geometry, rays);
    std::vector<gpu::Hit> want = test::bruteForceClosestAll(mesh, rays);
    EXPECT_EQ(test::describeHitMismatches(got.hits, want, rays), "");
    // The offset rays never report their own triangle at a tiny distance.
    for (size_t i = 1; i < rays.size(); i += 2)
        EXPECT_FALSE(want[i].triangle == i % mesh.triangles.size() && want[i].t < 1e-4f) << "ray " << i;
}

TEST_F(TraceTest, ZeroTMaxNeverHits) {
    TestMesh mesh = mixedScene();
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, test::buildMedianBvh(mesh, 4));
    std::vector<gpu::Ray> rays = test::makeRandomRays(500, glm::vec3(0.2f), glm::vec3(0.8f), 2);
    for (gpu::Ray& r : rays) r.directionTMax.w = 0.0f;
    test::GpuTraceResult closest = test::traceClosestOnGpu(ctx(), geometry, rays);
    test::GpuTraceResult any = test::traceAnyOnGpu(ctx(), geometry, rays);
    for (size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(closest.hits[i].triangle, gpu::kHitMiss) << i;
        EXPECT_EQ(closest.hits[i].t, 0.0f) << i;
        EXPECT_EQ(any.occluders[i], gpu::kHitMiss) << i;
    }
}

TEST_F(TraceTest, EmptySceneMissesEverything) {
    TestMesh mesh;
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, test::buildMedianBvh(mesh));
    EXPECT_EQ(geometry.nodeCount(), 1u);
    std::vector<gpu::Ray> rays = test::makeRandomRays(100, glm::vec3(-1.0f), glm::vec3(1.0f), 4);
    test::GpuTraceResult closest = test::traceClosestOnGpu(ctx(), geometry, rays);
    test::GpuTraceResult any = test::traceAnyOnGpu(ctx(), geometry, rays);
    for (size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(closest.hits[i].triangle, gpu::kHitMiss);
        EXPECT_EQ(closest.hits[i].t, kInf);
        EXPECT_EQ(any.occluders[i], gpu::kHitMiss);
    }
}

TEST_F(TraceTest, SingleTriangle) {
    TestMesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.triangles = {{0, 1, 2}};
    test::TestBvh bvh = test::buildMedianBvh(mesh);
    ASSERT_EQ(bvh.nodes.size(), 1u);
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, bvh);
    std::vector<gpu::Ray> rays;
    for (float x = -0.25f; x <= 1.25f; x += 0.0625f)
        for (float y = -0.25f; y <= 1.25f; y += 0.0625f) {
            rays.push_back({glm::vec4(x, y, 2.0f, 0.0f), glm::vec4(0, 0, -1, kInf)});
            rays.push_back({glm::vec4(x, y, -2.0f, 0.0f), glm::vec4(0.1f, 0, 1, kInf)});
        }
    test::GpuTraceResult got = test::traceClosestOnGpu(ctx(), geometry, rays);
    std::vector<gpu::Hit> want = test::bruteForceClosestAll(mesh, rays);
    EXPECT_EQ(test::describeHitMismatches(got.hits, want, rays), "");
    uint32_t hits = 0;
    for (const gpu::Hit& h : got.hits) hits += h.triangle == 0;
    EXPECT_GT(hits, rays.size() / 5);  // the triangle covers 2/9 of the sampled square
    // A hit at (0.25, 0.25) from z = 2: t = 2, barycentrics (0.25, 0.25).
    std::vector<gpu::Ray> one = {{glm::vec4(0.25f, 0.25f, 2.0f, 0.0f), glm::vec4(0, 0, -1, kInf)}};
    gpu::Hit h = test::traceClosestOnGpu(ctx(), geometry, one).hits[0];
    EXPECT_EQ(h.triangle, 0u);
    EXPECT_FLOAT_EQ(h.t, 2.0f);
    EXPECT_FLOAT_EQ(h.barycentrics.x, 0.25f);
    EXPECT_FLOAT_EQ(h.barycentrics.y, 0.25f);
}

}  // namespace
}  // namespace rt
