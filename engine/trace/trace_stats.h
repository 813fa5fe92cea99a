#pragma once
// Totals of the trace kernels' statistics (TracePassOptions::statistics): per-ray work and the SIMD
// utilization of the traversal loops, counted with subgroup ballots. These are what ray sorting is meant
// to improve. No Vulkan.
#include <cstdint>
#include <span>

#include "shaders/shared/trace.h"

namespace rt::trace {

struct TraceStatsSummary {
    uint64_t rays = 0;
    double nodesPerRay = 0;      // inner nodes fetched
    double trianglesPerRay = 0;  // triangle tests
    // Active lanes per loop iteration / subgroup size, over all subgroups: 1 = no lane ever idles.
    double nodeLoopUtilization = 0;
    double leafLoopUtilization = 0;
    double utilization = 0;  // both loops together
    // Loop iterations of the busiest subgroup, node and triangle loops together: lavapipe ends every loop
    // of an 8-lane group after 65535 (lib/traverse.glsl), so this shows the margin.
    uint32_t maxSubgroupIterations = 0;
};

TraceStatsSummary summarizeTraceStats(std::span<const gpu::TraceRayStats> rays,
                                      std::span<const gpu::TraceGroupStats> groups, uint32_t subgroupSize);

}  // namespace rt::trace
