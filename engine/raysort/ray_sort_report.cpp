// The ray sorter's per-queue reports as JSON counters and as the run's printout.
#include "engine/raysort/ray_sort_report.h"

#include <cstdio>

namespace rt {

std::vector<std::pair<std::string, double>> raySortCounters(const std::vector<RaySortQueueReport>& reports,
                                                           const RaySortSettings& settings) {
    std::vector<std::pair<std::string, double>> out;
    for (const RaySortQueueReport& r : reports) {
        const std::string prefix =
            "sort/bounce" + std::to_string(r.bounce) + (r.shadow ? "/shadow" : "/extension");
        out.emplace_back(prefix + "/decision", r.decision ? 1.0 : 0.0);
        if (settings.mode == RaySortMode::Auto) out.emplace_back(prefix + "/decided", r.decided ? 1.0 : 0.0);
        out.emplace_back(prefix + "/rays", double(r.rays));
        out.emplace_back(prefix + "/sorted_batches", double(r.sortedBatches));
        if (r.sortedBatches == 0) continue;
        out.emplace_back(prefix + "/chunks", double(r.chunks));
        out.emplace_back(prefix + "/compression", r.compressionRatio());
        if (settings.packetSize > 0) out.emplace_back(prefix + "/packets", double(r.packets));
        if (r.timedSortedRays > 0) {
            out.emplace_back(prefix + "/sort_ns_per_ray", 1e6 * r.sortMs / double(r.timedSortedRays));
            out.emplace_back(prefix + "/sorted_trace_ns_per_ray",
                             1e6 * r.sortedTraceMs / double(r.timedSortedRays));
        }
        if (r.timedUnsortedRays > 0)
            out.emplace_back(prefix + "/unsorted_trace_ns_per_ray",
                             1e6 * r.unsortedTraceMs / double(r.timedUnsortedRays));
    }
    return out;
}

std::string raySortSummary(const std::vector<RaySortQueueReport>& reports, const RaySortSettings& settings) {
    std::string text;
    char line[256];
    for (const RaySortQueueReport& r : reports) {
        if (r.sortedBatches == 0 && !r.decided) continue;
        const char* decision = settings.mode != RaySortMode::Auto ? (r.decision ? "sorted" : "kept")
                               : r.decided ? (r.decision ? "auto: sort" : "auto: keep")
                                           : "auto: undecided";
        std::snprintf(line, sizeof line, "  bounce %u %-9s %-15s %llu rays, compression %.2f", r.bounce,
                      r.shadow ? "shadow" : "extension", decision, static_cast<unsigned long long>(r.rays),
                      r.compressionRatio());
        text += line;
        if (r.timedSortedRays > 0 && r.timedUnsortedRays > 0) {
            const double sorted = (r.sortMs + r.sortedTraceMs) / double(r.timedSortedRays);
            const double unsorted = r.unsortedTraceMs / double(r.timedUnsortedRays);
            std::snprintf(line, sizeof line,
                          ", sort + sorted trace %.1f ns/ray vs unsorted trace %.1f (x%.2f)", 1e6 * sorted,
                          1e6 * unsorted, sorted / unsorted);
            text += line;
        }
        text += "\n";
    }
    return text;
}

}  // namespace rt
