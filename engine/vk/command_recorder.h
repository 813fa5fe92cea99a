#pragma once
// Records one job (a BVH build, a frame) into one command buffer: pipeline binds, push constants,
// dispatches, barriers and named timing scopes; submitAndWait() is the job's single submit.
#include <vulkan/vulkan.h>

#include <string_view>

namespace rt {

class Buffer;
class ComputePipeline;
class Context;
class GpuProfiler;
class StageTimes;

class CommandRecorder {
public:
    explicit CommandRecorder(const Context& ctx, GpuProfiler* profiler = nullptr);
    ~CommandRecorder();
    CommandRecorder(const CommandRecorder&) = delete;
    CommandRecorder& operator=(const CommandRecorder&) = delete;

    VkCommandBuffer cmd() const { return cmd_; }
    const Context& context() const { return ctx_; }

    void bind(const ComputePipeline& pipeline);
    // Binds a descriptor set (texel buffers, images) at `setIndex` of the bound pipeline's layout.
    void bindSet(VkDescriptorSet set, uint32_t setIndex = 0);
    void pushConstants(const void* data, uint32_t bytes);
    template <class T>
    void push(const T& constants) {
        pushConstants(&constants, sizeof(T));
    }
    void dispatch(uint32_t groupsX, uint32_t groupsY = 1, uint32_t groupsZ = 1);
    // 1D launches of any size: folded into x * y when past maxComputeWorkGroupCount[0]; shaders use
    // linearGroupIndex() and skip groups past the count.
    void dispatchGroups(uint64_t groupCount);
    void dispatchThreads(uint64_t threadCount);  // groups of the bound pipeline's workgroup size
    void dispatchIndirect(const Buffer& args, VkDeviceSize offset = 0);

    // Makes every earlier compute or transfer write visible to every later compute, transfer or
    // indirect-argument read. Passes in this project form a chain, so one global barrier is exact.
    void barrier();
    void fill(const Buffer& buffer, uint32_t value, VkDeviceSize offset = 0, VkDeviceSize bytes = VK_WHOLE_SIZE);
    void copy(const Buffer& src, const Buffer& dst, VkDeviceSize bytes, VkDeviceSize srcOffset = 0,
              VkDeviceSize dstOffset = 0);

    class Scope {
    public:
        Scope(CommandRecorder& rec, std::string_view name);
        ~Scope();
        Scope(const Scope&) = delete;
        Scope& operator=(const Scope&) = delete;

    private:
        CommandRecorder& rec_;
    };
    [[nodiscard]] Scope scope(std::string_view name) { return Scope(*this, name); }

    // Ends recording, submits, waits on a fence and adds the timing scopes to `times` (if given).
    // The recorder can record again afterwards.
    void submitAndWait(StageTimes* times = nullptr);

private:
    void beginRecording();

    const Context& ctx_;
    GpuProfiler* profiler_;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
    VkPipelineLayout boundLayout_ = VK_NULL_HANDLE;
    uint32_t boundWorkgroupSize_ = 0;
    bool recording_ = false;
};

}  // namespace rt
