#include "engine/vk/pipeline.h"

#include <chrono>
#include <stdexcept>
#include <utility>

#include "engine/vk/check.h"
#include "engine/vk/context.h"
#include "shaders/embedded_shaders.h"

namespace rt {

ComputePipeline::ComputePipeline(const Context& ctx, const PipelineDesc& desc)
    : ctx_(&ctx), workgroupSize_(desc.workgroupSize), pushConstantBytes_(desc.pushConstantBytes), name_(desc.shader) {
    const DeviceInfo& info = ctx.info();
    if (desc.workgroupSize == 0 || desc.workgroupSize > info.maxComputeWorkGroupInvocations)
        throw std::runtime_error("pipeline " + desc.shader + ": workgroup size " + std::to_string(desc.workgroupSize) +
                                 " exceeds the device limit of " + std::to_string(info.maxComputeWorkGroupInvocations));
    if (desc.pushConstantBytes > 128 || desc.pushConstantBytes % 4 != 0)
        throw std::runtime_error("pipeline " + desc.shader + ": push constants must be a multiple of 4 and at most 128 bytes");
    auto start = std::chrono::steady_clock::now();
    std::span<const uint32_t> spirv = shaders::findShader(desc.shader);
    VkDevice device = ctx.device();
    VkShaderModule module = VK_NULL_HANDLE;
    try {
        VkShaderModuleCreateInfo moduleInfo{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
        moduleInfo.codeSize = spirv.size_bytes();
        moduleInfo.pCode = spirv.data();
        RT_VK_CHECK(vkCreateShaderModule(device, &moduleInfo, nullptr, &module));

        VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, desc.pushConstantBytes};
        VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
        layoutInfo.setLayoutCount = static_cast<uint32_t>(desc.setLayouts.size());
        layoutInfo.pSetLayouts = desc.setLayouts.data();
        layoutInfo.pushConstantRangeCount = desc.pushConstantBytes ? 1 : 0;
        layoutInfo.pPushConstantRanges = &range;
        RT_VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &layout_));

        std::vector<uint32_t> constants = {desc.workgroupSize, info.subgroupSize};
        constants.insert(constants.end(), desc.extraSpecConstants.begin(), desc.extraSpecConstants.end());
        std::vector<VkSpecializationMapEntry> entries;
        for (uint32_t i = 0; i < constants.size(); ++i)
            entries.push_back({i, static_cast<uint32_t>(i * sizeof(uint32_t)), sizeof(uint32_t)});
        VkSpecializationInfo spec{};
        spec.mapEntryCount = static_cast<uint32_t>(entries.size());
        spec.pMapEntries = entries.data();
        spec.dataSize = constants.size() * sizeof(uint32_t);
        spec.pData = constants.data();

        VkPipelineShaderStageCreateInfo stage{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
        stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        stage.module = module;
        stage.pName = "main";
        stage.pSpecializationInfo = &spec;
        // Pin gl_SubgroupSize to the size the shader was specialized for: devices that switch between
        // sizes (AMD 32/64, Intel 8/16/32) would otherwise break every subgroup-sized shared array.
        VkPipelineShaderStageRequiredSubgroupSizeCreateInfo required{
            VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_REQUIRED_SUBGROUP_SIZE_CREATE_INFO};
        required.requiredSubgroupSize = info.subgroupSize;
        if (ctx.canRequireSubgroupSize() && desc.workgroupSize % info.subgroupSize == 0 &&
            info.minSubgroupSize != info.maxSubgroupSize) {
            stage.pNext = &required;
            stage.flags = VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT;
        }

        VkComputePipelineCreateInfo pipelineInfo{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
        pipelineInfo.stage = stage;
        pipelineInfo.layout = layout_;
        RT_VK_CHECK(vkCreateComputePipelines(device, ctx.pipelineCache(), 1, &pipelineInfo, nullptr, &pipeline_));
        vkDestroyShaderModule(device, module, nullptr);
        module = VK_NULL_HANDLE;
        ctx.setDebugName(VK_OBJECT_TYPE_PIPELINE, reinterpret_cast<uint64_t>(pipeline_), desc.shader);
    } catch (...) {
        if (module) vkDestroyShaderModule(device, module, nullptr);
        release();
        throw;
    }
    ctx.notePipelineCreated(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

ComputePipeline::~ComputePipeline() { release(); }

ComputePipeline::ComputePipeline(ComputePipeline&& other) noexcept { *this = std::move(other); }

ComputePipeline& ComputePipeline::operator=(ComputePipeline&& other) noexcept {
    if (this != &other) {
        release();
        ctx_ = std::exchange(other.ctx_, nullptr);
        pipeline_ = std::exchange(other.pipeline_, VK_NULL_HANDLE);
        layout_ = std::exchange(other.layout_, VK_NULL_HANDLE);
        workgroupSize_ = other.workgroupSize_;
        pushConstantBytes_ = other.pushConstantBytes_;
        name_ = std::move(other.name_);
    }
    return *this;
}

void ComputePipeline::release() {
    if (!ctx_) return;
    if (pipeline_) vkDestroyPipeline(ctx_->device(), pipeline_, nullptr);
    if (layout_) vkDestroyPipelineLayout(ctx_->device(), layout_, nullptr);
    pipeline_ = VK_NULL_HANDLE;
    layout_ = VK_NULL_HANDLE;
}

}  // namespace rt
