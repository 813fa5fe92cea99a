// The CPU side of traversal (engine/trace): the watertight ray/triangle test, the ray-origin offset, the
// benchmark's ray sets, the statistics summary and the host tree's stack need. No device.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "engine/trace/cpu_trace.h"
#include "engine/trace/ray_sets.h"
#include "engine/trace/trace_geometry.h"
#include "engine/trace/trace_stats.h"
#include "tests/support/trace_test_bvh.h"

namespace rt {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

gpu::Ray ray(glm::vec3 o, glm::vec3 d, float tMin = 0.0f, float tMax = kInf) {
    return {glm::vec4(o, tMin), glm::vec4(d, tMax)};
}

bool hits(const gpu::Ray& r, glm::vec3 a, glm::vec3 b, glm::vec3 c, float* tOut = nullptr,
          glm::vec2* baryOut = nullptr) {
    float t;
    glm::vec2 bary;
    bool h = trace::intersectTriangle(trace::shearRay(r), a, b, c, r.directionTMax.w, t, bary);
    if (tOut) *tOut = t;
    if (baryOut) *baryOut = bary;
    return h;
}

TEST(CpuTrace, TriangleHitReportsDistanceAndBarycentrics) {
    float t;
    glm::vec2 bary;
    ASSERT_TRUE(hits(ray({0.25f, 0.5f, 3.0f}, {0, 0, -2}), {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, &t, &bary));
    EXPECT_FLOAT_EQ(t, 1.5f);  // t is in units of the (unnormalized) direction
    EXPECT_FLOAT_EQ(bary.x, 0.25f);
    EXPECT_FLOAT_EQ(bary.y, 0.5f);
    // Both windings, from both sides.
    EXPECT_TRUE(hits(ray({0.25f, 0.25f, -1.0f}, {0, 0, 1}), {0, 0, 0}, {0, 1, 0}, {1, 0, 0}));
    EXPECT_FALSE(hits(ray({0.75f, 0.75f, 1.0f}, {0, 0, -1}), {0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
}

TEST(CpuTrace, TRangeIsOpenAtBothEnds) {
    glm::vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    EXPECT_FALSE(hits(ray({0.2f, 0.2f, 1.0f}, {0, 0, -1}, 0.0f, 1.0f), a, b, c));  // t == tMax
    EXPECT_TRUE(hits(ray({0.2f, 0.2f, 1.0f}, {0, 0, -1}, 0.0f, 1.0001f), a, b, c));
    EXPECT_FALSE(hits(ray({0.2f, 0.2f, 1.0f}, {0, 0, -1}, 1.0f, 2.0f), a, b, c));  // t == tMin
    EXPECT_FALSE(hits(ray({0.2f, 0.2f, 0.0f}, {0, 0, -1}), a, b, c));              // starts on it, tMin = 0
    EXPECT_FALSE(hits(ray({0.2f, 0.2f, 1.0f}, {0, 0, -1}, 0.0f, 0.0f), a, b, c));  // tMax = 0
}

TEST(CpuTrace, EdgeOnAndDegenerateTrianglesNeverHit) {
    EXPECT_FALSE(hits(ray({-1, 0.2f, 0}, {1, 0, 0}), {0, 0, 0}, {1, 0, 0}, {0, 1, 0}));  // in the plane
    EXPECT_FALSE(hits(ray({0.5f, 0, 1}, {0, 0, -1}), {0, 0, 0}, {1, 0, 0}, {2, 0, 0}));  // zero area
}

TEST(CpuTrace, SharedEdgesAndVerticesLetNoRayThrough) {
    // A fan of 12 triangles around (0.3, 0.1, 0) with irregular rim vertices; rays aimed exactly at the
    // shared vertex and at points on the shared edges must hit at least one triangle.
    std::vector<glm::vec3> rim;
    for (int k = 0; k < 12; ++k) {
        float a = 0.5236f * static_cast<float>(k) + 0.1f * std::sin(static_cast<float>(k));
        rim.emplace_back(0.3f + std::cos(a), 0.1f + std::sin(a), 0.01f * static_cast<float>(k % 3));
    }
    glm::vec3 hub(0.3f, 0.1f, 0.0f);
    std::vector<glm::vec3> targets = {hub};
    for (int k = 0; k < 12; ++k)
        for (float f : {0.1f, 0.37f, 0.5f, 0.83f}) targets.push_back(hub + f * (rim[k] - hub));
    for (glm::vec3 origin :
         {glm::vec3(0.2f, -0.4f, 2.0f), glm::vec3(1.3f, 0.9f, -3.0f), glm::vec3(0.3f, 0.1f, 5.0f)})
        for (const glm::vec3& target : targets) {
            gpu::Ray r = ray(origin, target - origin);
            int hitCount = 0;
            for (int k = 0; k < 12; ++k) hitCount += hits(r, hub, rim[k], rim[(k + 1) % 12]);
            EXPECT_GE(hitCount, 1) << "target " << target.x << " " << target.y << " " << target.z;
        }
}

TEST(CpuTrace, BruteForceKeepsTheNearestAndAlphaRejects) {
    test::TestMesh mesh;
    mesh.positions = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {0, 0, 2}, {1, 0, 2}, {0, 1, 2}};
    mesh.triangles = {{3, 4, 5}, {0, 1, 2}};
    gpu::Ray r = ray({0.2f, 0.2f, 0.0f}, {0, 0, 1});
    EXPECT_EQ(trace::bruteForceClosest(mesh.view(), r).triangle, 1u);
    EXPECT_FLOAT_EQ(trace::bruteForceClosest(mesh.view(), r).t, 1.0f);
    std::vector<uint32_t> flags = {0, gpu::kTraceTriangleAlphaMasked};
    trace::AlphaMask cutout{flags, [](uint32_t, glm::vec2) { return false; }};
    EXPECT_EQ(trace::bruteForceClosest(mesh.view(), r, &cutout).triangle, 0u);
    EXPECT_EQ(trace::bruteForceAny(mesh.view(), ray({0.2f, 0.2f, 0.0f}, {0, 0, 1}, 0.0f, 1.5f), &cutout),
              gpu::kHitMiss);
    EXPECT_EQ(trace::bruteForceAny(mesh.view(), ray({0.2f, 0.2f, 0.0f}, {0, 0, 1}, 0.0f, 1.5f)), 1u);
    gpu::Hit miss = trace::bruteForceClosest(mesh.view(), ray({5, 5, 0}, {0, 0, 1}, 0.0f, 7.0f));
    EXPECT_EQ(miss.triangle, gpu::kHitMiss);
    EXPECT_EQ(miss.t, 7.0f);
}

TEST(CpuTrace, OffsetScalesWithTheMagnitudeOfThePosition) {
    glm::vec3 n = glm::normalize(glm::vec3(1, 2, 3));
    for (float scale : {1e-3f, 1.0f, 1e3f, 1e5f}) {
        glm::vec3 p = scale * glm::vec3(0.7f, -0.4f, 0.9f);
        glm::vec3 q = trace::offsetRayOrigin(p, n);
        float along = glm::dot(q - p, n);
        EXPECT_GT(along, 0.0f) << scale;
        // A few hundred ULPs of the coordinates: relative to |p| for large p, absolute near the origin.
        EXPECT_LT(along, std::max(1e-4f, 1e-4f * scale)) << scale;
        if (scale >= 1.0f) {
            EXPECT_GT(along, 1e-6f * scale) << scale;
        }
    }
}

TEST(CpuTrace, OffsetRaysLeaveTheirTriangle) {
    test::TestMesh mesh = test::makeSphere({100.5f, -20.25f, 3.0f}, 40.0f, 16, 32);
    for (uint32_t tri = 0; tri < mesh.triangles.size(); tri += 7) {
        gpu::Hit h{0, tri, {0.3f, 0.3f}};
        glm::vec3 p = trace::hitPosition(mesh.view(), h), n = trace::geometricNormal(mesh.view(), tri);
        for (float side : {1.0f, -1.0f}) {
            glm::vec3 o = trace::offsetRayOrigin(p, side * n);
            // Grazing directions on the side the offset points to never hit the source triangle.
            glm::vec3 t = glm::normalize(glm::cross(n, glm::vec3(0.3f, 0.7f, 0.1f)));
            gpu::Ray r = ray(o, glm::normalize(side * n * 0.05f + t));
            const glm::uvec3& v = mesh.triangles[tri];
            EXPECT_FALSE(hits(r, mesh.positions[v.x], mesh.positions[v.y], mesh.positions[v.z])) << tri;
        }
    }
}

scene::Camera testCamera() {
    scene::Camera c;
    c.position = {0, 1, 5};
    c.target = {0, 1, 0};
    c.up = {0, 1, 0};
    c.fovYRadians = 0.8f;
    return c;
}

TEST(CpuTrace, PrimaryRaysCoverTheImageFromTheCamera) {
    std::vector<gpu::Ray> rays = trace::makePrimaryRays(testCamera(), 33, 17);
    ASSERT_EQ(rays.size(), 33u * 17u);
    const gpu::Ray& centre = rays[8 * 33 + 16];
    EXPECT_NEAR(centre.directionTMax.z, -1.0f, 1e-6f);
    EXPECT_EQ(centre.directionTMax.w, kInf);
    EXPECT_EQ(glm::vec3(centre.originTMin), glm::vec3(0, 1, 5));
    EXPECT_GT(rays[0].directionTMax.y, 0.0f);  // top-left looks up and left
    EXPECT_LT(rays[0].directionTMax.x, 0.0f);
    for (const gpu::Ray& r : rays) EXPECT_NEAR(glm::length(glm::vec3(r.directionTMax)), 1.0f, 1e-5f);
}

TEST(CpuTrace, DiffuseAndShadowRaysStartOffTheSurfaceOnTheLitSide) {
    // A floor quad at y = 0 seen from above; hits rebuilt from brute force.
    test::TestMesh floor;
    floor.positions = {{-10, 0, -10}, {10, 0, -10}, {10, 0, 10}, {-10, 0, 10}};
    floor.triangles = {{0, 2, 1}, {0, 3, 2}};
    scene::Camera cam = testCamera();
    cam.target = {0, 0, 0};
    std::vector<gpu::Ray> primary = trace::makePrimaryRays(cam, 16, 16);
    std::vector<gpu::Hit> hitsFloor;
    for (const gpu::Ray& r : primary) hitsFloor.push_back(trace::bruteForceClosest(floor.view(), r));
    std::vector<gpu::Ray> diffuse = trace::makeDiffuseRays(floor.view(), primary, hitsFloor, 5);
    ASSERT_GT(diffuse.size(), 100u);
    double cosSum = 0;
    for (const gpu::Ray& r : diffuse) {
        EXPECT_GT(r.originTMin.y, 0.0f);
        EXPECT_GT(r.directionTMax.y, 0.0f);
        EXPECT_EQ(trace::bruteForceClosest(floor.view(), r).triangle, gpu::kHitMiss);
        cosSum += r.directionTMax.y;
    }
    EXPECT_NEAR(cosSum / double(diffuse.size()), 2.0 / 3.0, 0.08);  // E[cos] of a cosine lobe
    EXPECT_EQ(trace::makeDiffuseRays(floor.view(), primary, hitsFloor, 5)[7].directionTMax,
              diffuse[7].directionTMax);
    EXPECT_NE(trace::makeDiffuseRays(floor.view(), primary, hitsFloor, 6)[7].directionTMax,
              diffuse[7].directionTMax);
    std::vector<glm::vec3> lights = {{0, 5, 0}, {0, -5, 0}};  // one above, one below the floor
    std::vector<gpu::Ray> shadow = trace::makeShadowRays(floor.view(), primary, hitsFloor, lights, 5);
    ASSERT_FALSE(shadow.empty());
    EXPECT_LT(shadow.size(), diffuse.size());  // the light below is behind the surface: skipped
    for (const gpu::Ray& r : shadow) {
        glm::vec3 end = glm::vec3(r.originTMin) + r.directionTMax.w * glm::vec3(r.directionTMax);
        EXPECT_LT(glm::distance(end, lights[0]), 1e-2f);
        EXPECT_LT(r.directionTMax.w, glm::distance(glm::vec3(r.originTMin), lights[0]));
    }
}

TEST(CpuTrace, LightPointsComeFromLightsOrTheTopOfTheBounds) {
    scene::Scene s;
    s.boundsMin = {-1, 0, -2};
    s.boundsMax = {1, 10, 2};
    std::vector<glm::vec3> region = trace::sampleLightPoints(s, 64, 1);
    ASSERT_EQ(region.size(), 64u);
    for (const glm::vec3& p : region) {
        EXPECT_GE(p.y, 9.0f);
        EXPECT_LE(p.y, 10.0f);
        EXPECT_LE(std::abs(p.z), 2.0f);
    }
    scene::PunctualLight point;
    point.position = {3, 4, 5};
    s.lights.push_back(point);
    std::vector<glm::vec3> fromLights = trace::sampleLightPoints(s, 64, 1);
    ASSERT_EQ(fromLights.size(), 1u);
    EXPECT_EQ(fromLights[0], glm::vec3(3, 4, 5));
}

TEST(CpuTrace, StatisticsSummary) {
    std::vector<gpu::TraceRayStats> rays = {{10, 2, 12, 0}, {20, 4, 24, 0}};
    std::vector<gpu::TraceGroupStats> groups = {{20, 30, 4, 6}};
    trace::TraceStatsSummary s = trace::summarizeTraceStats(rays, groups, 8);
    EXPECT_DOUBLE_EQ(s.nodesPerRay, 15.0);
    EXPECT_DOUBLE_EQ(s.trianglesPerRay, 3.0);
    EXPECT_DOUBLE_EQ(s.nodeLoopUtilization, 30.0 / 160.0);
    EXPECT_DOUBLE_EQ(s.leafLoopUtilization, 6.0 / 32.0);
    EXPECT_DOUBLE_EQ(s.utilization, 36.0 / 192.0);
    EXPECT_EQ(s.maxSubgroupIterations, 24u);
}

TEST(CpuTrace, StackNeedOfHostTrees) {
    test::TestMesh mesh;
    test::TestBvh deep;
    test::makeDeepStack(50, mesh, deep);
    EXPECT_EQ(traceStackEntries(deep.nodes, static_cast<uint32_t>(mesh.triangles.size())), 48u);
    test::TestMesh soup = test::makeRandomTriangles(1000, 0.05f, 3);
    test::TestBvh median = test::buildMedianBvh(soup, 1);
    uint32_t need = traceStackEntries(median.nodes, 1000);
    EXPECT_GE(need, 1u);
    EXPECT_LT(need, median.depth);
    EXPECT_EQ(traceStackEntries({}, 0), 0u);
    // A cycle and an out-of-range leaf are refused.
    std::vector<gpu::BvhNode> cyclic = median.nodes;
    std::memcpy(&cyclic[1].leftMin.w, &gpu::kBvhRootIndex, 4);
    std::memset(&cyclic[1].leftMax.w, 0, 4);
    EXPECT_THROW(traceStackEntries(cyclic, 1000), std::invalid_argument);
    EXPECT_THROW(traceStackEntries(median.nodes, 10), std::invalid_argument);
}

}  // namespace
}  // namespace rt
