#pragma once
// raysort/decompress, first step: the sorted chunks' sizes and bases and the run heads of the sorted keys;
// for the direct sort only the run heads (shaders/raysort/ray_chunk_order.comp).
#include <vulkan/vulkan.h>

#include "engine/prims/prims_common.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/raysort.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

class RayChunkOrderPass {
public:
    explicit RayChunkOrderPass(const Context& ctx);
    // gatherChunks: also the sizes and bases (gl); false: run heads only (direct). One indirect dispatch
    // from args + argsOffset; the caller owns the scope and the barriers.
    void record(CommandRecorder& rec, const gpu::RaySortChunkOrderPush& push, KeyWidth width,
                bool gatherChunks, const Buffer& args, VkDeviceSize argsOffset) const;

private:
    ComputePipeline pipelines_[2][2];  // by key words - 1, gatherChunks
};

}  // namespace rt
