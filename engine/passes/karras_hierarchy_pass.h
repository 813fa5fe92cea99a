#pragma once
// bvh/hierarchy for --bvh karras: Karras 2012's one-thread-per-inner-node radix tree
// (shaders/bvh/karras_hierarchy.comp).
#include <cstdint>

#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class KarrasHierarchyPass {
public:
    KarrasHierarchyPass(const Context& ctx, uint32_t mortonBits);
    // Binds, pushes and dispatches one thread per inner node; the caller owns the buffers, the barriers and
    // the timing scope.
    void record(CommandRecorder& rec, const gpu::BvhKarrasPush& push) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
