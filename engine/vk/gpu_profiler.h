#pragma once
// GPU timestamp scopes with hierarchical names: begin("bvh") then begin("morton") times "bvh/morton".
// Timestamps are written at BOTTOM_OF_PIPE on both sides, so a scope measures from the moment all earlier
// work finished to the moment its own work finished: serial stage times, as a stage table needs.
#include <vulkan/vulkan.h>

#include <string>
#include <string_view>
#include <vector>

#include "engine/stats/stage_times.h"

namespace rt {

class Context;

class GpuProfiler {
public:
    explicit GpuProfiler(const Context& ctx, uint32_t maxScopes = 4096);
    ~GpuProfiler();
    GpuProfiler(const GpuProfiler&) = delete;
    GpuProfiler& operator=(const GpuProfiler&) = delete;

    // Called by CommandRecorder at the start of a recording; forgets scopes not yet collected.
    void reset(VkCommandBuffer cmd);
    void begin(VkCommandBuffer cmd, std::string_view name);
    void end(VkCommandBuffer cmd);
    // After the submit has completed: adds every closed scope's duration to `into`.
    void collect(StageTimes& into);
    std::string currentPath() const;

private:
    struct Scope {
        std::string name;
        int depth;
        uint32_t beginQuery;
        uint32_t endQuery;
    };

    const Context& ctx_;
    VkQueryPool pool_ = VK_NULL_HANDLE;
    uint32_t capacity_;
    uint32_t used_ = 0;
    uint64_t validMask_;
    double periodMs_;
    bool warnedFull_ = false;
    std::vector<Scope> scopes_;
    std::vector<size_t> open_;  // indices into scopes_ (or SIZE_MAX for a scope without queries)
};

}  // namespace rt
