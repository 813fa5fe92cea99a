#pragma once
// Where a ray-reordering pass plugs into the wavefront path tracer: before each extension stage and before
// each shadow stage the renderer hands the queue to a RayReorder, which may permute its entries (rays,
// slots, and for shadow rays their contributions) in place, in the same command buffer. Every random
// number is keyed by (pixel, sample, dimension), never by queue position, so a permutation changes the
// order of work and never the image (shaders/shared/pt.h).
#include <vulkan/vulkan.h>

#include <cstdint>
#include <glm/glm.hpp>

namespace rt {

class Buffer;
class CommandRecorder;
class RayBuffer;

struct RayQueueView {
    RayBuffer* rays = nullptr;            // capacity entries
    Buffer* slots = nullptr;              // uint per entry
    Buffer* payload = nullptr;            // shadow queue: vec4 contribution per entry; else null
    const Buffer* counters = nullptr;     // the length is the uint at countWord
    uint32_t countWord = 0;
    uint32_t capacity = 0;
    uint32_t bounce = 0;
    bool shadow = false;
    glm::vec3 sceneMin{0.0f};  // the scene's bounds, for the hash's origin grid
    glm::vec3 sceneMax{0.0f};
};

class RayReorder {
public:
    virtual ~RayReorder() = default;
    // Records the reordering of `queue` into `rec` (its own timing scopes, e.g. "sort/hash"); the caller
    // puts a barrier after it.
    virtual void record(CommandRecorder& rec, const RayQueueView& queue) = 0;
};

}  // namespace rt
