#pragma once
// The sorter configurations rendertool-bench sort renders the path tracer with, by name.
#include <optional>
#include <string>
#include <vector>

#include "engine/raysort/ray_sorter.h"

namespace rt::bench {

// The sorter configurations the path tracer is rendered with; `settings` empty: no sorter (the baseline).
struct SortConfig {
    std::string name;
    std::optional<RaySortSettings> settings;
};

// A configuration by name: "off", or a --sort mode followed by any of -o<origin bits>, -d<dir bits>,
// -p<packet size>, -gather (e.g. "gl-o3-d1-p64"); what is not named is RaySortSettings' default. Throws
// std::invalid_argument for a bad name.
SortConfig parseSortConfig(const std::string& name);
// $RENDERTOOL_BENCH_SORT_CONFIGS (comma-separated names; "off" is always first, the baseline), else the modes
// with their defaults and, without --quick, the other ways of using the order.
std::vector<SortConfig> sortBenchConfigs(bool quick);

}  // namespace rt::bench
