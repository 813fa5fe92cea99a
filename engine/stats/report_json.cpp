#include "engine/stats/report_json.h"

#include <cmath>

namespace rt {

nlohmann::json stageTimesToJson(const StageTimes& times) {
    nlohmann::json stages = nlohmann::json::array();
    for (const StageStat& s : times.stages()) {
        double denominator = times.topLevelTotalMs(s.source);
        stages.push_back({{"name", s.name},
                          {"source", s.source},
                          {"depth", s.depth},
                          {"count", s.count},
                          {"total_ms", s.totalMs},
                          {"share", denominator > 0 ? s.totalMs / denominator : 0.0},
                          {"mean_ms", s.meanMs()},
                          {"min_ms", std::isfinite(s.minMs) ? s.minMs : 0.0},
                          {"max_ms", s.maxMs}});
        if (s.rays > 0) {
            stages.back()["rays"] = s.rays;
            stages.back()["mrays_per_s"] = s.mraysPerSecond();
        }
    }
    return stages;
}

}  // namespace rt
