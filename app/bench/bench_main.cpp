// rendertool-bench: one subcommand per area, each with --quick (seconds) and --json (JSON lines). To add an
// area, write app/bench/bench_<area>.cpp with an `int run<Area>Bench(const BenchOptions&)`, declare it in
// bench_common.h and add a row to kCommands.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iterator>

#include "app/bench/bench_bvh.h"
#include "app/bench/bench_common.h"
#include "app/bench/bench_render.h"
#include "app/bench/bench_sort.h"
#include "app/bench/bench_trace.h"

namespace {

using rt::bench::BenchCommand;
using rt::bench::BenchOptions;

const BenchCommand kCommands[] = {
    {"prims", "GPU primitives: prefix scan, 32- and 64-bit key-value radix sort vs CPU sorts and a copy shader",
     rt::bench::runPrimsBench},
    {"trace", "Closest/any-hit traversal vs Embree 3 on identical primary, diffuse and shadow rays", rt::bench::runTraceBench},
    {"bvh", "GPU LBVH build (split list, Karras) per stage, SAH cost vs CPU binned SAH and Embree", rt::bench::runBvhBench},
    {"render", "The wavefront path tracer per scene: GPU time, samples/s, Mrays/s, stage shares; vs Mitsuba 3",
     rt::bench::runRenderBench},
    {"sort", "Ray sorting (Garanzha and Loop 2010): its steps, traversal sorted vs unsorted, per bounce and queue",
     rt::bench::runSortBench},
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"rendertool-bench: benchmarks of rendertool's GPU stages (warm-up, N runs, median)"};
    app.require_subcommand(1);
    BenchOptions options;
    const BenchCommand* chosen = nullptr;
    for (const BenchCommand& command : kCommands) {
        CLI::App* sub = app.add_subcommand(command.name, command.help);
        sub->add_flag("--quick", options.quick, "A short run: fewer sizes and runs (seconds)");
        sub->add_flag("--json", options.json, "Print one JSON object per figure instead of a table");
        sub->add_option("--device", options.device, "Vulkan device: an index or part of its name");
        sub->add_flag("--validation", options.validation, "Enable the Khronos validation layer (slows dispatches)");
        sub->add_option("--runs", options.runs, "Timed runs per figure (default 3 with --quick, else 5)")
            ->check(CLI::Range(1u, 1000u));
        sub->add_option("--warmup", options.warmup, "Untimed runs before the timed ones")->capture_default_str();
        sub->callback([&chosen, &command] { chosen = &command; });
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        return chosen->run(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "rendertool-bench: error: %s\n", e.what());
        return 1;
    }
}
