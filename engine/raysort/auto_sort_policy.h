#pragma once
// How `--sort auto` decides, per bounce and queue, without paying for a sorted trial where none can pay
// (RaySorter::record and batchFinished apply it; tests/unit/test_auto_sort_policy.cpp checks it).
//
// A queue is first traced unsorted for one batch: that costs nothing against --sort off and measures the
// unsorted traversal per ray. A sorted trial is then made only where a sort could pay: where a lower bound
// of the sort's time stays under the largest traversal gain sorting has shown on the device class. Sorting
// has cut lavapipe's traversal time by at most 30 % (diffuse rays in a closed room, docs/raysort.md) and
// Garanzha and Loop report larger gains on GPUs' warps, so the bound is a device setting, 0.35 by default.
// The sort's time is affine in the queue's length (a fixed cost per dispatch plus a per-ray sweep), so one
// measured sort of m rays in c ms bounds the sort of n rays from below by c * min(1, n / m), and several
// measurements by the largest such bound. Before any sort has been measured, only the queue that traced
// longest unsorted is tried: it has the most to gain, and its sort calibrates the bound for the others.
// After a trial the queue keeps whichever was faster per ray: sort plus sorted trace, or unsorted trace.
// A trial costs up to the sort's time (30-50 % of the queue's trace on lavapipe) in one batch, so it is made
// only in renders of at least kAutoSortMinBatches batches, where that stays within a few per cent of the
// frame: in a 4-batch frame the trials made auto 9-18 % slower than --sort off (docs/comparison.md).
#include <algorithm>
#include <vector>

namespace rt {

struct MeasuredSortCost {
    double rays = 0;
    double ms = 0;
};

// The largest share of a queue's unsorted traversal time that sorting may save on this device.
inline constexpr double kAutoSortMaxTraceGain = 0.35;

inline constexpr uint64_t kAutoSortMinBatches = 8;

// Whether a render of `batches` batches is long enough to pay for auto's trials.
inline bool autoSortTrialsAmortize(uint64_t batches) { return batches >= kAutoSortMinBatches; }

// A lower bound of the time a sort of `rays` rays takes, from earlier sorts of this render (0 without any).
inline double sortCostLowerBound(const std::vector<MeasuredSortCost>& measured, double rays) {
    double bound = 0;
    for (const MeasuredSortCost& m : measured)
        if (m.rays > 0 && m.ms > 0) bound = std::max(bound, m.ms * std::min(1.0, rays / m.rays));
    return bound;
}

// Whether a sorted trial of a queue of `rays` rays whose unsorted traversal takes `unsortedMsPerRay` could
// pay, given the sorts measured so far.
inline bool sortTrialCouldPay(const std::vector<MeasuredSortCost>& measured, double rays, double unsortedMsPerRay,
                              double maxTraceGain = kAutoSortMaxTraceGain) {
    if (!(rays > 0) || !(unsortedMsPerRay > 0)) return false;
    return sortCostLowerBound(measured, rays) < maxTraceGain * unsortedMsPerRay * rays;
}

// After a trial: sort when the sort and the sorted trace together took less time per ray than the unsorted
// trace.
inline bool sortPaid(double sortMs, double sortedTraceMs, double sortedRays, double unsortedTraceMs,
                     double unsortedRays) {
    if (!(sortedRays > 0) || !(unsortedRays > 0)) return false;
    return (sortMs + sortedTraceMs) / sortedRays < unsortedTraceMs / unsortedRays;
}

}  // namespace rt
