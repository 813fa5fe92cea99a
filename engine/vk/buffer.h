#pragma once
// A VkBuffer with its own memory, move-only, always usable as a storage buffer, a transfer source and
// destination and through its device address (how shaders reach it, past maxStorageBufferRange too).
#include <vulkan/vulkan.h>

#include <span>
#include <string>
#include <vector>

namespace rt {

class Context;

enum class MemoryUsage {
    DeviceLocal,  // fastest for the GPU; upload()/download() stage through host memory when not mappable
    Upload,       // host-visible, written by the CPU, read by the GPU
    Readback,     // host-visible and cached, written by the GPU, read by the CPU
};

class Buffer {
public:
    Buffer() = default;
    Buffer(const Context& ctx, VkDeviceSize sizeBytes, MemoryUsage usage, const std::string& debugName,
           VkBufferUsageFlags extraUsage = 0);
    ~Buffer();
    Buffer(Buffer&& other) noexcept;
    Buffer& operator=(Buffer&& other) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize sizeBytes() const { return size_; }
    VkDeviceAddress address() const { return address_; }
    const std::string& name() const { return name_; }
    VkBufferUsageFlags usage() const { return usage_; }  // everything it was created for
    bool valid() const { return buffer_ != VK_NULL_HANDLE; }
    // Non-null when the memory is host-visible and coherent (always for Upload/Readback; for DeviceLocal on
    // unified-memory devices such as lavapipe).
    void* mapped() const { return mapped_; }

    void upload(const void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);
    void download(void* out, VkDeviceSize bytes, VkDeviceSize offset = 0) const;

    template <class T>
    void upload(std::span<const T> values, VkDeviceSize offset = 0) {
        upload(values.data(), values.size_bytes(), offset);
    }
    template <class T>
    void upload(const std::vector<T>& values, VkDeviceSize offset = 0) {
        upload(values.data(), values.size() * sizeof(T), offset);
    }
    template <class T>
    std::vector<T> download(size_t count, VkDeviceSize offset = 0) const {
        std::vector<T> values(count);
        download(values.data(), count * sizeof(T), offset);
        return values;
    }

private:
    void release();
    void checkRange(VkDeviceSize bytes, VkDeviceSize offset, const char* what) const;

    const Context* ctx_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    VkDeviceAddress address_ = 0;
    void* mapped_ = nullptr;
    VkBufferUsageFlags usage_ = 0;
    std::string name_;
};

}  // namespace rt
