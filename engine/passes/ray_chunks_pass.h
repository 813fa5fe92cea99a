#pragma once
// raysort/compress, after the head flags' compaction: each chunk's key, size and id, and the head flags
// cleared (shaders/raysort/ray_chunks.comp).
#include <vulkan/vulkan.h>

#include "engine/prims/prims_common.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/raysort.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

class RayChunksPass {
public:
    explicit RayChunksPass(const Context& ctx);
    // One indirect dispatch (one invocation per chunk) from args + argsOffset; the caller owns the scope
    // and the barriers.
    void record(CommandRecorder& rec, const gpu::RaySortChunksPush& push, KeyWidth width, const Buffer& args,
                VkDeviceSize argsOffset) const;

private:
    ComputePipeline pipelines_[2];  // by key words - 1
};

}  // namespace rt
