#pragma once
// Descriptor sets for what device addresses cannot express: texel buffers (texelFetch on a samplerBuffer,
// measured 1.5-1.9x faster than storage-buffer loads for BVH nodes on lavapipe), sampled images, and
// storage buffers where a pass moves vectors (llvmpipe loops over the lanes once per component of a
// buffer-reference access, but once per access of a descriptor-bound storage buffer).
// A BindingSet owns its layout, pool and one set; passes add it to PipelineDesc::setLayouts and bind it
// with CommandRecorder::bindSet.
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

namespace rt {

class Buffer;
class Context;

// A formatted view of a buffer, for a samplerBuffer in GLSL. Move-only.
class TexelBufferView {
public:
    TexelBufferView() = default;
    // `format` is the texel format, e.g. VK_FORMAT_R32G32B32A32_SFLOAT for vec4 texels. The buffer needs
    // VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT (Buffer's extraUsage).
    TexelBufferView(const Context& ctx, const Buffer& buffer, VkFormat format, VkDeviceSize texelBytes,
                    const std::string& debugName);
    ~TexelBufferView();
    TexelBufferView(TexelBufferView&& other) noexcept;
    TexelBufferView& operator=(TexelBufferView&& other) noexcept;
    TexelBufferView(const TexelBufferView&) = delete;
    TexelBufferView& operator=(const TexelBufferView&) = delete;

    VkBufferView handle() const { return view_; }

private:
    void release();
    const Context* ctx_ = nullptr;
    VkBufferView view_ = VK_NULL_HANDLE;
};

enum class BindingKind {
    UniformTexelBuffer,
    CombinedImageSampler,
    StorageBuffer,
    UniformBuffer,
    StorageTexelBuffer
};

struct BindingDesc {
    uint32_t binding;
    BindingKind kind;
    uint32_t count = 1;  // array size (e.g. a texture table)
};

class BindingSet {
public:
    BindingSet() = default;
    BindingSet(const Context& ctx, const std::vector<BindingDesc>& bindings, const std::string& debugName);
    ~BindingSet();
    BindingSet(BindingSet&& other) noexcept;
    BindingSet& operator=(BindingSet&& other) noexcept;
    BindingSet(const BindingSet&) = delete;
    BindingSet& operator=(const BindingSet&) = delete;

    VkDescriptorSetLayout layout() const { return layout_; }
    VkDescriptorSet set() const { return set_; }

    void writeTexelBuffer(uint32_t binding, const TexelBufferView& view, uint32_t arrayElement = 0);
    // A storage texel buffer (imageLoad / imageStore on an imageBuffer): the view's buffer needs
    // VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT.
    void writeStorageTexelBuffer(uint32_t binding, const TexelBufferView& view);
    void writeImage(uint32_t binding, VkImageView view, VkSampler sampler, uint32_t arrayElement = 0);
    // bytes [offset, offset + range) of `buffer`; range at most the device's maxStorageBufferRange.
    void writeStorageBuffer(uint32_t binding, const Buffer& buffer, VkDeviceSize offset, VkDeviceSize range);
    // bytes [offset, offset + range) of `buffer` (made with VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT); range at
    // most the device's maxUniformBufferRange.
    void writeUniformBuffer(uint32_t binding, const Buffer& buffer, VkDeviceSize offset, VkDeviceSize range);

private:
    void release();
    void writeBuffer(uint32_t binding, const Buffer& buffer, VkDeviceSize offset, VkDeviceSize range,
                     VkDescriptorType type);
    // One descriptor of `type` at (binding, arrayElement) of this set; the caller points it at the resource.
    VkWriteDescriptorSet describe(uint32_t binding, uint32_t arrayElement, VkDescriptorType type) const;
    const Context* ctx_ = nullptr;
    VkDescriptorSetLayout layout_ = VK_NULL_HANDLE;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace rt
