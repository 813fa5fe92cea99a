#pragma once
// bvh/collapse (--max-leaf-size > 1): subtrees of at most that many triangles become leaves, the kept
// nodes renumbered by a prefix sum (shaders/bvh/lbvh_collapse.comp).
#include <cstdint>

#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class LbvhCollapsePass {
public:
    explicit LbvhCollapsePass(const Context& ctx);
    // Binds, pushes and dispatches one thread per node of the full tree; the caller owns the buffers, the
    // barriers, the prefix sum of the keep flags and the timing scope.
    void record(CommandRecorder& rec, const gpu::BvhCollapsePush& push) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
