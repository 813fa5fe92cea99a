#pragma once
// Helpers for the GPU traversal tests: trace a host ray array with the closest-hit or any-hit pass and
// read everything back, and compare hits with a CPU reference, explaining each disagreement.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/passes/trace_kernel_pass.h"
#include "engine/trace/cpu_trace.h"
#include "engine/trace/trace_geometry.h"
#include "shaders/shared/ray.h"
#include "shaders/shared/trace.h"
#include "tests/support/trace_test_bvh.h"

namespace rt::test {

struct GpuTraceResult {
    std::vector<gpu::Hit> hits;       // closest hit
    std::vector<uint32_t> occluders;  // any hit
    uint32_t truncated = 0;
    std::vector<gpu::TraceRayStats> rayStats;      // with options.statistics
    std::vector<gpu::TraceGroupStats> groupStats;  // with options.statistics
};

GpuTraceResult traceClosestOnGpu(const Context& ctx, const TraceGeometry& geometry,
                                 std::span<const gpu::Ray> rays, const TracePassOptions& options = {});
GpuTraceResult traceAnyOnGpu(const Context& ctx, const TraceGeometry& geometry,
                             std::span<const gpu::Ray> rays, const TracePassOptions& options = {});

// A geometry from a test mesh and tree.
TraceGeometry makeGeometry(const Context& ctx, const TestMesh& mesh, const TestBvh& bvh,
                           std::span<const uint32_t> flags = {});

std::vector<gpu::Hit> bruteForceClosestAll(const TestMesh& mesh, std::span<const gpu::Ray> rays,
                                           const trace::AlphaMask* alpha = nullptr);

// Rays where `got` and `want` disagree: hit versus miss, or different triangles at t differing by more
// than relTolerance * max(1, t) (two triangles hit at the same distance, as through a shared edge, are a
// tie either may win), or the same triangle at a different t. "" when none; else one line per ray, the
// first `maxListed` of them.
std::string describeHitMismatches(std::span<const gpu::Hit> got, std::span<const gpu::Hit> want,
                                  std::span<const gpu::Ray> rays, float relTolerance = 1e-5f,
                                  size_t maxListed = 10);

}  // namespace rt::test
