#pragma once
// bvh/hierarchy/args for --bvh split-list: the indirect dispatch size after the compaction
// (shaders/bvh/split_args.comp).
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class SplitArgsPass {
public:
    explicit SplitArgsPass(const Context& ctx);
    // One invocation; push.groupSize must be the workgroup size of the passes it sizes (kBvhWorkgroupSize).
    void record(CommandRecorder& rec, const gpu::BvhSplitArgsPush& push) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
