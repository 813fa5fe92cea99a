#include "engine/vk/buffer.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "engine/vk/check.h"
#include "engine/vk/context.h"

namespace rt {
namespace {
// Large transfers go through a bounded staging buffer so an upload never doubles peak host memory.
constexpr VkDeviceSize kStagingChunkBytes = 64ull << 20;

std::string mib(VkDeviceSize bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB"; }
}  // namespace

Buffer::Buffer(const Context& ctx, VkDeviceSize sizeBytes, MemoryUsage usage, const std::string& debugName,
               VkBufferUsageFlags extraUsage)
    : ctx_(&ctx), size_(sizeBytes), name_(debugName) {
    const DeviceInfo& info = ctx.info();
    if (info.maxMemoryAllocationSize && sizeBytes > info.maxMemoryAllocationSize) {
        throw std::runtime_error("buffer '" + debugName + "' needs " + mib(sizeBytes) +
                                 ", more than the device's largest allocation (" +
                                 mib(info.maxMemoryAllocationSize) + ")");
    }
    // Vulkan forbids zero-sized buffers; an empty one still gets a valid handle and address.
    VkDeviceSize allocSize = std::max<VkDeviceSize>(sizeBytes, 16);
    VkBufferCreateInfo bufferInfo{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bufferInfo.size = allocSize;
    bufferInfo.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                       VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT |
                       VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | extraUsage;
    bufferInfo.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    usage_ = bufferInfo.usage;
    VkDevice device = ctx.device();
    try {
        RT_VK_CHECK(vkCreateBuffer(device, &bufferInfo, nullptr, &buffer_));
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(device, buffer_, &req);

        VkMemoryPropertyFlags required = 0, preferred = 0;
        switch (usage) {
            case MemoryUsage::DeviceLocal:
                preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
                break;
            case MemoryUsage::Upload:
                required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
                preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
                break;
            case MemoryUsage::Readback:
                required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
                preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
                break;
        }
        uint32_t typeIndex = ctx.findMemoryType(req.memoryTypeBits, required, preferred);
        VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
        flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
        VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        alloc.pNext = &flags;
        alloc.allocationSize = req.size;
        alloc.memoryTypeIndex = typeIndex;
        VkResult r = vkAllocateMemory(device, &alloc, nullptr, &memory_);
        if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) {
            throw VulkanError("the Vulkan device ran out of memory allocating " + mib(sizeBytes) + " for buffer '" +
                                  debugName + "'",
                              r);
        }
        RT_VK_CHECK(r);
        RT_VK_CHECK(vkBindBufferMemory(device, buffer_, memory_, 0));
        if (ctx.memoryTypeIsHostVisible(typeIndex))
            RT_VK_CHECK(vkMapMemory(device, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));
        VkBufferDeviceAddressInfo addressInfo{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
        addressInfo.buffer = buffer_;
        address_ = vkGetBufferDeviceAddress(device, &addressInfo);
        ctx.setDebugName(VK_OBJECT_TYPE_BUFFER, reinterpret_cast<uint64_t>(buffer_), debugName);
    } catch (...) {
        release();
        throw;
    }
}

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& other) noexcept { *this = std::move(other); }

Buffer& Buffer::operator=(Buffer&& other) noexcept {
    if (this != &other) {
        release();
        ctx_ = std::exchange(other.ctx_, nullptr);
        buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
        memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
        size_ = std::exchange(other.size_, 0);
        address_ = std::exchange(other.address_, 0);
        mapped_ = std::exchange(other.mapped_, nullptr);
        usage_ = std::exchange(other.usage_, 0);
        name_ = std::move(other.name_);
    }
    return *this;
}

void Buffer::release() {
    if (!ctx_) return;
    VkDevice device = ctx_->device();
    if (buffer_) vkDestroyBuffer(device, buffer_, nullptr);
    if (memory_) vkFreeMemory(device, memory_, nullptr);  // unmaps implicitly
    buffer_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
    mapped_ = nullptr;
    address_ = 0;
}

void Buffer::checkRange(VkDeviceSize bytes, VkDeviceSize offset, const char* what) const {
    if (offset > size_ || bytes > size_ - offset) {
        throw std::out_of_range(std::string(what) + " of " + std::to_string(bytes) + " bytes at offset " +
                                std::to_string(offset) + " overruns buffer '" + name_ + "' of " +
                                std::to_string(size_) + " bytes");
    }
}

void Buffer::upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset) {
    checkRange(bytes, offset, "upload");
    if (bytes == 0) return;
    if (mapped_) {
        std::memcpy(static_cast<char*>(mapped_) + offset, data, bytes);
        return;
    }
    Buffer staging(*ctx_, std::min(bytes, kStagingChunkBytes), MemoryUsage::Upload, name_ + "/staging-upload");
    for (VkDeviceSize done = 0; done < bytes;) {
        VkDeviceSize chunk = std::min(bytes - done, kStagingChunkBytes);
        std::memcpy(staging.mapped(), static_cast<const char*>(data) + done, chunk);
        ctx_->submitAndWait([&](VkCommandBuffer cmd) {
            VkBufferCopy region{0, offset + done, chunk};
            vkCmdCopyBuffer(cmd, staging.handle(), buffer_, 1, &region);
        });
        done += chunk;
    }
}

void Buffer::download(void* out, VkDeviceSize bytes, VkDeviceSize offset) const {
    checkRange(bytes, offset, "download");
    if (bytes == 0) return;
    if (mapped_) {
        std::memcpy(out, static_cast<const char*>(mapped_) + offset, bytes);
        return;
    }
    Buffer staging(*ctx_, std::min(bytes, kStagingChunkBytes), MemoryUsage::Readback, name_ + "/staging-readback");
    for (VkDeviceSize done = 0; done < bytes;) {
        VkDeviceSize chunk = std::min(bytes - done, kStagingChunkBytes);
        ctx_->submitAndWait([&](VkCommandBuffer cmd) {
            VkBufferCopy region{offset + done, 0, chunk};
            vkCmdCopyBuffer(cmd, buffer_, staging.handle(), 1, &region);
        });
        std::memcpy(static_cast<char*>(out) + done, staging.mapped(), chunk);
        done += chunk;
    }
}

}  // namespace rt
