#include "engine/vk/descriptors.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

#include "engine/vk/buffer.h"
#include "engine/vk/check.h"
#include "engine/vk/context.h"

namespace rt {
namespace {
VkDescriptorType descriptorType(BindingKind kind) {
    switch (kind) {
        case BindingKind::UniformTexelBuffer:
            return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        case BindingKind::StorageBuffer:
            return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        case BindingKind::UniformBuffer:
            return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        case BindingKind::StorageTexelBuffer:
            return VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
        case BindingKind::CombinedImageSampler:
            break;
    }
    return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
}
}  // namespace

TexelBufferView::TexelBufferView(const Context& ctx, const Buffer& buffer, VkFormat format, VkDeviceSize texelBytes,
                                 const std::string& debugName)
    : ctx_(&ctx) {
    VkDeviceSize texels = buffer.sizeBytes() / texelBytes;
    if (texels > ctx.info().maxTexelBufferElements)
        throw std::runtime_error("texel buffer '" + debugName + "' has " + std::to_string(texels) +
                                 " texels, more than the device's maxTexelBufferElements (" +
                                 std::to_string(ctx.info().maxTexelBufferElements) + ")");
    VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    info.buffer = buffer.handle();
    info.format = format;
    info.offset = 0;
    info.range = std::max<VkDeviceSize>(texels, 1) * texelBytes;
    RT_VK_CHECK(vkCreateBufferView(ctx.device(), &info, nullptr, &view_));
    ctx.setDebugName(VK_OBJECT_TYPE_BUFFER_VIEW, reinterpret_cast<uint64_t>(view_), debugName);
}

TexelBufferView::~TexelBufferView() { release(); }
TexelBufferView::TexelBufferView(TexelBufferView&& other) noexcept { *this = std::move(other); }
TexelBufferView& TexelBufferView::operator=(TexelBufferView&& other) noexcept {
    if (this != &other) {
        release();
        ctx_ = std::exchange(other.ctx_, nullptr);
        view_ = std::exchange(other.view_, VK_NULL_HANDLE);
    }
    return *this;
}
void TexelBufferView::release() {
    if (ctx_ && view_) vkDestroyBufferView(ctx_->device(), view_, nullptr);
    view_ = VK_NULL_HANDLE;
}

BindingSet::BindingSet(const Context& ctx, const std::vector<BindingDesc>& bindings, const std::string& debugName)
    : ctx_(&ctx) {
    std::vector<VkDescriptorSetLayoutBinding> layoutBindings;
    std::map<VkDescriptorType, uint32_t> counts;
    for (const BindingDesc& b : bindings) {
        layoutBindings.push_back({b.binding, descriptorType(b.kind), b.count, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
        counts[descriptorType(b.kind)] += b.count;
    }
    try {
        VkDescriptorSetLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        layoutInfo.bindingCount = static_cast<uint32_t>(layoutBindings.size());
        layoutInfo.pBindings = layoutBindings.data();
        RT_VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &layoutInfo, nullptr, &layout_));
        std::vector<VkDescriptorPoolSize> sizes;
        for (auto [type, count] : counts) sizes.push_back({type, count});
        VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        poolInfo.maxSets = 1;
        poolInfo.poolSizeCount = static_cast<uint32_t>(sizes.size());
        poolInfo.pPoolSizes = sizes.data();
        RT_VK_CHECK(vkCreateDescriptorPool(ctx.device(), &poolInfo, nullptr, &pool_));
        VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        alloc.descriptorPool = pool_;
        alloc.descriptorSetCount = 1;
        alloc.pSetLayouts = &layout_;
        RT_VK_CHECK(vkAllocateDescriptorSets(ctx.device(), &alloc, &set_));
        ctx.setDebugName(VK_OBJECT_TYPE_DESCRIPTOR_SET, reinterpret_cast<uint64_t>(set_), debugName);
    } catch (...) {
        release();
        throw;
    }
}

BindingSet::~BindingSet() { release(); }
BindingSet::BindingSet(BindingSet&& other) noexcept { *this = std::move(other); }
BindingSet& BindingSet::operator=(BindingSet&& other) noexcept {
    if (this != &other) {
        release();
        ctx_ = std::exchange(other.ctx_, nullptr);
        layout_ = std::exchange(other.layout_, VK_NULL_HANDLE);
        pool_ = std::exchange(other.pool_, VK_NULL_HANDLE);
        set_ = std::exchange(other.set_, VK_NULL_HANDLE);
    }
    return *this;
}
void BindingSet::release() {
    if (!ctx_) return;
    if (pool_) vkDestroyDescriptorPool(ctx_->device(), pool_, nullptr);  // frees set_
    if (layout_) vkDestroyDescriptorSetLayout(ctx_->device(), layout_, nullptr);
    pool_ = VK_NULL_HANDLE;
    layout_ = VK_NULL_HANDLE;
    set_ = VK_NULL_HANDLE;
}

void BindingSet::writeTexelBuffer(uint32_t binding, const TexelBufferView& view, uint32_t arrayElement) {
    VkBufferView handle = view.handle();
    VkWriteDescriptorSet write = describe(binding, arrayElement, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER);
    write.pTexelBufferView = &handle;
    vkUpdateDescriptorSets(ctx_->device(), 1, &write, 0, nullptr);
}

void BindingSet::writeStorageTexelBuffer(uint32_t binding, const TexelBufferView& view) {
    VkBufferView handle = view.handle();
    VkWriteDescriptorSet write = describe(binding, 0, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER);
    write.pTexelBufferView = &handle;
    vkUpdateDescriptorSets(ctx_->device(), 1, &write, 0, nullptr);
}

void BindingSet::writeImage(uint32_t binding, VkImageView view, VkSampler sampler, uint32_t arrayElement) {
    VkDescriptorImageInfo image{sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkWriteDescriptorSet write = describe(binding, arrayElement, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
    write.pImageInfo = &image;
    vkUpdateDescriptorSets(ctx_->device(), 1, &write, 0, nullptr);
}

void BindingSet::writeStorageBuffer(uint32_t binding, const Buffer& buffer, VkDeviceSize offset,
                                    VkDeviceSize range) {
    if (range > ctx_->info().maxStorageBufferRange)
        throw std::logic_error("BindingSet::writeStorageBuffer: range above maxStorageBufferRange");
    writeBuffer(binding, buffer, offset, range, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
}

void BindingSet::writeUniformBuffer(uint32_t binding, const Buffer& buffer, VkDeviceSize offset,
                                    VkDeviceSize range) {
    if (range > ctx_->info().maxUniformBufferRange)
        throw std::logic_error("BindingSet::writeUniformBuffer: range above maxUniformBufferRange");
    writeBuffer(binding, buffer, offset, range, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
}

void BindingSet::writeBuffer(uint32_t binding, const Buffer& buffer, VkDeviceSize offset, VkDeviceSize range,
                             VkDescriptorType type) {
    VkDescriptorBufferInfo info{buffer.handle(), offset, range};
    VkWriteDescriptorSet write = describe(binding, 0, type);
    write.pBufferInfo = &info;
    vkUpdateDescriptorSets(ctx_->device(), 1, &write, 0, nullptr);
}

VkWriteDescriptorSet BindingSet::describe(uint32_t binding, uint32_t arrayElement, VkDescriptorType type) const {
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = set_;
    write.dstBinding = binding;
    write.dstArrayElement = arrayElement;
    write.descriptorCount = 1;
    write.descriptorType = type;
    return write;
}

}  // namespace rt
