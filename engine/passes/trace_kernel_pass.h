#pragma once
// What the closest-hit and the any-hit pass share: the pipeline options (stack size, loop structure,
// statistics), the launch description and the recording. TraceClosestPass and TraceAnyPass pick the kernel.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_node.h"
#include "shaders/shared/ray.h"
#include "shaders/shared/trace.h"

namespace rt {

class Buffer;
class CommandRecorder;
class RayBuffer;
class Context;

// The loop structure the trace kernels use unless told otherwise, chosen by measurement on lavapipe
// (docs/trace.md, "Loop structure").
inline constexpr uint32_t kDefaultTraceLoop = gpu::kTraceLoopSpeculative;
// Trees deeper than this (long runs of equal Morton codes, degenerate input) need a pass built with their
// own TraceGeometryView::stackEntries; record() refuses a tree that does not fit.
inline constexpr uint32_t kDefaultTraceStackEntries = 64;
// The packet loop (gpu::kTraceLoopPacket) unrolls its register stack: at most this many registers per
// lane, i.e. stackEntries <= kMaxPacketStackRegisters * subgroup size.
inline constexpr uint32_t kMaxPacketStackRegisters = 64;

struct TracePassOptions {
    // Stack entries in all (kTraceRegisterWindow in registers, the rest in shared memory); must be >=
    // TraceGeometryView::stackEntries.
    uint32_t stackEntries = kDefaultTraceStackEntries;
    uint32_t loop = kDefaultTraceLoop;  // gpu::kTraceLoop*
    bool statistics = false;            // per-ray and per-subgroup counters; off = no counting code at all
    // Halved (down to the subgroup size) until the shared-memory part of the stack fits the device.
    uint32_t workgroupSize = gpu::kTraceWorkgroupSize;
    // Specialization constants of a kernel built on lib/traverse.glsl, ids 6, 7, ... (the path tracer's
    // feature mask, shared/pt.h).
    std::vector<uint32_t> kernelSpecConstants;
};

// The part of a TraceGeometry that a trace pass reads (engine/trace/trace_geometry.h makes one).
struct TraceGeometryView {
    VkDescriptorSet set = VK_NULL_HANDLE;  // nodes + triangles, layout traceGeometryBindings()
    uint32_t rootIndex = gpu::kBvhRootIndex;
    uint32_t stackEntries = 0;  // stack entries traversal of this tree can need (depth bound - 1)
};

// The descriptor layout of a TraceGeometryView's set: two uniform texel buffers.
std::vector<BindingDesc> traceGeometryBindings();

struct TraceLaunch {
    const RayBuffer* rays = nullptr;         // rayCount gpu::Ray (set 1 of the kernels)
    Buffer* results = nullptr;               // closest: rayCount gpu::Hit; any: rayCount uint
    uint32_t rayCount = 0;                   // threads dispatched; with deviceRayCount, the queue's capacity
    const Buffer* deviceRayCount = nullptr;  // optional: a uint on the GPU, the rays actually traced
    VkDeviceSize deviceRayCountOffset = 0;
    Buffer* truncated = nullptr;   // optional uint counter, incremented (never reset) per unfinished ray
    Buffer* rayStats = nullptr;    // statistics only: rayCount gpu::TraceRayStats
    Buffer* groupStats = nullptr;  // statistics only: traceGroupStatsCount() gpu::TraceGroupStats, zeroed
};

// Entries a TraceLaunch::groupStats buffer needs: one per subgroup of rays.
uint32_t traceGroupStatsCount(const Context& ctx, uint32_t rayCount);

class TraceKernelPass {
public:
    // `shader`: "trace/trace_closest", "trace/trace_any" or a kernel built on lib/traverse.glsl the same
    // way (the path tracer's); `resultBytes`: bytes per ray of the output. `extraSetLayouts` are the
    // layouts of sets 2, 3, ... that such a kernel also reads.
    TraceKernelPass(const Context& ctx, const std::string& shader, uint32_t resultBytes,
                    const TracePassOptions& options,
                    const std::vector<VkDescriptorSetLayout>& extraSetLayouts = {});
    // One timing scope `scopeName` and one dispatch of launch.rayCount threads. `extraSets` are bound
    // at sets 2, 3, ...
    void record(CommandRecorder& rec, const TraceGeometryView& geometry, const TraceLaunch& launch,
                const char* scopeName, std::span<const VkDescriptorSet> extraSets = {}) const;
    // The same with the dispatch size and the interleaved group order computed on the GPU: a
    // VkDispatchIndirectCommand at `args` + `argsOffset` (x * y groups of workgroupSize() threads) and
    // the uvec2 (groupStride, groupCount) at `groupOrder`. launch.rayCount is the capacity the buffers
    // are checked against; launch.deviceRayCount the rays actually traced.
    void recordIndirect(CommandRecorder& rec, const TraceGeometryView& geometry, const TraceLaunch& launch,
                        const Buffer& args, VkDeviceSize argsOffset, VkDeviceAddress groupOrder,
                        const char* scopeName, std::span<const VkDescriptorSet> extraSets = {}) const;
    const TracePassOptions& options() const { return options_; }
    uint32_t workgroupSize() const { return pipeline_.workgroupSize(); }

private:
    gpu::TracePush makePush(CommandRecorder& rec, const TraceGeometryView& geometry,
                            const TraceLaunch& launch) const;
    void bindAll(CommandRecorder& rec, const TraceGeometryView& geometry, const TraceLaunch& launch,
                 std::span<const VkDescriptorSet> extraSets) const;

    BindingSet layoutSet_;  // owns the set layout the pipeline is built with (sets are compatible by layout)
    BindingSet rayLayoutSet_;  // the same for set 1, a RayBuffer's
    ComputePipeline pipeline_;
    TracePassOptions options_;
    uint32_t resultBytes_;
    std::string shader_;
};

}  // namespace rt
