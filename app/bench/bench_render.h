#pragma once
// rendertool-bench render: the wavefront path tracer on the Cornell box and two shared scenes, against
// Mitsuba 3 when tools/mitsuba_setup.sh has made its environment.
#include "app/bench/bench_common.h"

namespace rt::bench {

int runRenderBench(const BenchOptions& options);

}  // namespace rt::bench
