#include "engine/vk/command_recorder.h"

#include <algorithm>
#include <stdexcept>

#include "engine/vk/buffer.h"
#include "engine/vk/check.h"
#include "engine/vk/context.h"
#include "engine/vk/gpu_profiler.h"
#include "engine/vk/pipeline.h"

namespace rt {

CommandRecorder::CommandRecorder(const Context& ctx, GpuProfiler* profiler) : ctx_(ctx), profiler_(profiler) {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = ctx.commandPool();
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    RT_VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &alloc, &cmd_));
    VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkResult r = vkCreateFence(ctx.device(), &fenceInfo, nullptr, &fence_);
    if (r != VK_SUCCESS) {
        vkFreeCommandBuffers(ctx.device(), ctx.commandPool(), 1, &cmd_);
        throwVulkanError("vkCreateFence", r, __FILE__, __LINE__);
    }
    beginRecording();
}

CommandRecorder::~CommandRecorder() {
    if (recording_) vkEndCommandBuffer(cmd_);
    vkDestroyFence(ctx_.device(), fence_, nullptr);
    vkFreeCommandBuffers(ctx_.device(), ctx_.commandPool(), 1, &cmd_);
}

void CommandRecorder::beginRecording() {
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    RT_VK_CHECK(vkBeginCommandBuffer(cmd_, &begin));
    recording_ = true;
    boundLayout_ = VK_NULL_HANDLE;
    if (profiler_) profiler_->reset(cmd_);
}

void CommandRecorder::bind(const ComputePipeline& pipeline) {
    vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
    boundLayout_ = pipeline.layout();
    boundWorkgroupSize_ = pipeline.workgroupSize();
}

void CommandRecorder::bindSet(VkDescriptorSet set, uint32_t setIndex) {
    if (!boundLayout_) throw std::logic_error("descriptor set bound before any pipeline was bound");
    vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, boundLayout_, setIndex, 1, &set, 0, nullptr);
}

void CommandRecorder::pushConstants(const void* data, uint32_t bytes) {
    if (!boundLayout_) throw std::logic_error("push constants recorded before any pipeline was bound");
    vkCmdPushConstants(cmd_, boundLayout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, bytes, data);
}

void CommandRecorder::dispatch(uint32_t groupsX, uint32_t groupsY, uint32_t groupsZ) {
    if (groupsX == 0 || groupsY == 0 || groupsZ == 0) return;
    vkCmdDispatch(cmd_, groupsX, groupsY, groupsZ);
}

void CommandRecorder::dispatchGroups(uint64_t groupCount) {
    if (groupCount == 0) return;
    uint64_t maxX = ctx_.info().maxComputeWorkGroupCountX;
    if (groupCount <= maxX) {
        vkCmdDispatch(cmd_, static_cast<uint32_t>(groupCount), 1, 1);
        return;
    }
    uint64_t y = (groupCount + maxX - 1) / maxX;
    if (y > maxX) throw std::runtime_error("dispatch of " + std::to_string(groupCount) + " workgroups is too large");
    vkCmdDispatch(cmd_, static_cast<uint32_t>(maxX), static_cast<uint32_t>(y), 1);
}

void CommandRecorder::dispatchThreads(uint64_t threadCount) {
    if (!boundWorkgroupSize_) throw std::logic_error("dispatchThreads before any pipeline was bound");
    dispatchGroups((threadCount + boundWorkgroupSize_ - 1) / boundWorkgroupSize_);
}

void CommandRecorder::dispatchIndirect(const Buffer& args, VkDeviceSize offset) {
    vkCmdDispatchIndirect(cmd_, args.handle(), offset);
}

void CommandRecorder::barrier() {
    VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                      VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT |
                      VK_ACCESS_UNIFORM_READ_BIT;
    vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                             VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                         0, 1, &b, 0, nullptr, 0, nullptr);
}

void CommandRecorder::fill(const Buffer& buffer, uint32_t value, VkDeviceSize offset, VkDeviceSize bytes) {
    if (bytes == VK_WHOLE_SIZE) bytes = buffer.sizeBytes() - offset;
    if (bytes == 0) return;
    if (offset % 4 != 0 || bytes % 4 != 0) throw std::logic_error("fill of buffer '" + buffer.name() + "' is not 4-byte aligned");
    vkCmdFillBuffer(cmd_, buffer.handle(), offset, bytes, value);
}

void CommandRecorder::copy(const Buffer& src, const Buffer& dst, VkDeviceSize bytes, VkDeviceSize srcOffset,
                           VkDeviceSize dstOffset) {
    if (bytes == 0) return;
    VkBufferCopy region{srcOffset, dstOffset, bytes};
    vkCmdCopyBuffer(cmd_, src.handle(), dst.handle(), 1, &region);
}

CommandRecorder::Scope::Scope(CommandRecorder& rec, std::string_view name) : rec_(rec) {
    if (rec_.profiler_) rec_.profiler_->begin(rec_.cmd_, name);
}

CommandRecorder::Scope::~Scope() {
    if (rec_.profiler_) rec_.profiler_->end(rec_.cmd_);
}

void CommandRecorder::submitAndWait(StageTimes* times) {
    // Device writes become visible to host reads of mapped memory once the fence signals.
    VkMemoryBarrier toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    toHost.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0, nullptr, 0, nullptr);
    RT_VK_CHECK(vkEndCommandBuffer(cmd_));
    recording_ = false;
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd_;
    RT_VK_CHECK(vkResetFences(ctx_.device(), 1, &fence_));
    RT_VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &submit, fence_));
    RT_VK_CHECK(vkWaitForFences(ctx_.device(), 1, &fence_, VK_TRUE, UINT64_MAX));
    if (profiler_) {
        StageTimes discard;
        profiler_->collect(times ? *times : discard);
    }
    RT_VK_CHECK(vkResetCommandBuffer(cmd_, 0));
    beginRecording();
}

}  // namespace rt
