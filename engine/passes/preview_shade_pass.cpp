#include "engine/passes/preview_shade_pass.h"

#include "engine/vk/command_recorder.h"

namespace rt {

PreviewShadePass::PreviewShadePass(const Context& ctx)
    : pipeline_(ctx, PipelineDesc{"preview/preview_shade", gpu::kPreviewWorkgroupSize, sizeof(gpu::PreviewShadePush)}) {}

void PreviewShadePass::record(CommandRecorder& rec, const gpu::PreviewShadePush& push) const {
    auto scope = rec.scope("shade");
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(push.pixelCount);
}

}  // namespace rt
