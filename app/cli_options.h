#pragma once
// Every command-line option, its default and its check. Bad options are rejected here, before any GPU work.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rt {

struct RaySortSettings;

struct CliOptions {
    // Scene
    std::string scenePath;  // empty: the built-in default job
    std::optional<int> sceneIndex;
    std::optional<int> cameraIndex;
    std::optional<std::array<float, 3>> lookFrom, lookAt, up;
    std::optional<float> fovDegrees;
    std::string env;  // "R,G,B" or an equirectangular .exr; empty: the scene's lights or the default
    bool sceneStats = true;
    // Rendering
    uint32_t width = 512;
    uint32_t height = 384;
    uint32_t samplesPerPixel = 4;
    uint32_t seed = 1;
    std::string bvhBuilder = "karras";
    std::string mortonBits = "30";
    std::string centroid = "bbox";
    std::string mortonLattice = "cube";
    uint32_t maxLeafSize = 1;
    std::string renderer = "pt";  // "pt" (the path tracer) or "preview" (eye-light diagnostic)
    uint32_t maxDepth = 8;
    bool noNee = false;
    uint64_t batchPaths = 0;  // 0 = the device's batch size
    // Ray sorting (engine/raysort/ray_sorter.h; the defaults are RaySortSettings'): --sort, --sort-queues,
    // --sort-from-bounce, --sort-origin-bits, --sort-dir-bits, --packet-size
    std::string sortMode = "off";
    std::vector<std::string> sortQueues = {"extension", "shadow"};
    uint32_t sortFromBounce = 1;
    uint32_t sortOriginBits = 4;
    uint32_t sortDirBits = 1;
    uint32_t packetSize = 0;
    // Output
    std::string outputPath = "out.exr";
    bool halfFloat = false;
    std::string timingsJsonPath;  // "-" = stdout
    bool quiet = false;
    std::vector<std::string> aovs;  // extra EXR layers, each once, in the order given: albedo, normal, depth
    std::string previewPath;        // empty: no PNG preview
    float exposureEv = 0.0f;        // the preview's exposure in stops; the EXR is never scaled
    // Device
    std::string device;
    bool listDevices = false;
    bool validation = false;
    bool noPipelineCache = false;
    // Diagnostics
    bool noWarmup = false;
    bool testPattern = false;

    // The effective options, for the EXR metadata and the JSON report.
    std::vector<std::pair<std::string, std::string>> describe() const;
    std::string joinedAovs() const;         // "albedo,depth"
    std::string joinedSortQueues() const;   // "extension,shadow"
    std::string formattedExposure() const;  // "%g": "0", "-1.5"
};

struct CliParseResult {
    bool exitNow = false;  // --help / --version handled, or an error printed
    int exitCode = 0;
};

// Parses and checks argv. On an error prints one line to stderr naming the option; on --help or --version
// prints to stdout.
CliParseResult parseCommandLine(int argc, char** argv, CliOptions& options);

std::string versionString();
// "R,G,B" with three finite non-negative numbers, else nullopt.
std::optional<std::array<float, 3>> parseRgb(const std::string& value);
// Empty when --env's value is usable, else one sentence.
std::string checkEnvOption(const std::string& value);
// The ray sorter's settings the options ask for (checked by parseCommandLine).
RaySortSettings raySortSettings(const CliOptions& options);

}  // namespace rt
