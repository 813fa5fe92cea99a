#include "trace_test_gpu.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/passes/trace_any_pass.h"
#include "engine/passes/trace_closest_pass.h"
#include "engine/trace/ray_buffer.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt::test {
namespace {
template <class Pass>
GpuTraceResult traceOnGpu(const Context& ctx, const TraceGeometry& geometry, std::span<const gpu::Ray> rays,
                          const TracePassOptions& options, uint32_t resultBytes) {
    Pass pass(ctx, options);
    uint32_t n = static_cast<uint32_t>(rays.size());
    RayBuffer rayBuffer(ctx, n, "test/trace-rays");
    rayBuffer.upload(rays);
    Buffer results(ctx, uint64_t{n} * resultBytes, MemoryUsage::DeviceLocal, "test/trace-results");
    Buffer truncated(ctx, 4, MemoryUsage::DeviceLocal, "test/trace-truncated");
    Buffer rayStats, groupStats;
    TraceLaunch launch{&rayBuffer, &results, n};
    launch.truncated = &truncated;
    uint32_t groups = traceGroupStatsCount(ctx, n);
    if (options.statistics) {
        rayStats =
            Buffer(ctx, uint64_t{n} * sizeof(gpu::TraceRayStats), MemoryUsage::DeviceLocal, "test/ray-stats");
        groupStats = Buffer(ctx, uint64_t{groups} * sizeof(gpu::TraceGroupStats), MemoryUsage::DeviceLocal,
                            "test/group-stats");
        launch.rayStats = &rayStats;
        launch.groupStats = &groupStats;
    }
    CommandRecorder rec(ctx);
    rec.fill(truncated, 0);
    if (options.statistics) rec.fill(groupStats, 0);
    rec.barrier();
    pass.record(rec, geometry.view(), launch);
    rec.submitAndWait();
    GpuTraceResult out;
    if (resultBytes == sizeof(gpu::Hit))
        out.hits = results.download<gpu::Hit>(n);
    else
        out.occluders = results.download<uint32_t>(n);
    out.truncated = truncated.download<uint32_t>(1)[0];
    if (options.statistics) {
        out.rayStats = rayStats.download<gpu::TraceRayStats>(n);
        out.groupStats = groupStats.download<gpu::TraceGroupStats>(groups);
    }
    return out;
}
}  // namespace

GpuTraceResult traceClosestOnGpu(const Context& ctx, const TraceGeometry& geometry,
                                 std::span<const gpu::Ray> rays, const TracePassOptions& options) {
    return traceOnGpu<TraceClosestPass>(ctx, geometry, rays, options, sizeof(gpu::Hit));
}

GpuTraceResult traceAnyOnGpu(const Context& ctx, const TraceGeometry& geometry,
                             std::span<const gpu::Ray> rays, const TracePassOptions& options) {
    return traceOnGpu<TraceAnyPass>(ctx, geometry, rays, options, sizeof(uint32_t));
}

TraceGeometry makeGeometry(const Context& ctx, const TestMesh& mesh, const TestBvh& bvh,
                           std::span<const uint32_t> flags) {
    return TraceGeometry(ctx, mesh.positions, mesh.triangles, TraceHostBvh{bvh.nodes, bvh.primIndices},
                         flags);
}

std::vector<gpu::Hit> bruteForceClosestAll(const TestMesh& mesh, std::span<const gpu::Ray> rays,
                                           const trace::AlphaMask* alpha) {
    std::vector<gpu::Hit> hits;
    hits.reserve(rays.size());
    for (const gpu::Ray& r : rays) hits.push_back(trace::bruteForceClosest(mesh.view(), r, alpha));
    return hits;
}

std::string describeHitMismatches(std::span<const gpu::Hit> got, std::span<const gpu::Hit> want,
                                  std::span<const gpu::Ray> rays, float relTolerance, size_t maxListed) {
    std::ostringstream out;
    size_t count = 0;
    for (size_t i = 0; i < got.size(); ++i) {
        const gpu::Hit &g = got[i], &w = want[i];
        bool gHit = g.triangle != gpu::kHitMiss, wHit = w.triangle != gpu::kHitMiss;
        bool closeT = std::fabs(g.t - w.t) <= relTolerance * std::max(1.0f, std::fabs(w.t));
        bool ok = gHit == wHit && (!gHit || closeT);
        if (ok && gHit && g.triangle == w.triangle) ok = g.t == w.t && g.barycentrics == w.barycentrics;
        if (ok) continue;
        if (++count > maxListed) continue;
        const gpu::Ray& r = rays[i];
        out << "ray " << i << " (o " << r.originTMin.x << " " << r.originTMin.y << " " << r.originTMin.z
            << ", d " << r.directionTMax.x << " " << r.directionTMax.y << " " << r.directionTMax.z << ", t "
            << r.originTMin.w << ".." << r.directionTMax.w << "): got triangle "
            << static_cast<int64_t>(g.triangle == gpu::kHitMiss ? -1 : g.triangle) << " t " << g.t
            << ", want " << static_cast<int64_t>(w.triangle == gpu::kHitMiss ? -1 : w.triangle) << " t "
            << w.t << "\n";
    }
    if (count > maxListed) out << "... " << count - maxListed << " more\n";
    if (count) out << count << " of " << got.size() << " rays disagree\n";
    return out.str();
}

}  // namespace rt::test
