#pragma once
// rendertool-bench bvh: GPU LBVH build speed and tree quality against our CPU binned-SAH builder and
// Embree 3 (LOW = Morton builder, MEDIUM = binned SAH), on the shared scenes and generated 1M / 4M
// triangle scenes. See app/bench/bench_bvh.cpp and docs/bvh.md.
#include "app/bench/bench_common.h"

namespace rt::bench {

// Scenes: benchSceneFiles() (bench_common.h; --quick: teapot and chinesedragon only) plus the generated
// sphere grids.
int runBvhBench(const BenchOptions& options);

}  // namespace rt::bench
