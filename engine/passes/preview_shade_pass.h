#pragma once
// Eye-light shading of primary hits, accumulated into the image: shaders/preview/preview_shade.comp.
#include "engine/vk/pipeline.h"
#include "shaders/shared/preview.h"

namespace rt {

class CommandRecorder;
class Context;

class PreviewShadePass {
public:
    explicit PreviewShadePass(const Context& ctx);
    // push carries every address; scope "shade".
    void record(CommandRecorder& rec, const gpu::PreviewShadePush& push) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
