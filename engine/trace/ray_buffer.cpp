#include "engine/trace/ray_buffer.h"

#include <algorithm>
#include <stdexcept>

#include "engine/vk/context.h"
#include "shaders/shared/trace.h"

namespace rt {

std::vector<BindingDesc> traceRayBindings() {
    return {{gpu::kTraceBindingRays, BindingKind::UniformTexelBuffer}};
}

RayBuffer::RayBuffer(const Context& ctx, uint32_t capacity, const std::string& debugName)
    : capacity_(std::max(capacity, 1u)) {
    uint64_t texels = uint64_t{capacity_} * gpu::kTraceTexelsPerRay;
    if (texels > ctx.info().maxTexelBufferElements)
        throw std::runtime_error(
            "a batch of " + std::to_string(capacity_) + " rays needs " + std::to_string(texels) +
            " texels, more than this device's maxTexelBufferElements (" +
            std::to_string(ctx.info().maxTexelBufferElements) + "); trace fewer rays at once");
    buffer_ = Buffer(ctx, uint64_t{capacity_} * sizeof(gpu::Ray), MemoryUsage::DeviceLocal, debugName,
                     VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
    view_ = TexelBufferView(ctx, buffer_, VK_FORMAT_R32G32B32A32_UINT,
                            sizeof(gpu::Ray) / gpu::kTraceTexelsPerRay, debugName + "-view");
    set_ = BindingSet(ctx, traceRayBindings(), debugName + "-set");
    set_.writeTexelBuffer(gpu::kTraceBindingRays, view_);
}

void RayBuffer::upload(std::span<const gpu::Ray> rays) {
    if (rays.size() > capacity_)
        throw std::logic_error("RayBuffer '" + buffer_.name() + "' holds " + std::to_string(capacity_) +
                               " rays, asked to take " + std::to_string(rays.size()));
    if (!rays.empty()) buffer_.upload(rays);
}

}  // namespace rt
