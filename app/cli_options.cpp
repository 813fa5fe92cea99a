#include "app/cli_options.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/version.h"
#include "engine/io/exr_image.h"

namespace rt {

std::string versionString() { return std::string("rendertool ") + RT_VERSION + " (commit " + RT_GIT_COMMIT + ")"; }

std::vector<std::pair<std::string, std::string>> CliOptions::describe() const {
    return {
        {"scene", scenePath.empty() ? "(default job)" : scenePath},
        {"width", std::to_string(width)},
        {"height", std::to_string(height)},
        {"spp", std::to_string(samplesPerPixel)},
        {"seed", std::to_string(seed)},
        {"output", outputPath},
        {"half", halfFloat ? "true" : "false"},
        {"device", device.empty() ? "(best)" : device},
        {"validation", validation ? "true" : "false"},
        {"pipeline_cache", noPipelineCache ? "off" : "on"},
        {"warmup", noWarmup ? "off" : "on"},
    };
}

CliParseResult parseCommandLine(int argc, char** argv, CliOptions& o) {
    CLI::App app{"rendertool: a wavefront path tracer on Vulkan compute, with a GPU-built BVH and ray sorting.",
                 "rendertool"};
    app.option_defaults()->always_capture_default();
    app.set_version_flag("--version", versionString(), "Print the version and git commit, then exit");
    app.get_formatter()->column_width(36);

    const std::string scene = "Scene", rendering = "Rendering", output = "Output", device = "Device",
                      diagnostics = "Diagnostics";
    app.add_option("--scene,scene", o.scenePath, "glTF 2.0 scene (.gltf or .glb); without one, the default job runs")
        ->group(scene)
        ->check(CLI::ExistingFile);

    app.add_option("--width", o.width, "Image width in pixels")->group(rendering)->check(CLI::Range(1u, 16384u));
    app.add_option("--height", o.height, "Image height in pixels")->group(rendering)->check(CLI::Range(1u, 16384u));
    app.add_option("--spp", o.samplesPerPixel, "Samples per pixel")->group(rendering)->check(CLI::Range(1u, 65536u));
    app.add_option("--seed", o.seed, "Random seed; the same seed gives the same image")->group(rendering);

    app.add_option("-o,--output", o.outputPath, "Output OpenEXR file (written to a temporary file, then renamed)")
        ->group(output);
    app.add_flag("--half", o.halfFloat, "Write half-float channels instead of 32-bit float")->group(output);
    app.add_option("--timings-json", o.timingsJsonPath, "Write stage timings as JSON to FILE ('-' for stdout)")
        ->group(output);
    app.add_flag("-q,--quiet", o.quiet, "Print no stage table")->group(output);

    app.add_option("--device", o.device, "Vulkan device: an index from --list-devices or part of its name")
        ->group(device);
    app.add_flag("--list-devices", o.listDevices, "List every Vulkan device and exit")->group(device);
    app.add_flag("--validation", o.validation,
                 "Enable the Khronos validation layer; any message makes the exit status non-zero")
        ->group(device);
    app.add_flag("--no-pipeline-cache", o.noPipelineCache, "Neither read nor write the on-disk pipeline cache")
        ->group(device);

    app.add_flag("--no-warmup", o.noWarmup,
                 "Skip the warm-up run that takes first-use shader compilation out of the stage times")
        ->group(diagnostics);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        std::cout << app.help();
        return {true, 0};
    } catch (const CLI::CallForVersion&) {
        std::cout << versionString() << "\n";
        return {true, 0};
    } catch (const CLI::ParseError& e) {
        std::string message = e.what();
        std::fprintf(stderr, "rendertool: error: %s (see --help)\n", message.c_str());
        return {true, 2};
    }
    if (o.listDevices) return {};
    if (std::string problem = checkOutputPath(o.outputPath); !problem.empty()) {
        std::fprintf(stderr, "rendertool: error: -o,--output: %s\n", problem.c_str());
        return {true, 2};
    }
    if (!o.timingsJsonPath.empty() && o.timingsJsonPath != "-") {
        std::filesystem::path dir = std::filesystem::path(o.timingsJsonPath).parent_path();
        std::error_code ec;
        if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
            std::fprintf(stderr, "rendertool: error: --timings-json: the directory %s does not exist\n",
                         dir.string().c_str());
            return {true, 2};
        }
    }
    return {};
}

}  // namespace rt
