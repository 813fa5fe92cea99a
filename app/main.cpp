// rendertool: parse -> render job -> EXR (+ PNG preview) + stage report. One catch turns any failure into one
// sentence; Ctrl-C or SIGTERM during the run becomes "interrupted" and exit 128 + the signal, with no output.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "app/cli_options.h"
#include "app/interrupt.h"
#include "app/render_job.h"
#include "app/version.h"
#include "engine/io/atomic_file.h"
#include "engine/io/exr_image.h"
#include "engine/io/png_preview.h"
#include "engine/render/interrupted.h"
#include "engine/vk/context.h"

namespace {

// The EXR's string attributes: who made it, on what, with which options and timings, and what the renderer
// itself reports about the run (rendertool/render/...).
rt::ExrMetadata exrMetadata(const rt::Context& ctx, const rt::CliOptions& options, const rt::RenderResult& result,
                            const std::string& json) {
    rt::ExrMetadata metadata = {
        {"rendertool/version", rt::versionString()},
        {"rendertool/device", ctx.info().name},
        {"rendertool/driver", ctx.info().driverName + " " + ctx.info().driverInfo},
        {"rendertool/timings", json},
    };
    for (const auto& [key, value] : options.describe()) metadata.emplace_back("rendertool/option/" + key, value);
    for (const auto& [key, value] : result.extraMetadata) metadata.emplace_back("rendertool/render/" + key, value);
    return metadata;
}

// An --aov the renderer did not produce is said once, rather than silently missing from the EXR.
void warnAboutMissingLayers(const rt::CliOptions& options, const rt::RenderResult& result) {
    for (const std::string& aov : options.aovs) {
        bool present = false;
        for (const rt::ExrLayer& layer : result.layers) present |= layer.name == aov;
        if (!present)
            std::fprintf(stderr, "rendertool: warning: --aov %s: this render produced no %s layer; the EXR has none\n",
                         aov.c_str(), aov.c_str());
    }
}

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
    // The last check before anything is written: a stop requested during the last batch (or during a render
    // that does not poll) still leaves no file. Once writing starts it finishes; it takes milliseconds.
    rt::throwIfInterrupted();
    double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    std::string json = rt::timingsJson(ctx, options, result, wallMs);
    warnAboutMissingLayers(options, result);
    rt::writeExr(options.outputPath, result.image, options.halfFloat ? rt::ExrPixelType::Half : rt::ExrPixelType::Float,
                 exrMetadata(ctx, options, result, json), result.layers);
    if (!options.previewPath.empty()) rt::writePreviewPng(options.previewPath, result.image, options.exposureEv);

    if (!options.quiet) {
        std::printf("device: %s (%s %s)\n", ctx.info().name.c_str(), ctx.info().driverName.c_str(),
                    ctx.info().driverInfo.c_str());
        std::printf("%s", rt::formatStageTable(result.times, wallMs).c_str());
        std::printf("wrote %s (%dx%d)\n", options.outputPath.c_str(), result.image.width, result.image.height);
        if (!options.previewPath.empty()) std::printf("wrote %s\n", options.previewPath.c_str());
    }
    if (options.timingsJsonPath == "-") {
        std::printf("%s\n", json.c_str());
    } else if (!options.timingsJsonPath.empty()) {
        rt::replaceFileAtomically(options.timingsJsonPath, [&](const std::filesystem::path& tmp) {
            std::ofstream out(tmp);
            out << json << "\n";
            out.close();
            if (!out) throw std::runtime_error("the write failed");
        });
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
    // First of all, so a Ctrl-C at any point of the run is a clean stop rather than the default kill.
    rt::InterruptGuard interruptGuard;
    rt::CliOptions options;
    rt::CliParseResult parsed = rt::parseCommandLine(argc, argv, options);
    if (parsed.exitNow) return parsed.exitCode;
    try {
        return run(options);
    } catch (const rt::Interrupted&) {
        std::fprintf(stderr, "rendertool: interrupted; no output written\n");
        const int signalNumber = rt::InterruptGuard::signalReceived();
        return 128 + (signalNumber != 0 ? signalNumber : SIGINT);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "rendertool: error: %s\n", e.what());
        return 1;
    }
}
