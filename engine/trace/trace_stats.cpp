#include "engine/trace/trace_stats.h"

#include <algorithm>

namespace rt::trace {

TraceStatsSummary summarizeTraceStats(std::span<const gpu::TraceRayStats> rays,
                                      std::span<const gpu::TraceGroupStats> groups, uint32_t subgroupSize) {
    TraceStatsSummary s;
    s.rays = rays.size();
    uint64_t nodes = 0, triangles = 0;
    for (const gpu::TraceRayStats& r : rays) {
        nodes += r.nodesVisited;
        triangles += r.trianglesTested;
    }
    uint64_t nodeIter = 0, nodeLanes = 0, leafIter = 0, leafLanes = 0;
    for (const gpu::TraceGroupStats& g : groups) {
        nodeIter += g.nodeIterations;
        nodeLanes += g.nodeActiveLanes;
        leafIter += g.leafIterations;
        leafLanes += g.leafActiveLanes;
        s.maxSubgroupIterations = std::max(s.maxSubgroupIterations, g.nodeIterations + g.leafIterations);
    }
    auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
    s.nodesPerRay = ratio(double(nodes), double(s.rays));
    s.trianglesPerRay = ratio(double(triangles), double(s.rays));
    s.nodeLoopUtilization = ratio(double(nodeLanes), double(nodeIter) * subgroupSize);
    s.leafLoopUtilization = ratio(double(leafLanes), double(leafIter) * subgroupSize);
    s.utilization = ratio(double(nodeLanes + leafLanes), double(nodeIter + leafIter) * subgroupSize);
    return s;
}

}  // namespace rt::trace
