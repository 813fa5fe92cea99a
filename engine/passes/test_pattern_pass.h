#pragma once
// The foundation's default job until the path tracer lands: shaders/test/test_pattern.comp.
#include "engine/vk/pipeline.h"
#include "shaders/shared/test_pattern.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

class TestPatternPass {
public:
    explicit TestPatternPass(const Context& ctx);
    // `image` holds width * height vec4.
    void record(CommandRecorder& rec, const Buffer& image, uint32_t width, uint32_t height, uint32_t samplesPerPixel,
                uint32_t seed) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
