#pragma once
// Shared by the rendertool-bench subcommands (prims, and later bvh, trace, render, sort): options, the
// median-of-N timer, the device header and one reporter that prints either a text table or JSON lines.
// A JSON line per figure: {"bench", "case", "n", "device", "driver", "metric", "value"} plus, when a baseline
// ran in the same process on the same input, "baseline", "baseline_value" and "ratio" (ours / baseline; above
// 1 is faster for a throughput).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rt {
class CommandRecorder;
class Context;
struct DeviceInfo;
}  // namespace rt

namespace rt::bench {

struct BenchOptions {
    bool quick = false;  // a few sizes, few runs: seconds
    bool json = false;   // JSON lines instead of a table
    std::string device;  // as rendertool --device
    bool validation = false;
    uint32_t runs = 0;    // timed runs per figure; 0 = 3 with --quick, else 5
    uint32_t warmup = 1;  // untimed runs first
    uint32_t timedRuns() const { return runs ? runs : (quick ? 3 : 5); }
};

// One subcommand: rendertool-bench <name> [options]. bench_main.cpp keeps the table.
struct BenchCommand {
    const char* name;
    const char* help;
    int (*run)(const BenchOptions& options);
};

int runPrimsBench(const BenchOptions& options);

struct Figure {
    std::string caseName;  // e.g. "sort32"
    uint64_t n = 0;
    std::string metric;  // e.g. "Mpairs/s"
    double value = 0;
    std::string baseline;  // empty: no baseline
    double baselineValue = 0;
    std::string note;  // free text for the table, e.g. "GPU timestamps"
};

class Reporter {
public:
    Reporter(std::string bench, const BenchOptions& options, const Context& ctx);
    // Text: the device, driver and how times are taken; JSON: one {"bench", "device", ...} header line.
    void header(const std::string& method) const;
    void report(const Figure& figure) const;

private:
    std::string bench_;
    bool json_;
    std::string device_;
    std::string driver_;
};

// Runs `once` warmup times untimed, then `runs` times; returns the median of what it returned (ms).
double medianMs(uint32_t warmup, uint32_t runs, const std::function<double()>& once);
double median(std::vector<double> values);
// Wall-clock milliseconds of fn().
double wallMs(const std::function<void()>& fn);
std::string jsonEscape(const std::string& s);
// The scenes a bench runs on: every .gltf/.glb under $RENDERTOOL_BENCH_SCENES (a ':'-separated list of
// files and folders, searched recursively), else under the shared scenes beside the source tree
// (RENDERTOOL_SCENES_DIR, the trace bench's old name for a single folder, is still read). Sorted.
std::vector<std::filesystem::path> benchSceneFiles();
// Whether the environment named the scenes: then --quick runs them all instead of its two default ones.
bool benchScenesChosen();
// The folder benchSceneFiles() searches when nothing is set.
std::filesystem::path defaultSharedScenesDir();

// Submits what `rec` recorded, waits, and returns the GPU milliseconds of timing scope `scope`.
double submitAndTime(CommandRecorder& rec, const char* scope);

}  // namespace rt::bench
