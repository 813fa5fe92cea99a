// Layouts of the trace test kernels (shaders/trace/test_*.comp, tests/gpu/test_trace_robustness.cpp).
#ifndef RT_SHARED_TRACE_TEST_H
#define RT_SHARED_TRACE_TEST_H
#include "prelude.h"

RT_GPU_BEGIN

struct TraceRayOffsetTestPush {
    RtDeviceAddress points;  // 2 * count vec4: count points, then count unit normals (xyz used)
    RtDeviceAddress offsetPoints;  // out: count vec4
    uint count;
    uint pad0;
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::TraceRayOffsetTestPush) == 24);
#endif
#endif
