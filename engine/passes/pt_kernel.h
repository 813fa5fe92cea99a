#pragma once
// What the path tracer's non-trace passes share (shaders/pt/*.comp, shared/pt.h): the pipeline over the pt
// descriptor sets (1 rays, 2 scene, 3 frame; set 0 is the trace geometry's layout, unused here) and the
// recording of one timed dispatch, direct or sized on the GPU. PtLayouts owns the four set layouts once.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

// The layout of the frame set (set 3): gpu::PtFrame and the counters as uniform buffers, then texel views
// of the path state and queues (gpu::kPtFrameBinding*).
std::vector<BindingDesc> ptFrameBindings();

class PtLayouts {
public:
    explicit PtLayouts(const Context& ctx);
    VkDescriptorSetLayout traceGeometry() const { return traceGeometry_.layout(); }
    VkDescriptorSetLayout rays() const { return rays_.layout(); }
    VkDescriptorSetLayout scene() const { return scene_.layout(); }
    VkDescriptorSetLayout frame() const { return frame_.layout(); }
    std::vector<VkDescriptorSetLayout> all() const { return {traceGeometry(), rays(), scene(), frame()}; }

private:
    BindingSet traceGeometry_, rays_, scene_, frame_;  // only their layouts are used
};

// The sets a pt pass binds: rays may be VK_NULL_HANDLE for passes that read no queue.
struct PtSets {
    VkDescriptorSet rays = VK_NULL_HANDLE;
    VkDescriptorSet scene = VK_NULL_HANDLE;
    VkDescriptorSet frame = VK_NULL_HANDLE;
};

class PtKernel {
public:
    // `features`: the scene's gpu::kPtFeature* mask, specialization constant 2.
    PtKernel(const Context& ctx, const PtLayouts& layouts, const std::string& shader, uint32_t pushBytes,
             uint32_t features);
    // One scope `scopeName` around one dispatch of `threads` invocations.
    void record(CommandRecorder& rec, const PtSets& sets, const void* push, uint64_t threads,
                const char* scopeName) const;
    // The same with the group counts read from `args` + `argsOffset` (a VkDispatchIndirectCommand).
    void recordIndirect(CommandRecorder& rec, const PtSets& sets, const void* push, const Buffer& args,
                        VkDeviceSize argsOffset, const char* scopeName) const;
    uint32_t workgroupSize() const { return pipeline_.workgroupSize(); }

private:
    void bind(CommandRecorder& rec, const PtSets& sets, const void* push) const;
    ComputePipeline pipeline_;
};

}  // namespace rt
