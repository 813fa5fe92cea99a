#pragma once
// raysort/gather: a queue's rays, slots and payload in the sorted order, into a second buffer, or copied
// back from it (shaders/raysort/ray_gather.comp).
#include <vulkan/vulkan.h>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/raysort.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

class RayGatherPass {
public:
    explicit RayGatherPass(const Context& ctx);
    // `rays`: the RayBuffer set the rays are read from. One indirect dispatch from args + argsOffset; the
    // caller owns the scope and the barriers.
    void record(CommandRecorder& rec, const gpu::RaySortGatherPush& push, VkDescriptorSet rays,
                const Buffer& args, VkDeviceSize argsOffset) const;

private:
    BindingSet rayLayout_;  // only its layout
    ComputePipeline pipeline_;
};

}  // namespace rt
