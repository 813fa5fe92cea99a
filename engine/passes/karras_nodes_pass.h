#pragma once
// bvh/hierarchy/nodes for --bvh karras-top-down: Karras 2012's construction, one thread per inner node,
// into the intermediate tree that bvh/layout and bvh/boxes finish (shaders/bvh/karras_nodes.comp).
#include <cstdint>

#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class KarrasNodesPass {
public:
    KarrasNodesPass(const Context& ctx, uint32_t mortonBits);
    // One thread per sorted position (n >= 2); the caller owns the buffers, the barriers and the scope.
    void record(CommandRecorder& rec, const gpu::BvhKarrasNodesPush& push) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
