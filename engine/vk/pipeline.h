#pragma once
// A compute pipeline built from embedded SPIR-V through the context's pipeline cache.
// Specialization constant 0 is the workgroup size and 1 the subgroup size (see shaders/lib/common.glsl);
// a pass appends its own constants from id 2 on.
#include <vulkan/vulkan.h>

#include <span>
#include <string>
#include <vector>

namespace rt {

class Context;

struct PipelineDesc {
    std::string shader;                 // embedded name, e.g. "prims/scan_reduce"
    uint32_t workgroupSize = 64;
    uint32_t pushConstantBytes = 0;
    std::vector<uint32_t> extraSpecConstants;  // ids 2, 3, ...
    std::vector<VkDescriptorSetLayout> setLayouts;
};

class ComputePipeline {
public:
    ComputePipeline() = default;
    ComputePipeline(const Context& ctx, const PipelineDesc& desc);
    ~ComputePipeline();
    ComputePipeline(ComputePipeline&& other) noexcept;
    ComputePipeline& operator=(ComputePipeline&& other) noexcept;
    ComputePipeline(const ComputePipeline&) = delete;
    ComputePipeline& operator=(const ComputePipeline&) = delete;

    VkPipeline handle() const { return pipeline_; }
    VkPipelineLayout layout() const { return layout_; }
    uint32_t workgroupSize() const { return workgroupSize_; }
    uint32_t pushConstantBytes() const { return pushConstantBytes_; }
    const std::string& name() const { return name_; }

private:
    void release();

    const Context* ctx_ = nullptr;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    uint32_t workgroupSize_ = 0;
    uint32_t pushConstantBytes_ = 0;
    std::string name_;
};

}  // namespace rt
