#pragma once
// Every command-line option, its default and its check. Bad options are rejected here, before any GPU work.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rt {

struct CliOptions {
    // Scene
    std::string scenePath;  // empty: the built-in default job
    // Rendering
    uint32_t width = 512;
    uint32_t height = 384;
    uint32_t samplesPerPixel = 4;
    uint32_t seed = 1;
    // Output
    std::string outputPath = "out.exr";
    bool halfFloat = false;
    std::string timingsJsonPath;  // "-" = stdout
    bool quiet = false;
    // Device
    std::string device;
    bool listDevices = false;
    bool validation = false;
    bool noPipelineCache = false;
    // Diagnostics
    bool noWarmup = false;

    // The effective options, for the EXR metadata and the JSON report.
    std::vector<std::pair<std::string, std::string>> describe() const;
};

struct CliParseResult {
    bool exitNow = false;  // --help / --version handled, or an error printed
    int exitCode = 0;
};

// Parses and checks argv. On an error prints one line to stderr naming the option; on --help or --version
// prints to stdout.
CliParseResult parseCommandLine(int argc, char** argv, CliOptions& options);

std::string versionString();

}  // namespace rt
