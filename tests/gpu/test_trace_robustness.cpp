// Traversal under stress: watertightness (a million rays from inside a closed sphere, a third aimed
// exactly at vertices and edge midpoints), a deliberately deep tree (stack sizing, refusal of a pass
// built too small, and detection of a wrong depth bound on the GPU), lavapipe's loop limiter, the
// alpha-mask hook, the statistics counters, a ray count read from the GPU, and the ray-origin offset.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/passes/trace_closest_pass.h"
#include "engine/passes/trace_gather_pass.h"
#include "engine/trace/ray_buffer.h"
#include "engine/trace/trace_stats.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/trace_test.h"
#include "tests/support/gpu_test_env.h"
#include "tests/support/trace_test_gpu.h"

namespace rt {
namespace {

using test::TestMesh;
constexpr float kInf = std::numeric_limits<float>::infinity();

class TraceRobustnessTest : public test::GpuTest {};

TEST_F(TraceRobustnessTest, AMillionRaysFromInsideAClosedSphereAllHit) {
    // Off-centre and not a power of two, so vertex coordinates are not exactly representable.
    const glm::vec3 center(3.1f, -1.7f, 0.6f);
    const float radius = 1.3f;
    TestMesh sphere = test::makeSphere(center, radius, 24, 48);
    TraceGeometry geometry = test::makeGeometry(ctx(), sphere, test::buildMedianBvh(sphere, 2));
    const uint32_t count = 1u << 20;
    std::vector<gpu::Ray> rays;
    rays.reserve(count);
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    for (uint32_t i = 0; i < count; ++i) {
        glm::vec3 o;
        do o = glm::vec3(unit(rng), unit(rng), unit(rng));
        while (glm::dot(o, o) > 1.0f);
        o = center + 0.8f * radius * o;
        glm::vec3 dir;
        if (i % 3 == 0) {  // exactly at a vertex: where six (or, at the poles, 48) triangles meet
            dir = sphere.positions[i / 3 % sphere.positions.size()] - o;
        } else if (i % 3 == 1) {  // at an edge midpoint: shared by exactly two triangles
            const glm::uvec3& t = sphere.triangles[i / 3 % sphere.triangles.size()];
            dir = 0.5f * (sphere.positions[t.x] + sphere.positions[t.y]) - o;
        } else {
            do dir = glm::vec3(unit(rng), unit(rng), unit(rng));
            while (glm::dot(dir, dir) > 1.0f || glm::dot(dir, dir) < 1e-4f);
        }
        rays.push_back({glm::vec4(o, 0.0f), glm::vec4(glm::normalize(dir), kInf)});
    }
    test::GpuTraceResult got = test::traceClosestOnGpu(ctx(), geometry, rays);
    EXPECT_EQ(got.truncated, 0u);
    uint32_t misses = 0;
    for (uint32_t i = 0; i < count; ++i)
        if (got.hits[i].triangle == gpu::kHitMiss && ++misses <= 5)
            ADD_FAILURE() << "ray " << i << " escaped: o " << rays[i].originTMin.x << " "
                          << rays[i].originTMin.y << " " << rays[i].originTMin.z << " d "
                          << rays[i].directionTMax.x << " " << rays[i].directionTMax.y << " "
                          << rays[i].directionTMax.z;
    EXPECT_EQ(misses, 0u);
}

// Rays down (or, flipped, up) the stack of makeDeepStack, leaning by up to `slope` in x.
std::vector<gpu::Ray> raysDownTheStack(uint32_t count, float top, uint32_t seed, float slope = 0.01f) {
    std::vector<gpu::Ray> rays;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(-0.99f, 0.99f);
    for (uint32_t i = 0; i < count; ++i)
        rays.push_back(
            {glm::vec4(unit(rng), unit(rng), top, 0.0f), glm::vec4(slope * unit(rng), 0.0f, -1.0f, kInf)});
    return rays;
}

TEST_F(TraceRobustnessTest, DeepTreeGetsAStackSizedFromItsDepth) {
    TestMesh mesh;
    test::TestBvh bvh;
    test::makeDeepStack(300, mesh, bvh);
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, bvh);
    ASSERT_EQ(geometry.stackEntries(), 298u);
    std::vector<gpu::Ray> rays = raysDownTheStack(500, 301.0f, 1);
    // A pass built for ordinary trees refuses this one instead of overflowing.
    EXPECT_THROW(test::traceClosestOnGpu(ctx(), geometry, rays), std::logic_error);
    TracePassOptions deep;
    deep.stackEntries = geometry.stackEntries();
    test::GpuTraceResult got = test::traceClosestOnGpu(ctx(), geometry, rays, deep);
    EXPECT_EQ(got.truncated, 0u);
    std::vector<gpu::Hit> want = test::bruteForceClosestAll(mesh, rays);
    EXPECT_EQ(test::describeHitMismatches(got.hits, want, rays), "");
    for (const gpu::Hit& h : got.hits) EXPECT_GE(h.triangle, 2 * 299u);  // the top quad
    test::GpuTraceResult any = test::traceAnyOnGpu(ctx(), geometry, rays, deep);
    for (uint32_t occluder : any.occluders) EXPECT_NE(occluder, gpu::kHitMiss);
    // The packet loop's stack is registers spread over the lanes: 298 entries are 38 of them at 8 lanes.
    TracePassOptions packet = deep;
    packet.loop = gpu::kTraceLoopPacket;
    test::GpuTraceResult packetGot = test::traceClosestOnGpu(ctx(), geometry, rays, packet);
    EXPECT_EQ(packetGot.truncated, 0u);
    EXPECT_EQ(test::describeHitMismatches(packetGot.hits, want, rays), "");
    test::GpuTraceResult packetAny = test::traceAnyOnGpu(ctx(), geometry, rays, packet);
    for (uint32_t occluder : packetAny.occluders) EXPECT_NE(occluder, gpu::kHitMiss);
}

TEST_F(TraceRobustnessTest, AWrongDepthBoundIsCountedNotCorrupting) {
    // The same deep tree through the GPU-BVH path (nodes viewed in place, gather on the GPU), claiming depth 10.
    TestMesh mesh;
    test::TestBvh bvh;
    test::makeDeepStack(300, mesh, bvh);
    GpuSceneGeometry scene = GpuSceneGeometry::upload(ctx(), mesh.positions, mesh.triangles);
    Buffer nodes(ctx(), bvh.nodes.size() * sizeof(gpu::BvhNode), MemoryUsage::DeviceLocal, "test/deep-nodes",
                 VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
    nodes.upload(bvh.nodes);
    Buffer prims(ctx(), bvh.primIndices.size() * 4, MemoryUsage::DeviceLocal, "test/deep-prims");
    prims.upload(bvh.primIndices);
    TraceGpuBvh gpuBvh{scene.texels.set(),
                       scene.triangleCount,
                       &nodes,
                       static_cast<uint32_t>(bvh.nodes.size()),
                       prims.address(),
                       /* depthBound = */ 10};
    TraceGatherPass gather(ctx());
    CommandRecorder rec(ctx());
    TraceGeometry geometry(ctx(), rec, gather, gpuBvh);
    rec.submitAndWait();
    ASSERT_EQ(geometry.stackEntries(), 9u);
    // Rays from below visit the quads nearest first and never push more than one node: correct answers.
    std::vector<gpu::Ray> up = raysDownTheStack(200, -1.0f, 2);
    for (gpu::Ray& r : up) r.directionTMax.z = 1.0f;
    test::GpuTraceResult fine = test::traceClosestOnGpu(ctx(), geometry, up);
    EXPECT_EQ(fine.truncated, 0u);
    EXPECT_EQ(test::describeHitMismatches(fine.hits, test::bruteForceClosestAll(mesh, up), up), "");
    // Vertical rays from above need 298 entries; the pass has 64: every one of them is reported.
    std::vector<gpu::Ray> down = raysDownTheStack(200, 301.0f, 3, /* slope = */ 0.0f);
    EXPECT_EQ(test::traceClosestOnGpu(ctx(), geometry, down).truncated, down.size());
    // The packet loop's register stack overflows the same way and counts every ray of the packet.
    TracePassOptions packet;
    packet.loop = gpu::kTraceLoopPacket;
    test::GpuTraceResult packetFine = test::traceClosestOnGpu(ctx(), geometry, up, packet);
    EXPECT_EQ(packetFine.truncated, 0u);
    EXPECT_EQ(test::describeHitMismatches(packetFine.hits, test::bruteForceClosestAll(mesh, up), up), "");
    EXPECT_EQ(test::traceClosestOnGpu(ctx(), geometry, down, packet).truncated, down.size());
}

TEST_F(TraceRobustnessTest, AGpuTreeIsViewedInPlaceOnlyFromATexelBuffer) {
    // GPU-built nodes are not copied: their buffer must allow texel views, and hold the nodes claimed.
    TestMesh mesh = test::makeRandomTriangles(64, 0.1f, 3);
    test::TestBvh bvh = test::buildMedianBvh(mesh, 1);
    GpuSceneGeometry scene = GpuSceneGeometry::upload(ctx(), mesh.positions, mesh.triangles);
    Buffer prims(ctx(), bvh.primIndices.size() * 4, MemoryUsage::DeviceLocal, "test/view-prims");
    prims.upload(bvh.primIndices);
    const uint64_t nodeBytes = bvh.nodes.size() * sizeof(gpu::BvhNode);
    Buffer plain(ctx(), nodeBytes, MemoryUsage::DeviceLocal, "test/plain-nodes");
    Buffer small(ctx(), nodeBytes - sizeof(gpu::BvhNode), MemoryUsage::DeviceLocal, "test/small-nodes",
                 VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
    TraceGatherPass gather(ctx());
    CommandRecorder rec(ctx());
    for (const Buffer* nodes : {&plain, &small}) {
        TraceGpuBvh gpuBvh{scene.texels.set(), scene.triangleCount, nodes,
                           static_cast<uint32_t>(bvh.nodes.size()), prims.address(), 64};
        EXPECT_THROW(TraceGeometry(ctx(), rec, gather, gpuBvh), std::invalid_argument) << nodes->name();
    }
    rec.submitAndWait();
}

TEST_F(TraceRobustnessTest, LoopLimiterEndingATraversalIsCounted) {
    // 40000 triangles whose boxes all contain the ray's path but which it misses, and one it hits behind
    // them: about 80000 loop iterations for one ray, more than lavapipe's 65535.
    TestMesh mesh;
    for (uint32_t k = 0; k < 40000; ++k) {
        float z = 1.0f + static_cast<float>(k) * 1e-3f;
        uint32_t b = static_cast<uint32_t>(mesh.positions.size());
        mesh.positions.insert(mesh.positions.end(), {{0, 0, z}, {1, 0, z}, {0, 1, z}});
        mesh.triangles.push_back({b, b + 1, b + 2});
    }
    uint32_t b = static_cast<uint32_t>(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), {{-1, -1, 50}, {3, -1, 50}, {-1, 3, 50}});
    mesh.triangles.push_back({b, b + 1, b + 2});
    test::TestBvh bvh = test::buildMedianBvh(mesh, 1);
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, bvh);
    std::vector<gpu::Ray> rays = {{glm::vec4(0.9f, 0.9f, 0.0f, 0.0f), glm::vec4(0, 0, 1, kInf)}};
    TracePassOptions options;
    options.stackEntries = std::max(kDefaultTraceStackEntries, geometry.stackEntries());
    options.statistics = true;
    test::GpuTraceResult got = test::traceClosestOnGpu(ctx(), geometry, rays, options);
    bool lavapipe = ctx().info().driverName.find("llvmpipe") != std::string::npos ||
                    ctx().info().name.find("llvmpipe") != std::string::npos;
    if (got.truncated == 0) {
        EXPECT_FALSE(lavapipe) << "lavapipe finished a traversal of " << got.rayStats[0].iterations
                               << " iterations";
        EXPECT_EQ(got.hits[0].triangle, 40000u);
        EXPECT_GT(got.rayStats[0].iterations, 65535u);
    } else {
        EXPECT_TRUE(lavapipe) << "a traversal ended early on " << ctx().info().name;
        EXPECT_EQ(got.truncated, 1u);
        EXPECT_LE(got.rayStats[0].iterations, 65535u);
    }
}

TEST_F(TraceRobustnessTest, AlphaHookDecidesMaskedTrianglesOnly) {
    TestMesh mesh = test::makeRandomTriangles(2000, 0.1f, 17);
    std::vector<uint32_t> flags(mesh.triangles.size(), 0);
    for (size_t i = 0; i < flags.size(); i += 2) flags[i] = gpu::kTraceTriangleAlphaMasked;
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, test::buildMedianBvh(mesh, 2), flags);
    std::vector<gpu::Ray> rays = test::makeRandomRays(3000, glm::vec3(-0.2f), glm::vec3(1.2f), 8);
    trace::AlphaMask alpha{flags, [](uint32_t, glm::vec2 b) { return b.x < 0.5f; }};
    std::vector<gpu::Hit> want = test::bruteForceClosestAll(mesh, rays, &alpha);

    uint32_t n = static_cast<uint32_t>(rays.size());
    RayBuffer rayBuffer(ctx(), n, "test/alpha-rays");
    rayBuffer.upload(rays);
    Buffer hits(ctx(), n * sizeof(gpu::Hit), MemoryUsage::DeviceLocal, "test/alpha-hits");
    Buffer occluders(ctx(), n * 4, MemoryUsage::DeviceLocal, "test/alpha-occluders");
    TraceKernelPass closest(ctx(), "trace/test_trace_alpha_closest", sizeof(gpu::Hit), {});
    TraceKernelPass any(ctx(), "trace/test_trace_alpha_any", 4, {});
    CommandRecorder rec(ctx());
    closest.record(rec, geometry.view(), TraceLaunch{&rayBuffer, &hits, n}, "test/alpha-closest");
    any.record(rec, geometry.view(), TraceLaunch{&rayBuffer, &occluders, n}, "test/alpha-any");
    rec.submitAndWait();
    std::vector<gpu::Hit> got = hits.download<gpu::Hit>(n);
    EXPECT_EQ(test::describeHitMismatches(got, want, rays), "");
    std::vector<uint32_t> occ = occluders.download<uint32_t>(n);
    // The hook matters: without it (the ordinary kernel) some rays stop at a masked triangle instead.
    std::vector<gpu::Hit> opaque = test::traceClosestOnGpu(ctx(), geometry, rays).hits;
    uint32_t changed = 0;
    for (uint32_t i = 0; i < n; ++i) {
        EXPECT_EQ(occ[i] != gpu::kHitMiss, want[i].triangle != gpu::kHitMiss) << "ray " << i;
        if (occ[i] != gpu::kHitMiss && flags[occ[i]]) {
            // An accepted masked occluder: its hit has b1 < 0.5.
            gpu::Ray r = rays[i];
            const glm::uvec3& t = mesh.triangles[occ[i]];
            float tHit;
            glm::vec2 bary;
            ASSERT_TRUE(trace::intersectTriangle(trace::shearRay(r), mesh.positions[t.x], mesh.positions[t.y],
                                                 mesh.positions[t.z], kInf, tHit, bary));
            EXPECT_LT(bary.x, 0.5f);
        }
        changed += opaque[i].triangle != got[i].triangle;
    }
    EXPECT_GT(changed, 20u);
}

TEST_F(TraceRobustnessTest, StatisticsCountWithoutChangingResults) {
    TestMesh mesh = test::makeRandomTriangles(5000, 0.05f, 4);
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, test::buildMedianBvh(mesh, 2));
    std::vector<gpu::Ray> rays = test::makeRandomRays(4099, glm::vec3(0.0f), glm::vec3(1.0f), 12);
    TracePassOptions withStats;
    withStats.statistics = true;
    test::GpuTraceResult plain = test::traceClosestOnGpu(ctx(), geometry, rays);
    test::GpuTraceResult counted = test::traceClosestOnGpu(ctx(), geometry, rays, withStats);
    EXPECT_EQ(test::describeHitMismatches(counted.hits, plain.hits, rays), "");
    uint32_t subgroup = ctx().subgroupSize();
    ASSERT_EQ(counted.groupStats.size(), (rays.size() + subgroup - 1) / subgroup);
    uint64_t rayIterations = 0, laneSlots = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        const gpu::TraceRayStats& s = counted.rayStats[i];
        EXPECT_GE(s.nodesVisited, 1u);  // the root, at least
        EXPECT_EQ(s.iterations, s.nodesVisited + s.trianglesTested) << "ray " << i;
        if (plain.hits[i].triangle != gpu::kHitMiss) {
            EXPECT_GE(s.trianglesTested, 1u);
        }
        rayIterations += s.iterations;
    }
    for (const gpu::TraceGroupStats& g : counted.groupStats) {
        EXPECT_LE(g.nodeActiveLanes, uint64_t{g.nodeIterations} * subgroup);
        EXPECT_LE(g.leafActiveLanes, uint64_t{g.leafIterations} * subgroup);
        laneSlots += g.nodeActiveLanes + g.leafActiveLanes;
    }
    // Every active lane in every counted iteration is one ray's iteration: the two totals agree.
    EXPECT_EQ(laneSlots, rayIterations);
    trace::TraceStatsSummary summary =
        trace::summarizeTraceStats(counted.rayStats, counted.groupStats, subgroup);
    EXPECT_GT(summary.utilization, 0.1);
    EXPECT_LE(summary.utilization, 1.0);
}

TEST_F(TraceRobustnessTest, RayCountFromTheGpuLimitsTheRaysTraced) {
    TestMesh mesh = test::makeRandomTriangles(500, 0.1f, 6);
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, test::buildMedianBvh(mesh, 2));
    std::vector<gpu::Ray> rays = test::makeRandomRays(300, glm::vec3(0.0f), glm::vec3(1.0f), 13);
    RayBuffer rayBuffer(ctx(), static_cast<uint32_t>(rays.size()), "test/queue-rays");
    rayBuffer.upload(rays);
    Buffer hits(ctx(), rays.size() * sizeof(gpu::Hit), MemoryUsage::DeviceLocal, "test/queue-hits");
    Buffer count(ctx(), 8, MemoryUsage::DeviceLocal, "test/queue-count");
    count.upload(std::vector<uint32_t>{0xDEADBEEFu, 123u});
    TraceClosestPass pass(ctx());
    TraceLaunch launch{&rayBuffer, &hits, static_cast<uint32_t>(rays.size())};
    launch.deviceRayCount = &count;
    launch.deviceRayCountOffset = 4;
    CommandRecorder rec(ctx());
    rec.fill(hits, 0x7F7F7F7Fu);
    rec.barrier();
    pass.record(rec, geometry.view(), launch);
    rec.submitAndWait();
    std::vector<gpu::Hit> got = hits.download<gpu::Hit>(rays.size());
    std::vector<gpu::Hit> want = test::bruteForceClosestAll(mesh, rays);
    EXPECT_EQ(test::describeHitMismatches(std::span(got).first(123), std::span(want).first(123), rays), "");
    for (size_t i = 123; i < rays.size(); ++i) EXPECT_EQ(got[i].triangle, 0x7F7F7F7Fu) << "ray " << i;
}

TEST_F(TraceRobustnessTest, RayBuffersRefuseWhatTheyCannotHold) {
    // The texel view bounds a batch: two texels per ray. Refused before any allocation.
    uint64_t tooMany = uint64_t{ctx().info().maxTexelBufferElements} / gpu::kTraceTexelsPerRay + 1;
    if (tooMany <= UINT32_MAX) {
        try {
            RayBuffer huge(ctx(), static_cast<uint32_t>(tooMany), "test/huge-rays");
            ADD_FAILURE() << "a RayBuffer of " << tooMany << " rays was created";
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find("maxTexelBufferElements"), std::string::npos) << e.what();
        }
    }
    std::vector<gpu::Ray> rays = test::makeRandomRays(9, glm::vec3(0.0f), glm::vec3(1.0f), 3);
    RayBuffer small(ctx(), 8, "test/small-rays");
    EXPECT_THROW(small.upload(rays), std::logic_error);
    // A launch of more rays than the buffer holds is refused, not traced past its end.
    TestMesh mesh = test::makeRandomTriangles(20, 0.1f, 4);
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, test::buildMedianBvh(mesh, 2));
    Buffer hits(ctx(), 9 * sizeof(gpu::Hit), MemoryUsage::DeviceLocal, "test/small-hits");
    TraceClosestPass pass(ctx());
    CommandRecorder rec(ctx());
    EXPECT_THROW(pass.record(rec, geometry.view(), TraceLaunch{&small, &hits, 9}), std::logic_error);
}

TEST_F(TraceRobustnessTest, RaysReachTraversalBitForBit) {
    // Denormal, signed-zero and huge components: the texel path must not flush or convert them.
    TestMesh mesh = test::makeRandomTriangles(200, 0.2f, 12);
    TraceGeometry geometry = test::makeGeometry(ctx(), mesh, test::buildMedianBvh(mesh, 2));
    std::vector<gpu::Ray> rays = test::makeRandomRays(64, glm::vec3(-0.1f), glm::vec3(1.1f), 5);
    const float denormal = std::numeric_limits<float>::denorm_min() * 7.0f;
    for (size_t i = 0; i < rays.size(); ++i) {
        gpu::Ray& r = rays[i];
        if (i % 4 == 0) r.directionTMax.x = denormal;
        if (i % 4 == 1) r.directionTMax.y = -0.0f;
        if (i % 4 == 2) r.originTMin.w = denormal;  // tMin
        if (i % 4 == 3) r.directionTMax.w = 1e30f;  // tMax
    }
    std::vector<gpu::Hit> got = test::traceClosestOnGpu(ctx(), geometry, rays).hits;
    EXPECT_EQ(test::describeHitMismatches(got, test::bruteForceClosestAll(mesh, rays), rays), "");
}

TEST_F(TraceRobustnessTest, RayOffsetMatchesTheHostCopy) {
    std::vector<glm::vec4> points;
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    const uint32_t count = 4096;
    for (uint32_t i = 0; i < count; ++i) {
        float scale = std::pow(10.0f, static_cast<float>(i % 9) - 4.0f);  // 1e-4 .. 1e4
        points.emplace_back(scale * glm::vec3(unit(rng), unit(rng), unit(rng)), 0.0f);
    }
    for (uint32_t i = 0; i < count; ++i)
        points.emplace_back(glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)) + glm::vec3(1e-3f)),
                            0.0f);
    Buffer in(ctx(), points.size() * 16, MemoryUsage::DeviceLocal, "test/offset-in");
    in.upload(points);
    Buffer out(ctx(), count * 16, MemoryUsage::DeviceLocal, "test/offset-out");
    ComputePipeline pipeline(ctx(),
                             PipelineDesc{"trace/test_ray_offset", 64, sizeof(gpu::TraceRayOffsetTestPush)});
    CommandRecorder rec(ctx());
    rec.bind(pipeline);
    rec.push(gpu::TraceRayOffsetTestPush{in.address(), out.address(), count, 0});
    rec.dispatchThreads(count);
    rec.submitAndWait();
    std::vector<glm::vec4> got = out.download<glm::vec4>(count);
    for (uint32_t i = 0; i < count; ++i) {
        glm::vec3 p(points[i]), n(points[count + i]);
        glm::vec3 want = trace::offsetRayOrigin(p, n);
        ASSERT_EQ(glm::vec3(got[i]), want) << "point " << i;
        // The point moves to the normal's side, by more than rounding could undo.
        EXPECT_GT(glm::dot(want - p, n), 0.0f) << "point " << i;
    }
}

}  // namespace
}  // namespace rt
