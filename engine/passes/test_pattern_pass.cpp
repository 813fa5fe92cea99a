#include "engine/passes/test_pattern_pass.h"

#include <stdexcept>

#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"

namespace rt {

TestPatternPass::TestPatternPass(const Context& ctx)
    : pipeline_(ctx, PipelineDesc{"test/test_pattern", gpu::kTestPatternWorkgroupSize, sizeof(gpu::TestPatternPush)}) {}

void TestPatternPass::record(CommandRecorder& rec, const Buffer& image, uint32_t width, uint32_t height,
                             uint32_t samplesPerPixel, uint32_t seed) const {
    uint64_t pixels = static_cast<uint64_t>(width) * height;
    if (image.sizeBytes() < pixels * 16) throw std::logic_error("test pattern image buffer is too small");
    auto scope = rec.scope("test_pattern");
    gpu::TestPatternPush push{image.address(), width, height, samplesPerPixel, seed, 0, 0};
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(pixels);
}

}  // namespace rt
