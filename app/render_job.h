#pragma once
// parse -> RenderJob -> run -> report: everything main() does between parsing and printing.
#include <string>

#include "app/cli_options.h"
#include "engine/io/exr_image.h"
#include "engine/stats/stage_times.h"

namespace rt {

class Context;

struct RenderResult {
    RgbaImage image;
    StageTimes times;
};

// Runs the default job (the test image, until the path tracer exists) on `ctx`. With warm-up on, a tiny
// unmeasured run first lets the driver compile every shader (lavapipe compiles at first dispatch), and
// that cost is reported as the host stage setup/first-use.
RenderResult runRenderJob(const Context& ctx, const CliOptions& options);

void printDeviceList();
// The full JSON report: tool, version, commit, device, driver, options, stages, wall clock.
std::string timingsJson(const Context& ctx, const CliOptions& options, const StageTimes& times, double wallMs);

}  // namespace rt
