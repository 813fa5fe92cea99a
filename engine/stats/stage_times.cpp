#include "engine/stats/stage_times.h"

#include <algorithm>
#include <cstdio>

namespace rt {

void StageTimes::add(const std::string& name, double elapsedMs, const std::string& source, int depth) {
    auto it = std::find_if(stages_.begin(), stages_.end(),
                           [&](const StageStat& s) { return s.name == name && s.source == source; });
    if (it == stages_.end()) {
        stages_.push_back(StageStat{name, source, depth});
        it = std::prev(stages_.end());
    }
    it->count += 1;
    it->totalMs += elapsedMs;
    it->minMs = std::min(it->minMs, elapsedMs);
    it->maxMs = std::max(it->maxMs, elapsedMs);
}

void StageTimes::merge(const StageTimes& other) {
    for (const StageStat& s : other.stages_) {
        auto it = std::find_if(stages_.begin(), stages_.end(),
                               [&](const StageStat& t) { return t.name == s.name && t.source == s.source; });
        if (it == stages_.end()) {
            stages_.push_back(s);
            continue;
        }
        it->count += s.count;
        it->totalMs += s.totalMs;
        it->minMs = std::min(it->minMs, s.minMs);
        it->maxMs = std::max(it->maxMs, s.maxMs);
    }
}

const StageStat* StageTimes::find(const std::string& name) const {
    for (const StageStat& s : stages_)
        if (s.name == name) return &s;
    return nullptr;
}

double StageTimes::topLevelTotalMs(const std::string& source) const {
    double total = 0;
    for (const StageStat& s : stages_)
        if (s.depth == 0 && s.source == source) total += s.totalMs;
    return total;
}

std::string formatStageTable(const StageTimes& times, double wallMs) {
    std::string out;
    char line[256];
    size_t nameWidth = 24;
    for (const StageStat& s : times.stages()) nameWidth = std::max(nameWidth, s.name.size() + 2 * s.depth + 2);
    std::snprintf(line, sizeof line, "%-*s %5s %6s %10s %7s %9s %9s %9s\n", static_cast<int>(nameWidth), "stage",
                  "src", "count", "total ms", "share", "mean ms", "min ms", "max ms");
    out += line;
    for (const StageStat& s : times.stages()) {
        double denominator = times.topLevelTotalMs(s.source);
        double share = denominator > 0 ? 100.0 * s.totalMs / denominator : 0;
        std::string indented = std::string(2 * static_cast<size_t>(s.depth), ' ') + s.name;
        std::snprintf(line, sizeof line, "%-*s %5s %6llu %10.3f %6.1f%% %9.3f %9.3f %9.3f\n",
                      static_cast<int>(nameWidth), indented.c_str(), s.source.c_str(),
                      static_cast<unsigned long long>(s.count), s.totalMs, share, s.meanMs(), s.minMs, s.maxMs);
        out += line;
    }
    std::snprintf(line, sizeof line, "%-*s %5s %6s %10.3f   (GPU top-level total %.3f ms)\n",
                  static_cast<int>(nameWidth), "wall clock, whole run", "host", "1", wallMs,
                  times.topLevelTotalMs("gpu"));
    out += line;
    return out;
}

}  // namespace rt
