#include "app/cli_options.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/version.h"
#include "engine/io/exr_image.h"
#include "engine/raysort/ray_sorter.h"
#include "shaders/shared/pt.h"
#include "shaders/shared/raysort.h"

namespace rt {

std::string checkEnvOption(const std::string& value) {
    if (value == "none") return "";
    if (value.size() > 4 && value.substr(value.size() - 4) == ".exr") {
        std::error_code ec;
        return std::filesystem::is_regular_file(value, ec) ? "" : "the environment map " + value + " does not exist";
    }
    return parseRgb(value) ? ""
                           : "'" + value + "' is neither R,G,B (three non-negative numbers), none, nor an .exr file";
}

std::optional<std::array<float, 3>> parseRgb(const std::string& value) {
    std::array<float, 3> rgb{};
    size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        size_t end = value.find(',', start);
        if ((i < 2) != (end != std::string::npos)) return std::nullopt;
        std::string part = value.substr(start, end == std::string::npos ? std::string::npos : end - start);
        try {
            size_t used = 0;
            rgb[i] = std::stof(part, &used);
            if (used != part.size() || !(rgb[i] >= 0.0f) || !std::isfinite(rgb[i])) return std::nullopt;
        } catch (const std::exception&) {
            return std::nullopt;
        }
        start = end + 1;
    }
    return rgb;
}

std::string versionString() { return std::string("rendertool ") + RT_VERSION + " (commit " + RT_GIT_COMMIT + ")"; }

std::string CliOptions::joinedAovs() const {
    std::string joined;
    for (const std::string& aov : aovs) joined += (joined.empty() ? "" : ",") + aov;
    return joined;
}

std::string CliOptions::formattedExposure() const {
    char text[32];
    std::snprintf(text, sizeof text, "%g", exposureEv);
    return text;
}

std::string CliOptions::joinedSortQueues() const {
    std::string joined;
    for (const std::string& queue : sortQueues) joined += (joined.empty() ? "" : ",") + queue;
    return joined;
}

RaySortSettings raySortSettings(const CliOptions& o) {
    RaySortSettings s;
    s.mode = parseRaySortMode(o.sortMode);
    s.extensionQueue = std::find(o.sortQueues.begin(), o.sortQueues.end(), "extension") != o.sortQueues.end();
    s.shadowQueue = std::find(o.sortQueues.begin(), o.sortQueues.end(), "shadow") != o.sortQueues.end();
    s.fromBounce = o.sortFromBounce;
    s.originBits = o.sortOriginBits;
    s.dirBits = o.sortDirBits;
    s.packetSize = o.packetSize;
    return s;
}

std::vector<std::pair<std::string, std::string>> CliOptions::describe() const {
    return {
        {"scene", testPattern ? "(test pattern)" : scenePath.empty() ? RT_DEFAULT_SCENE : scenePath},
        {"width", std::to_string(width)},
        {"height", std::to_string(height)},
        {"spp", std::to_string(samplesPerPixel)},
        {"seed", std::to_string(seed)},
        {"renderer", renderer},
        {"max_depth", std::to_string(maxDepth)},
        {"nee", noNee ? "off" : "on"},
        {"batch_paths", batchPaths == 0 ? "auto" : std::to_string(batchPaths)},
        {"sort", sortMode},
        {"sort_queues", joinedSortQueues()},
        {"sort_from_bounce", std::to_string(sortFromBounce)},
        {"sort_origin_bits", std::to_string(sortOriginBits)},
        {"sort_dir_bits", std::to_string(sortDirBits)},
        {"packet_size", std::to_string(packetSize)},
        {"bvh", bvhBuilder},
        {"morton_bits", mortonBits},
        {"centroid", centroid},
        {"morton_lattice", mortonLattice},
        {"max_leaf_size", std::to_string(maxLeafSize)},
        {"output", outputPath},
        {"half", halfFloat ? "true" : "false"},
        {"aov", aovs.empty() ? "none" : joinedAovs()},
        {"preview", previewPath.empty() ? "none" : previewPath},
        {"exposure", formattedExposure()},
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

    const std::string scene = "Scene", rendering = "Rendering", sorting = "Ray sorting", output = "Output",
                      device = "Device", diagnostics = "Diagnostics";
    app.add_option("--scene,scene", o.scenePath, "glTF 2.0 scene (.gltf or .glb); default: the built-in Cornell box")
        ->group(scene)
        ->check(CLI::ExistingFile);
    app.add_option("--scene-index", o.sceneIndex, "glTF scene to render (default: the file's default scene)")
        ->group(scene)
        ->check(CLI::NonNegativeNumber);
    app.add_option("--camera-index", o.cameraIndex, "glTF camera to use (default: the first one placed, else framed)")
        ->group(scene)
        ->check(CLI::NonNegativeNumber);
    auto vec3Option = [&](const char* name, std::optional<std::array<float, 3>>& target, const char* what) {
        app.add_option_function<std::vector<float>>(
               name, [&target](const std::vector<float>& v) { target = std::array<float, 3>{v[0], v[1], v[2]}; },
               what)
            ->group(scene)
            ->type_name("X,Y,Z")
            ->delimiter(',')
            ->expected(3);
    };
    vec3Option("--look-from", o.lookFrom, "Camera position, overriding the scene's camera");
    vec3Option("--look-at", o.lookAt, "Point the camera looks at");
    vec3Option("--up", o.up, "Camera up direction");
    app.add_option("--fov", o.fovDegrees, "Vertical field of view in degrees")->group(scene)->check(CLI::Range(1.0f, 179.0f));
    app.add_option("--env", o.env,
                   "Environment light: R,G,B constant radiance, an equirectangular .exr, or none (black) "
                   "(default: the scene's lights; a scene they light too weakly gets constant white)")
        ->group(scene);
    app.add_flag("!--no-scene-stats", o.sceneStats, "Do not print the scene statistics after loading")->group(scene);

    app.add_option("--width", o.width, "Image width in pixels")->group(rendering)->check(CLI::Range(1u, 16384u));
    app.add_option("--height", o.height, "Image height in pixels")->group(rendering)->check(CLI::Range(1u, 16384u));
    app.add_option("--spp", o.samplesPerPixel, "Samples per pixel")->group(rendering)->check(CLI::Range(1u, 65536u));
    app.add_option("--seed", o.seed, "Random seed; the same seed gives the same image")->group(rendering);
    app.add_option("--max-depth", o.maxDepth, "Bounces per path (0 = only what the camera sees emitting)")
        ->group(rendering)
        ->check(CLI::Range(0u, 64u));
    app.add_flag("--no-nee", o.noNee, "No light sampling (next-event estimation): BSDF sampling only")
        ->group(rendering);
    app.add_option("--renderer", o.renderer,
                   "pt (the wavefront path tracer) or preview (a diagnostic: base colour under an eye light)")
        ->group(rendering)
        ->check(CLI::IsMember({"pt", "preview"}));
    app.add_option("--batch-paths", o.batchPaths,
                   "Paths in flight per batch (0 = as many as the device allows); the image does not depend on it")
        ->group(rendering)
        ->check(CLI::Range(uint64_t{0}, uint64_t{1} << 31));

    app.add_option("--bvh", o.bvhBuilder,
                   "BVH builder: karras (Karras 2012's tree in one bottom-up pass, Apetrei 2014), karras-top-down "
                   "(the same tree by Karras's own method: one thread per inner node, then the box pass), "
                   "split-list (the seed's method, the same tree) or ploc (Meister & Bittner 2018: about SAH "
                   "quality)")
        ->group(rendering)
        ->check(CLI::IsMember({"karras", "karras-top-down", "split-list", "ploc"}));
    app.add_option("--morton-bits", o.mortonBits, "Morton code width: 30 (k = 10) or 63 (k = 21)")
        ->group(rendering)
        ->check(CLI::IsMember({"30", "63"}));
    app.add_option("--centroid", o.centroid, "Triangle centre point for Morton codes: bbox or barycenter")
        ->group(rendering)
        ->check(CLI::IsMember({"bbox", "barycenter"}));
    app.add_option("--morton-lattice", o.mortonLattice,
                   "Morton lattice: cube (cubic cells) or box (the seed's: the scene box scaled to the unit cube)")
        ->group(rendering)
        ->check(CLI::IsMember({"cube", "box"}));
    app.add_option("--max-leaf-size", o.maxLeafSize, "Collapse subtrees of at most N triangles into one leaf")
        ->group(rendering)
        ->check(CLI::Range(1u, 64u));

    app.add_option("--sort", o.sortMode,
                   "Reorder the ray queues between bounces (Garanzha and Loop 2010): off, gl (hash, compress, "
                   "sort, decompress, packets), direct (sort every ray's hash), morton (gl with an interleaved "
                   "origin/direction key) or auto (gl where this run measures that it pays, per bounce and "
                   "queue); the image does not depend on it")
        ->group(sorting)
        ->check(CLI::IsMember({"off", "gl", "direct", "morton", "auto"}));
    app.add_option("--sort-queues", o.sortQueues, "The queues to sort, comma-separated: extension, shadow")
        ->group(sorting)
        ->type_name("LIST")
        ->delimiter(',')
        ->allow_extra_args(false)
        ->check(CLI::IsMember({"extension", "shadow"}))
        ->default_str("extension,shadow");
    app.add_option("--sort-from-bounce", o.sortFromBounce, "Sort the queues of this bounce and later ones (0 = camera rays)")
        ->group(sorting)
        ->check(CLI::Range(0u, gpu::kPtMaxDepth));
    app.add_option("--sort-origin-bits", o.sortOriginBits, "Bits per axis of the hash's origin grid over the scene box")
        ->group(sorting)
        ->check(CLI::Range(0u, gpu::kRaySortMaxOriginBits));
    app.add_option("--sort-dir-bits", o.sortDirBits, "Bits per coordinate of the hash's direction-cube faces")
        ->group(sorting)
        ->check(CLI::Range(0u, gpu::kRaySortMaxDirBits));
    app.add_option("--packet-size", o.packetSize,
                   "Rays per packet at most (one trace work-group each, one hash); 0 = no packets: the trace "
                   "takes work-group-sized blocks of the sorted order")
        ->group(sorting)
        ->check(CLI::Range(0u, raySortMaxPacketSize()));

    app.add_option("-o,--output", o.outputPath, "Output OpenEXR file (written to a temporary file, then renamed)")
        ->group(output);
    app.add_flag("--half", o.halfFloat, "Write half-float channels instead of 32-bit float")->group(output);
    app.add_option("--timings-json", o.timingsJsonPath, "Write stage timings as JSON to FILE ('-' for stdout)")
        ->group(output);
    app.add_flag("-q,--quiet", o.quiet, "Print no stage table")->group(output);
    app.add_option("--aov", o.aovs,
                   "Extra EXR layers, comma-separated: albedo (albedo.R/G/B), normal (normal.X/Y/Z), depth "
                   "(depth.Z)")
        ->group(output)
        ->type_name("LIST")
        ->delimiter(',')
        ->allow_extra_args(false)  // one comma-separated word, so "--aov albedo scene.gltf" keeps the scene
        ->check(CLI::IsMember({"albedo", "normal", "depth"}))
        ->default_str("none");
    CLI::Option* preview =
        app.add_option("--preview", o.previewPath,
                       "Also write an 8-bit sRGB PNG preview (Khronos PBR Neutral tone mapping) to FILE.png")
            ->group(output)
            ->type_name("FILE.png");
    app.add_option("--exposure", o.exposureEv, "Exposure of the --preview PNG in stops (2^EV); the EXR is unscaled")
        ->group(output)
        ->type_name("EV")
        ->check(CLI::Range(-20.0f, 20.0f))
        ->needs(preview);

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
    app.add_flag("--test-pattern", o.testPattern,
                 "Render the analytic test image instead of a scene (checks device, pipelines and output)")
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
    if (o.sortMode != "off" && o.renderer != "pt") {
        std::fprintf(stderr, "rendertool: error: --sort %s: only the path tracer (--renderer pt) sorts rays\n",
                     o.sortMode.c_str());
        return {true, 2};
    }
    try {
        validate(raySortSettings(o));
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "rendertool: error: %s\n", e.what());
        return {true, 2};
    }
    if (!o.env.empty()) {
        if (std::string problem = checkEnvOption(o.env); !problem.empty()) {
            std::fprintf(stderr, "rendertool: error: --env: %s\n", problem.c_str());
            return {true, 2};
        }
    }
    if (std::string problem = checkOutputPath(o.outputPath); !problem.empty()) {
        std::fprintf(stderr, "rendertool: error: -o,--output: %s\n", problem.c_str());
        return {true, 2};
    }
    if (!o.previewPath.empty()) {
        if (std::string problem = checkOutputPath(o.previewPath, ".png"); !problem.empty()) {
            std::fprintf(stderr, "rendertool: error: --preview: %s\n", problem.c_str());
            return {true, 2};
        }
    }
    // "--aov albedo,albedo" or "--aov albedo --aov albedo" asks for one layer: keep the first of each.
    std::vector<std::string> uniqueAovs;
    for (const std::string& aov : o.aovs)
        if (std::find(uniqueAovs.begin(), uniqueAovs.end(), aov) == uniqueAovs.end()) uniqueAovs.push_back(aov);
    o.aovs = std::move(uniqueAovs);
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
