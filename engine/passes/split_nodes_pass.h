#pragma once
// bvh/hierarchy/nodes for --bvh split-list: the nodes of each level, singletons removed, linked by parent
// (shaders/bvh/split_nodes.comp).
#include <cstdint>

#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

class SplitNodesPass {
public:
    SplitNodesPass(const Context& ctx, uint32_t mortonBits);
    // Dispatched indirectly from args (split_args.comp) with max(markers, n) threads.
    void record(CommandRecorder& rec, const gpu::BvhSplitNodesPush& push, const Buffer& args) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
