#pragma once
// bvh/hierarchy/unpack for --bvh split-list: compacted slots back to markers <i, h>
// (shaders/bvh/split_unpack.comp).
#include <cstdint>

#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

class SplitUnpackPass {
public:
    SplitUnpackPass(const Context& ctx, uint32_t mortonBits);
    // Dispatched indirectly from args (split_args.comp), as the marker count is known only on the GPU.
    void record(CommandRecorder& rec, const gpu::BvhSplitUnpackPush& push, const Buffer& args) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
