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
        it->rays += s.rays;
        it->minMs = std::min(it->minMs, s.minMs);
        it->maxMs = std::max(it->maxMs, s.maxMs);
    }
}

void StageTimes::addRays(const std::string& name, uint64_t rays, const std::string& source) {
    for (StageStat& s : stages_)
        if (s.name == name && s.source == source) s.rays += rays;
}

size_t StageTimes::addTotalsOver(const std::string& levelPrefix, const std::string& totalPrefix) {
    std::vector<StageStat> totals;
    for (const StageStat& s : stages_) {
        if (s.name.compare(0, levelPrefix.size(), levelPrefix) != 0) continue;
        const size_t slash = s.name.find('/', levelPrefix.size());
        if (slash == std::string::npos) continue;  // the level scope itself (pt/bounce3)
        const std::string level = s.name.substr(levelPrefix.size(), slash - levelPrefix.size());
        if (level.empty() || level.find_first_not_of("0123456789") != std::string::npos) continue;
        const std::string name = totalPrefix + s.name.substr(slash);
        auto it = std::find_if(totals.begin(), totals.end(), [&](const StageStat& t) { return t.name == name; });
        if (it == totals.end()) {
            StageStat t{name, s.source, s.depth};
            totals.push_back(t);
            it = std::prev(totals.end());
        }
        it->count += s.count;
        it->totalMs += s.totalMs;
        it->rays += s.rays;
        it->minMs = std::min(it->minMs, s.minMs);
        it->maxMs = std::max(it->maxMs, s.maxMs);
    }
    if (totals.empty()) return 0;
    // The parent row, so the table shows the totals as one group.
    StageStat parent{totalPrefix, totals.front().source, totals.front().depth - 1};
    for (const StageStat& t : totals) {
        if (t.depth != totals.front().depth) continue;
        parent.count = std::max(parent.count, t.count);
        parent.totalMs += t.totalMs;
    }
    parent.minMs = parent.maxMs = 0;
    stages_.push_back(parent);
    stages_.insert(stages_.end(), totals.begin(), totals.end());
    return totals.size() + 1;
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
    bool anyRays = false;
    for (const StageStat& s : times.stages()) {
        nameWidth = std::max(nameWidth, s.name.size() + 2 * s.depth + 2);
        anyRays = anyRays || s.rays > 0;
    }
    std::snprintf(line, sizeof line, "%-*s %5s %6s %10s %7s %9s %9s %9s%s\n", static_cast<int>(nameWidth), "stage",
                  "src", "count", "total ms", "share", "mean ms", "min ms", "max ms",
                  anyRays ? "       rays  Mrays/s" : "");
    out += line;
    for (const StageStat& s : times.stages()) {
        double denominator = times.topLevelTotalMs(s.source);
        double share = denominator > 0 ? 100.0 * s.totalMs / denominator : 0;
        std::string indented = std::string(2 * static_cast<size_t>(s.depth), ' ') + s.name;
        std::snprintf(line, sizeof line, "%-*s %5s %6llu %10.3f %6.1f%% %9.3f %9.3f %9.3f",
                      static_cast<int>(nameWidth), indented.c_str(), s.source.c_str(),
                      static_cast<unsigned long long>(s.count), s.totalMs, share, s.meanMs(), s.minMs, s.maxMs);
        out += line;
        if (s.rays > 0) {
            std::snprintf(line, sizeof line, " %10llu %8.3f", static_cast<unsigned long long>(s.rays),
                          s.mraysPerSecond());
            out += line;
        }
        out += "\n";
    }
    std::snprintf(line, sizeof line, "%-*s %5s %6s %10.3f   (GPU top-level total %.3f ms)\n",
                  static_cast<int>(nameWidth), "wall clock, whole run", "host", "1", wallMs,
                  times.topLevelTotalMs("gpu"));
    out += line;
    return out;
}

}  // namespace rt
