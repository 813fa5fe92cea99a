#pragma once
// raysort/packets: each run's packet count, then each packet's range (shaders/raysort/ray_packets.comp).
#include <vulkan/vulkan.h>

#include "engine/vk/pipeline.h"
#include "shaders/shared/raysort.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

class RayPacketsPass {
public:
    explicit RayPacketsPass(const Context& ctx);
    // step 0: per run (its packet count); step 1: per packet (its range). One indirect dispatch from args +
    // argsOffset; the caller owns the scope and the barriers.
    void record(CommandRecorder& rec, const gpu::RaySortPacketsPush& push, uint32_t step, const Buffer& args,
                VkDeviceSize argsOffset) const;

private:
    ComputePipeline pipelines_[2];
};

}  // namespace rt
