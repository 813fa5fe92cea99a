#pragma once
// Where a ray-reordering pass plugs into the wavefront path tracer: before each extension stage and before
// each shadow stage the renderer hands the queue to a RayReorder, which may permute its entries (rays,
// slots, and for shadow rays their contributions) in place, in the same command buffer, or hand the trace
// stage an order to trace the queue in (a TraceOrder: a permutation of the queue and packets, one
// work-group each). Every random number is keyed by (pixel, sample, dimension), never by queue position,
// so a permutation changes the order of work and never the image (shaders/shared/pt.h).
#include <vulkan/vulkan.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <string>

namespace rt {

class Buffer;
class CommandRecorder;
class RayBuffer;
class StageTimes;

struct RayQueueView {
    RayBuffer* rays = nullptr;         // capacity entries
    Buffer* slots = nullptr;           // uint per entry
    Buffer* payload = nullptr;         // shadow queue: vec4 contribution per entry; else null
    const Buffer* counters = nullptr;  // the length is the uint at countWord
    uint32_t countWord = 0;
    uint32_t capacity = 0;
    uint32_t bounce = 0;
    bool shadow = false;
    glm::vec3 sceneMin{0.0f};  // the scene's bounds, for the hash's origin grid
    glm::vec3 sceneMax{0.0f};
    // The trace stage that follows: its work-group size (a packet never holds more rays) and its timing
    // scope's full name (e.g. "pt/bounce2/extend"), which batchFinished's times report it under. The
    // reorder's own scopes nest under the scope open at record(), `stagePrefix` (e.g. "pt/bounce2").
    uint32_t traceWorkgroupSize = 0;
    std::string stagePrefix;
    std::string traceStage;
};

// How the trace stage after a reorder runs. Without `args`, over the queue as it is, with the renderer's
// own dispatch: nothing was reordered, or the queue itself was permuted in place. With it, with the
// indirect dispatch at args + argsOffset, in the order of the gpu::RaySortTraceOrder at `order`
// (shaders/shared/raysort.h), which the trace kernels read when built with kRaySortSpecTraceOrder = 1.
struct TraceOrder {
    const Buffer* args = nullptr;
    VkDeviceSize argsOffset = 0;
    VkDeviceAddress order = 0;
    bool reordered() const { return args != nullptr; }
};

class RayReorder {
public:
    virtual ~RayReorder() = default;
    // Called at the start of every render() (the warm-up's too): what a reorder learns from measuring a
    // render starts over. `maxDepth`: the render's last bounce; `batches`: how many batches it takes.
    virtual void beginRender(uint32_t maxDepth, uint64_t batches) {
        (void)maxDepth;
        (void)batches;
    }
    // Records the reordering of `queue` into `rec` (its own timing scopes, e.g. "sort/hash"); the caller
    // puts a barrier after it and traces as the answer says. Called for every queue of every bounce,
    // whether it reorders it or not.
    virtual TraceOrder record(CommandRecorder& rec, const RayQueueView& queue) = 0;
    // After each batch's submit: that batch's GPU stage times (null when the render has no profiler, as
    // in the warm-up), with the trace stages and the reorder's own scopes.
    virtual void batchFinished(const StageTimes* batchTimes) { (void)batchTimes; }
};

}  // namespace rt
