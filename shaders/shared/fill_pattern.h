// Layout shared by shaders/test/fill_pattern.comp and tests/gpu/test_engine.cpp.
#ifndef RT_SHARED_FILL_PATTERN_H
#define RT_SHARED_FILL_PATTERN_H
#include "prelude.h"

RT_GPU_BEGIN

struct FillPatternPush {
    RtDeviceAddress target;  // uint array of `count` elements; may exceed maxStorageBufferRange
    uint64_t firstElement;   // element index of invocation 0, so one buffer can be filled in slices
    uint count;              // elements this dispatch writes
    uint seed;
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::FillPatternPush) == 24);
#endif
#endif
