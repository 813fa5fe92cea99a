#pragma once
// rendertool-bench trace: our closest-hit and any-hit kernels against Embree 3 on identical rays.
#include "app/bench/bench_common.h"

namespace rt::bench {

int runTraceBench(const BenchOptions& options);

}  // namespace rt::bench
