#pragma once
// raysort/hash: the coherence key of every ray of a queue (shaders/raysort/ray_hash.comp), and with it the
// compression's head flags (gl, morton) or the direct sort's values. Its variants (key width, key kind,
// outputs) are built on first use: a sorter uses one or two of the eight.
#include <vulkan/vulkan.h>

#include <cstdint>

#include "engine/prims/prims_common.h"
#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/raysort.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

class RayHashPass {
public:
    explicit RayHashPass(const Context& ctx);
    // `rays`: the queue's RayBuffer set (its texels); `keyKind`: gpu::kRaySortKey*. Writes heads where
    // push.heads is not 0 and values where push.values is not 0. One indirect dispatch from args +
    // argsOffset (kRaySortWorkgroupSize invocations per group); the caller owns the scope and the barriers.
    void record(CommandRecorder& rec, const gpu::RaySortHashPush& push, VkDescriptorSet rays, KeyWidth width,
                uint32_t keyKind, const Buffer& args, VkDeviceSize argsOffset) const;

private:
    const ComputePipeline& pipeline(uint32_t keyWords, uint32_t keyKind, bool heads, bool values) const;

    const Context& ctx_;
    BindingSet rayLayout_;                           // only its layout: any RayBuffer's set matches it
    mutable ComputePipeline pipelines_[2][2][2][2];  // by key words - 1, key kind, heads, values
};

}  // namespace rt
