#pragma once
// RaySorter's reports (engine/raysort/ray_sorter.h) for the timings JSON and the stage table's printout.
#include <string>
#include <utility>
#include <vector>

#include "engine/raysort/ray_sorter.h"

namespace rt {

// sort/bounceN/{extension,shadow}/{decision,rays,chunks,compression,...}.
std::vector<std::pair<std::string, double>> raySortCounters(const std::vector<RaySortQueueReport>& reports,
                                                           const RaySortSettings& settings);
// One line per sorted or decided queue.
std::string raySortSummary(const std::vector<RaySortQueueReport>& reports, const RaySortSettings& settings);

}  // namespace rt
