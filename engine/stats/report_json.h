#pragma once
// The machine-readable twin of the stage table: batch scripts read this, never the text table.
#include <nlohmann/json.hpp>

#include "engine/stats/stage_times.h"

namespace rt {

nlohmann::json stageTimesToJson(const StageTimes& times);

}  // namespace rt
