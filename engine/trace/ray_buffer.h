#pragma once
// A batch of rays (gpu::Ray, shaders/shared/ray.h) that the trace kernels read as texels: the buffer, an
// RGBA32UI view of it (two texels per ray; integer texels pass every bit through, denormals and NaNs too) and
// the descriptor set a TraceLaunch binds as set 1 (traceRayBindings()). Passes that write rays (camera rays,
// a sorter's permutation) write buffer() by its device address as before.
//
// Why texels: on lavapipe a texelFetch gathers the 8 lanes' 16-byte halves with independent, branch-free
// loads, where a buffer-reference load is one loop over the lanes, testing each lane's mask, per 64-bit
// word. Reading the ray as two texels instead of four 64-bit words traced 1.03-1.45x as fast, most on small
// scenes where the per-ray work is a large share (docs/trace.md, "Rays through texel views").
#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/vk/buffer.h"
#include "engine/vk/descriptors.h"
#include "shaders/shared/ray.h"

namespace rt {

class Context;

// The layout of a RayBuffer's set: binding 0, the rays as a uniform texel buffer.
std::vector<BindingDesc> traceRayBindings();

class RayBuffer {
public:
    RayBuffer() = default;
    // Room for `capacity` rays (at least one). Throws if 2 * capacity exceeds the device's
    // maxTexelBufferElements.
    RayBuffer(const Context& ctx, uint32_t capacity, const std::string& debugName);
    RayBuffer(RayBuffer&&) noexcept = default;
    RayBuffer& operator=(RayBuffer&&) noexcept = default;

    uint32_t capacity() const { return capacity_; }
    const Buffer& buffer() const { return buffer_; }
    Buffer& buffer() { return buffer_; }
    VkDescriptorSet set() const { return set_.set(); }
    // Copies rays[0 ..) to the start of the buffer (submits and waits); at most capacity() rays.
    void upload(std::span<const gpu::Ray> rays);

private:
    Buffer buffer_;
    TexelBufferView view_;
    BindingSet set_;
    uint32_t capacity_ = 0;
};

}  // namespace rt
