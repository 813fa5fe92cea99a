#pragma once
// raysort/decompress: the scatter of the sorted chunks' bases and head flags before the segmented scan, and
// its undoing after it (shaders/raysort/ray_decompress.comp).
#include <vulkan/vulkan.h>

#include "engine/vk/pipeline.h"
#include "shaders/shared/raysort.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

class RayDecompressPass {
public:
    explicit RayDecompressPass(const Context& ctx);
    // restore: put back S = 1 and the flags = 0 at the chunk starts. One indirect dispatch from args +
    // argsOffset; the caller owns the scope and the barriers.
    void record(CommandRecorder& rec, const gpu::RaySortDecompressPush& push, bool restore,
                const Buffer& args, VkDeviceSize argsOffset) const;

private:
    ComputePipeline pipelines_[2];  // by restore
};

}  // namespace rt
