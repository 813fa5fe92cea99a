#pragma once
// parse -> RenderJob -> run -> report: everything main() does between parsing and printing.
#include <string>
#include <utility>
#include <vector>

#include "app/cli_options.h"
#include "engine/io/exr_image.h"
#include "engine/stats/stage_times.h"

namespace rt {

class Context;

struct RenderResult {
    RgbaImage image;
    StageTimes times;
    std::vector<std::pair<std::string, double>> counters;  // e.g. bvh/nodes, frame/primary_rays
    std::vector<ExrLayer> layers;                          // AOVs (albedo, normal, depth), written beside the beauty
    ExrMetadata extraMetadata;  // what the renderer adds (spp, max depth, seed, render time, rays traced); a key
                                // "spp" is written as the EXR attribute rendertool/render/spp
};

// Runs the job on `ctx`: the scene (default: the built-in Cornell box) through the wavefront path tracer
// (GPU BVH build, then batches of paths: engine/render/wavefront_renderer.h), the preview renderer
// (--renderer preview: primary rays and eye-light shading, a diagnostic) or the analytic test image
// (--test-pattern). With warm-up on, a tiny unmeasured run first lets the driver compile every shader
// (lavapipe compiles at first dispatch), and that cost is reported as the host stage setup/first-use.
RenderResult runRenderJob(const Context& ctx, const CliOptions& options);

void printDeviceList();
// The full JSON report: tool, version, commit, device, driver, options, stages, wall clock.
std::string timingsJson(const Context& ctx, const CliOptions& options, const RenderResult& result, double wallMs);

}  // namespace rt
