#pragma once
// bvh/bounds: triangle boxes, centre points and the scene box (shaders/bvh/bounds.comp).
#include <cstdint>

#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class BoundsPass {
public:
    explicit BoundsPass(const Context& ctx);
    // Binds, pushes and dispatches one thread per triangle; the caller owns the buffers, the barriers and the
    // timing scope.
    void record(CommandRecorder& rec, const gpu::BvhBoundsPush& push) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
