// rendertool-bench sort's sorter configurations (app/bench/bench_sort_configs.h).
#include "app/bench/bench_sort_configs.h"

#include <cstdlib>
#include <stdexcept>

namespace rt::bench {

SortConfig parseSortConfig(const std::string& name) {
    if (name == "off") return {name, std::nullopt};
    size_t dash = name.find('-');
    RaySortSettings s;
    s.mode = parseRaySortMode(name.substr(0, dash));
    while (dash != std::string::npos) {
        const size_t next = name.find('-', dash + 1);
        const std::string part = name.substr(dash + 1, next == std::string::npos ? std::string::npos : next - dash - 1);
        dash = next;
        if (part == "gather") {
            s.orderUse = RayOrderUse::Gather;
            continue;
        }
        if (part.size() < 2) throw std::invalid_argument("sort config '" + name + "': bad part '" + part + "'");
        const auto value = static_cast<uint32_t>(std::stoul(part.substr(1)));
        switch (part[0]) {
            case 'o': s.originBits = value; break;
            case 'd': s.dirBits = value; break;
            case 'p': s.packetSize = value; break;
            default: throw std::invalid_argument("sort config '" + name + "': bad part '" + part + "'");
        }
    }
    validate(s);
    return {name, s};
}

std::vector<SortConfig> sortBenchConfigs(bool quick) {
    std::vector<std::string> names = {"gl", "auto"};
    if (!quick) names = {"gl", "auto", "gl-p64", "gl-p16", "gl-gather", "direct", "morton"};
    if (const char* env = std::getenv("RENDERTOOL_BENCH_SORT_CONFIGS")) {
        names.clear();
        std::string list = env;
        for (size_t start = 0; start < list.size();) {
            size_t end = list.find(',', start);
            if (end == std::string::npos) end = list.size();
            if (end > start && list.substr(start, end - start) != "off") names.push_back(list.substr(start, end - start));
            start = end + 1;
        }
    }
    std::vector<SortConfig> configs = {parseSortConfig("off")};
    for (const std::string& n : names) configs.push_back(parseSortConfig(n));
    return configs;
}

}  // namespace rt::bench
