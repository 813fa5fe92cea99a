#include "engine/passes/trace_kernel_pass.h"

#include <algorithm>
#include <stdexcept>

#include "engine/trace/ray_buffer.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "engine/vk/group_order.h"
#include "shaders/shared/ray.h"

namespace rt {
namespace {
void requireBytes(const Buffer* buffer, uint64_t bytes, const std::string& what, const std::string& shader) {
    if (!buffer) throw std::logic_error(shader + ": no " + what + " buffer");
    if (buffer->sizeBytes() < bytes)
        throw std::logic_error(shader + ": " + what + " buffer '" + buffer->name() + "' holds " +
                               std::to_string(buffer->sizeBytes()) + " bytes, needs " +
                               std::to_string(bytes));
}
}  // namespace

std::vector<BindingDesc> traceGeometryBindings() {
    return {{gpu::kTraceBindingNodes, BindingKind::UniformTexelBuffer},
            {gpu::kTraceBindingTriangles, BindingKind::UniformTexelBuffer}};
}

uint32_t traceGroupStatsCount(const Context& ctx, uint32_t rayCount) {
    uint32_t subgroup = ctx.subgroupSize();
    return (rayCount + subgroup - 1) / subgroup;
}

TraceKernelPass::TraceKernelPass(const Context& ctx, const std::string& shader, uint32_t resultBytes,
                                 const TracePassOptions& options,
                                 const std::vector<VkDescriptorSetLayout>& extraSetLayouts)
    : layoutSet_(ctx, traceGeometryBindings(), shader + "/layout"),
      rayLayoutSet_(ctx, traceRayBindings(), shader + "/ray-layout"),
      options_(options),
      resultBytes_(resultBytes),
      shader_(shader) {
    if (options.stackEntries == 0)
        throw std::invalid_argument(shader + ": the stack needs at least one entry");
    if (options.loop > gpu::kTraceLoopPacket)
        throw std::invalid_argument(shader + ": unknown loop structure " + std::to_string(options.loop));
    uint32_t subgroup = ctx.subgroupSize();
    if (options.workgroupSize % subgroup != 0)
        throw std::invalid_argument(shader + ": workgroup size " + std::to_string(options.workgroupSize) +
                                    " is not a multiple of the subgroup size " + std::to_string(subgroup));
    // The stack beyond the register window lives in shared memory, one column per invocation. The
    // packet loop keeps its one stack per subgroup in registers spread over the lanes instead.
    const bool packet = options.loop == gpu::kTraceLoopPacket;
    uint32_t memoryEntries =
        packet ? 1 : std::max(options.stackEntries, gpu::kTraceRegisterWindow + 1) - gpu::kTraceRegisterWindow;
    uint32_t packetRegisters = (options.stackEntries + subgroup - 1) / subgroup;
    if (packet && packetRegisters > kMaxPacketStackRegisters)
        throw std::runtime_error(shader + ": a packet traversal stack of " + std::to_string(options.stackEntries) +
                                 " entries needs " + std::to_string(packetRegisters) +
                                 " registers per lane at subgroup size " + std::to_string(subgroup) +
                                 ", more than the " + std::to_string(kMaxPacketStackRegisters) +
                                 " the packet loop unrolls; use another loop structure for this tree");
    uint32_t workgroup = options.workgroupSize;
    auto sharedBytes = [&](uint32_t wg) { return uint64_t{memoryEntries} * wg * 4; };
    while (sharedBytes(workgroup) > ctx.info().maxComputeSharedMemoryBytes && workgroup / 2 >= subgroup &&
           (workgroup / 2) % subgroup == 0)
        workgroup /= 2;
    if (sharedBytes(workgroup) > ctx.info().maxComputeSharedMemoryBytes)
        throw std::runtime_error(
            shader + ": a traversal stack of " + std::to_string(options.stackEntries) +
            " entries does not fit the device's " + std::to_string(ctx.info().maxComputeSharedMemoryBytes) +
            " bytes of shared memory even with workgroups of " + std::to_string(workgroup));
    options_.workgroupSize = workgroup;
    std::vector<VkDescriptorSetLayout> setLayouts = {layoutSet_.layout(), rayLayoutSet_.layout()};
    setLayouts.insert(setLayouts.end(), extraSetLayouts.begin(), extraSetLayouts.end());
    std::vector<uint32_t> specConstants = {memoryEntries, options.statistics ? 1u : 0u, options.loop,
                                           std::max(packetRegisters, 1u)};
    specConstants.insert(specConstants.end(), options.kernelSpecConstants.begin(), options.kernelSpecConstants.end());
    pipeline_ = ComputePipeline(ctx, PipelineDesc{shader, workgroup, sizeof(gpu::TracePush), specConstants, setLayouts});
}

gpu::TracePush TraceKernelPass::makePush(CommandRecorder& rec, const TraceGeometryView& geometry,
                                        const TraceLaunch& launch) const {
    if (geometry.set == VK_NULL_HANDLE) throw std::logic_error(shader_ + ": no geometry");
    if (geometry.stackEntries > options_.stackEntries)
        throw std::logic_error(shader_ + ": the tree needs " + std::to_string(geometry.stackEntries) +
                               " stack entries, the pass was built with " +
                               std::to_string(options_.stackEntries));
    uint64_t n = launch.rayCount;
    if (!launch.rays) throw std::logic_error(shader_ + ": no rays");
    if (launch.rays->capacity() < n)
        throw std::logic_error(shader_ + ": ray buffer '" + launch.rays->buffer().name() + "' holds " +
                               std::to_string(launch.rays->capacity()) + " rays, needs " + std::to_string(n));
    requireBytes(launch.results, n * resultBytes_, "results", shader_);
    gpu::TracePush push{};
    push.hits = launch.results->address();
    if (launch.deviceRayCount) {
        requireBytes(launch.deviceRayCount, launch.deviceRayCountOffset + 4, "ray count", shader_);
        push.rayCountAddress = launch.deviceRayCount->address() + launch.deviceRayCountOffset;
    }
    if (launch.truncated) {
        requireBytes(launch.truncated, 4, "truncated counter", shader_);
        push.truncated = launch.truncated->address();
    }
    if (options_.statistics) {
        requireBytes(launch.rayStats, n * sizeof(gpu::TraceRayStats), "ray statistics", shader_);
        requireBytes(
            launch.groupStats,
            uint64_t{traceGroupStatsCount(rec.context(), launch.rayCount)} * sizeof(gpu::TraceGroupStats),
            "group statistics", shader_);
        push.rayStats = launch.rayStats->address();
        push.groupStats = launch.groupStats->address();
    }
    push.rayCount = launch.rayCount;
    push.rootIndex = geometry.rootIndex;
    return push;
}

void TraceKernelPass::bindAll(CommandRecorder& rec, const TraceGeometryView& geometry, const TraceLaunch& launch,
                              std::span<const VkDescriptorSet> extraSets) const {
    rec.bind(pipeline_);
    rec.bindSet(geometry.set);
    rec.bindSet(launch.rays->set(), gpu::kTraceSetRays);
    for (size_t i = 0; i < extraSets.size(); ++i)
        rec.bindSet(extraSets[i], gpu::kTraceSetRays + 1 + static_cast<uint32_t>(i));
}

void TraceKernelPass::record(CommandRecorder& rec, const TraceGeometryView& geometry,
                             const TraceLaunch& launch, const char* scopeName,
                             std::span<const VkDescriptorSet> extraSets) const {
    gpu::TracePush push = makePush(rec, geometry, launch);
    uint64_t groups = (uint64_t{launch.rayCount} + pipeline_.workgroupSize() - 1) / pipeline_.workgroupSize();
    push.groupStride = interleavedGroupStride(groups);
    push.groupCount = static_cast<uint32_t>(groups);
    auto scope = rec.scope(scopeName);
    bindAll(rec, geometry, launch, extraSets);
    rec.push(push);
    rec.dispatchGroups(groups);
}

void TraceKernelPass::recordIndirect(CommandRecorder& rec, const TraceGeometryView& geometry,
                                     const TraceLaunch& launch, const Buffer& args, VkDeviceSize argsOffset,
                                     VkDeviceAddress groupOrder, const char* scopeName,
                                     std::span<const VkDescriptorSet> extraSets) const {
    if (groupOrder == 0) throw std::logic_error(shader_ + ": an indirect trace needs its group order");
    gpu::TracePush push = makePush(rec, geometry, launch);
    push.groupOrder = groupOrder;
    auto scope = rec.scope(scopeName);
    bindAll(rec, geometry, launch, extraSets);
    rec.push(push);
    rec.dispatchIndirect(args, argsOffset);
}

}  // namespace rt
