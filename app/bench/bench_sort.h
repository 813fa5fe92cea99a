#pragma once
// rendertool-bench sort: the ray sorter (engine/raysort/ray_sorter.h) on the seed's own cases (primary rays
// and soft-shadow rays, sorted and unsorted) and inside the path tracer, per bounce and queue, against the
// same rays unsorted in the same process.
#include "app/bench/bench_common.h"

namespace rt::bench {

int runSortBench(const BenchOptions& options);

}  // namespace rt::bench
