// rendertool: parse -> render job -> EXR + stage report. One catch turns any failure into one sentence.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "app/cli_options.h"
#include "app/render_job.h"
#include "app/version.h"
#include "engine/io/exr_image.h"
#include "engine/vk/context.h"

namespace {

int run(const rt::CliOptions& options) {
    auto start = std::chrono::steady_clock::now();
    if (options.listDevices) {
        rt::printDeviceList();
        return 0;
    }
    rt::ContextOptions contextOptions;
    contextOptions.deviceSelector = options.device;
    contextOptions.validation = options.validation;
    contextOptions.pipelineCache = !options.noPipelineCache;
    rt::Context ctx(contextOptions);

    rt::RenderResult result = rt::runRenderJob(ctx, options);
    double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    std::string json = rt::timingsJson(ctx, options, result, wallMs);
    rt::ExrMetadata metadata = {
        {"rendertool/version", rt::versionString()},
        {"rendertool/device", ctx.info().name},
        {"rendertool/driver", ctx.info().driverName + " " + ctx.info().driverInfo},
        {"rendertool/timings", json},
    };
    for (const auto& [key, value] : options.describe()) metadata.emplace_back("rendertool/option/" + key, value);
    rt::writeExr(options.outputPath, result.image,
                 options.halfFloat ? rt::ExrPixelType::Half : rt::ExrPixelType::Float, metadata);

    if (!options.quiet) {
        std::printf("device: %s (%s %s)\n", ctx.info().name.c_str(), ctx.info().driverName.c_str(),
                    ctx.info().driverInfo.c_str());
        std::printf("%s", rt::formatStageTable(result.times, wallMs).c_str());
        std::printf("wrote %s (%dx%d)\n", options.outputPath.c_str(), result.image.width, result.image.height);
    }
    if (options.timingsJsonPath == "-") {
        std::printf("%s\n", json.c_str());
    } else if (!options.timingsJsonPath.empty()) {
        std::ofstream out(options.timingsJsonPath);
        out << json << "\n";
        if (!out) throw std::runtime_error("cannot write the timings to " + options.timingsJsonPath);
    }
    if (ctx.validationMessageCount() > 0) {
        std::fprintf(stderr, "rendertool: error: the validation layer reported %llu message(s)\n",
                     static_cast<unsigned long long>(ctx.validationMessageCount()));
        return 3;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    rt::CliOptions options;
    rt::CliParseResult parsed = rt::parseCommandLine(argc, argv, options);
    if (parsed.exitNow) return parsed.exitCode;
    try {
        return run(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "rendertool: error: %s\n", e.what());
        return 1;
    }
}
