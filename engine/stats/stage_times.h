#pragma once
// Per-stage timing statistics, filled from GPU timestamps (GpuProfiler) and host clocks, in the order the
// stages first appeared. No Vulkan here: reports and tests use it without a device.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace rt {

struct StageStat {
    std::string name;         // hierarchical, e.g. "bvh/morton" or "pt/bounce2/extend"
    std::string source;       // "gpu" (timestamps) or "host" (wall clock)
    int depth = 0;            // nesting depth of the scope; shares are computed over depth 0
    uint64_t count = 0;
    double totalMs = 0;
    double minMs = std::numeric_limits<double>::infinity();
    double maxMs = 0;
    uint64_t rays = 0;        // rays the stage traced (trace stages), for its Mrays/s; 0 = not a trace stage
    double meanMs() const { return count ? totalMs / static_cast<double>(count) : 0; }
    double mraysPerSecond() const { return rays && totalMs > 0 ? static_cast<double>(rays) / (totalMs * 1e3) : 0; }
};

class StageTimes {
public:
    void add(const std::string& name, double elapsedMs, const std::string& source = "gpu", int depth = 0);
    void merge(const StageTimes& other);
    const std::vector<StageStat>& stages() const { return stages_; }
    const StageStat* find(const std::string& name) const;
    // Adds `rays` to the stage's ray count (the stage must exist; otherwise nothing happens).
    void addRays(const std::string& name, uint64_t rays, const std::string& source = "gpu");
    // Appends, under `totalPrefix`, one stage per stage name that occurs below several `levelPrefix`N
    // scopes (e.g. pt/bounce0/extend, pt/bounce1/extend -> pt/total/extend): the sums of their counts,
    // times and rays, with min and max over all of them. Returns the number of stages added.
    size_t addTotalsOver(const std::string& levelPrefix, const std::string& totalPrefix);
    // Sum of the top-level scopes of one source: the denominator of each stage's share.
    double topLevelTotalMs(const std::string& source = "gpu") const;
    bool empty() const { return stages_.empty(); }

private:
    std::vector<StageStat> stages_;
};

// The stage table printed after a run: count, total, share of the top-level total, mean/min/max.
std::string formatStageTable(const StageTimes& times, double wallMs);

}  // namespace rt
