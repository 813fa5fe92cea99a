// Layout shared by shaders/test/test_pattern.comp and engine/passes/test_pattern_pass.
#ifndef RT_SHARED_TEST_PATTERN_H
#define RT_SHARED_TEST_PATTERN_H
#include "prelude.h"

RT_GPU_BEGIN

RT_GPU_CONST kTestPatternWorkgroupSize = 64;

struct TestPatternPush {
    RtDeviceAddress imageAddress;  // width * height vec4, row-major, top row first
    uint width;
    uint height;
    uint samplesPerPixel;
    uint seed;
    uint pad0;
    uint pad1;
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::TestPatternPush) == 32);
#endif
#endif
