#pragma once
// bvh/boxes: bottom-up node boxes with atomic visit counters, shared by both builders
// (shaders/bvh/lbvh_boxes.comp).
#include <cstdint>

#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class LbvhBoxesPass {
public:
    explicit LbvhBoxesPass(const Context& ctx);
    // Binds, pushes and dispatches one thread per leaf; the caller owns the buffers, the barriers and the
    // timing scope.
    void record(CommandRecorder& rec, const gpu::BvhBoxesPush& push) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
