#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/render/ray_reorder.h"
#include "engine/trace/ray_buffer.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt::bench {

// A RayReorder that only copies queues out (bounces first..last, the first batch): rendertool-bench sort's
// statistics of the path tracer's own queues.
class QueueCapture final : public RayReorder {
public:
    QueueCapture(const Context& ctx, uint32_t firstBounce, uint32_t lastBounce)
        : ctx_(ctx), firstBounce_(firstBounce), lastBounce_(lastBounce) {}
    struct Queue {
        uint32_t bounce = 0;
        bool shadow = false;
        Buffer rays, count;
    };
    void beginRender(uint32_t, uint64_t) override { queues_.clear(), done_ = false; }
    TraceOrder record(CommandRecorder& rec, const RayQueueView& q) override {
        if (done_ || q.bounce < firstBounce_ || q.bounce > lastBounce_) return {};
        Queue c;
        c.bounce = q.bounce;
        c.shadow = q.shadow;
        c.rays = Buffer(ctx_, uint64_t{q.capacity} * sizeof(gpu::Ray), MemoryUsage::DeviceLocal, "bench/captured");
        c.count = Buffer(ctx_, 16, MemoryUsage::DeviceLocal, "bench/captured-count");
        rec.copy(q.rays->buffer(), c.rays, c.rays.sizeBytes());
        rec.copy(*q.counters, c.count, 4, uint64_t{q.countWord} * 4);
        queues_.push_back(std::move(c));
        return {};
    }
    void batchFinished(const StageTimes*) override { done_ = true; }
    std::vector<gpu::Ray> rays(const Queue& q) const {
        const uint32_t n = q.count.download<uint32_t>(1)[0];
        return q.rays.download<gpu::Ray>(n);
    }
    const std::vector<Queue>& queues() const { return queues_; }

private:
    const Context& ctx_;
    uint32_t firstBounce_, lastBounce_;
    std::vector<Queue> queues_;
    bool done_ = false;
};

}  // namespace rt::bench
