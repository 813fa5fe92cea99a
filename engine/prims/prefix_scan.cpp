#include "engine/prims/prefix_scan.h"

#include <optional>
#include <stdexcept>
#include <string>

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/prims.h"

namespace rt {
namespace {

// 2^31 elements in tiles of at least 64 take 6 levels.
constexpr uint32_t kMaxScanLevels = 8;

gpu::ScanPush basePush(const ElementCount& count) {
    gpu::ScanPush push{};
    push.countAddress = count.device;
    push.hostCount = count.host;
    push.maxCount = count.max;
    return push;
}

}  // namespace

PrefixScan::PrefixScan(const Context& ctx, const PrefixScanOptions& options)
    : shape_(prims_detail::scanShape(ctx)), timingScope_(options.timingScope) {
    prims_detail::requirePinnedSubgroupSize(ctx, "PrefixScan");
    if (options.workgroupSize != 0) {
        if (options.workgroupSize % ctx.subgroupSize() != 0)
            throw std::logic_error("PrefixScan: workgroup size " + std::to_string(options.workgroupSize) +
                                   " is not a multiple of the subgroup size " +
                                   std::to_string(ctx.subgroupSize()));
        shape_.workgroupSize = options.workgroupSize;
    }
    if (options.itemsPerThread != 0) {
        // Even, so the uint64-pair kernels never split a pair between invocations.
        if (options.itemsPerThread % 2 != 0 || options.itemsPerThread > 32)
            throw std::logic_error("PrefixScan: items per thread must be even and at most 32");
        shape_.itemsPerThread = options.itemsPerThread;
    }
    dispatchArgsPipeline_ = ComputePipeline(ctx, PipelineDesc{"prims/scan_args", 1, sizeof(gpu::ScanArgsPush)});
    dispatchArgs_ = Buffer(ctx, kMaxScanLevels * 16, MemoryUsage::DeviceLocal, "prims/scan-dispatch-args");
    for (uint32_t pairs = 0; pairs < 2; ++pairs) {
        std::vector<uint32_t> spec = {shape_.itemsPerThread, pairs};
        reduce_[pairs] = ComputePipeline(
            ctx, PipelineDesc{"prims/scan_reduce", shape_.workgroupSize, sizeof(gpu::ScanPush), spec});
        downsweep_[pairs] = ComputePipeline(
            ctx, PipelineDesc{"prims/scan_downsweep", shape_.workgroupSize, sizeof(gpu::ScanPush), spec});
    }
}

prims_detail::ScanLevels PrefixScan::levels(uint32_t maxCount) const {
    return prims_detail::planScanLevels(maxCount, shape_.tileSize(), sizeof(uint32_t));
}

VkDeviceSize PrefixScan::scratchBytes(uint32_t maxCount) const {
    return levels(maxCount).scratchBytes;
}

void PrefixScan::dispatchLevel(CommandRecorder& rec, const prims_detail::ScanLevels& levels, uint32_t level,
                               bool indirect) const {
    if (indirect) {
        rec.dispatchIndirect(dispatchArgs_, VkDeviceSize{level} * 16);
    } else {
        rec.dispatchGroups(levels.groups(level));
    }
}

void PrefixScan::recordDispatchArgs(CommandRecorder& rec, const prims_detail::ScanLevels& levels,
                                    const ElementCount& count) const {
    if (!count.onDevice()) throw std::logic_error("PrefixScan::recordDispatchArgs needs a count on the GPU");
    if (levels.top() + 1 > kMaxScanLevels) throw std::logic_error("PrefixScan: too many levels");
    gpu::ScanArgsPush push{count.device, dispatchArgs_.address(), count.max, levels.tileSize, levels.top() + 1,
                           rec.context().info().maxComputeWorkGroupCountX};
    rec.bind(dispatchArgsPipeline_);
    rec.push(push);
    rec.dispatch(1);
    rec.barrier();
}

void PrefixScan::recordReduceLevel0(CommandRecorder& rec, const prims_detail::ScanLevels& levels,
                                    VkDeviceAddress input, const ElementCount& count, bool normalize,
                                    const DeviceSpan& scratch, bool indirect) const {
    gpu::ScanPush push = basePush(count);
    push.src = input;
    push.dst = scratch.address + levels.offset[1];
    push.level = 0;
    push.flags = normalize ? gpu::kScanNormalize : 0;
    rec.bind(reduce_[input % 8 == 0 ? 1 : 0]);
    rec.push(push);
    dispatchLevel(rec, levels, 0, indirect);
    rec.barrier();
}

void PrefixScan::recordUpperLevels(CommandRecorder& rec, const prims_detail::ScanLevels& levels,
                                   const ElementCount& count, const DeviceSpan& scratch,
                                   VkDeviceAddress totalAddress, bool indirect) const {
    const uint32_t top = levels.top();
    gpu::ScanPush push = basePush(count);
    auto levelAddress = [&](uint32_t level) { return scratch.address + levels.offset[level]; };
    // Scratch levels are 256-byte aligned: always the pair kernels.
    if (top >= 2) rec.bind(reduce_[1]);
    for (uint32_t level = 1; level < top; ++level) {
        push.src = levelAddress(level);
        push.dst = levelAddress(level + 1);
        push.level = level;
        rec.push(push);
        dispatchLevel(rec, levels, level, indirect);
        rec.barrier();
    }
    // The upper levels hold tile sums: always an exclusive scan, in place, giving each tile its offset.
    rec.bind(downsweep_[1]);
    for (uint32_t level = top; level >= 1; --level) {
        push.src = levelAddress(level);
        push.dst = levelAddress(level);
        push.offsets = level == top ? 0 : levelAddress(level + 1);
        push.totalAddress = level == top ? totalAddress : 0;
        push.level = level;
        rec.push(push);
        dispatchLevel(rec, levels, level, indirect);
        rec.barrier();
    }
}

void PrefixScan::record(CommandRecorder& rec, DeviceSpan input, DeviceSpan output, ElementCount count,
                        ScanMode mode, DeviceSpan scratch, VkDeviceAddress totalAddress) const {
    requireCount(count, "PrefixScan");
    prims_detail::ScanLevels plan = levels(count.capacity());
    VkDeviceSize bytes = static_cast<VkDeviceSize>(count.capacity()) * sizeof(uint32_t);
    requireSpan(input, bytes, "PrefixScan", "the input");
    requireSpan(output, bytes, "PrefixScan", "the output");
    requireSpan(scratch, plan.scratchBytes, "PrefixScan", "the scratch");
    if (input.address != output.address && input.address < output.address + bytes &&
        output.address < input.address + bytes)
        throw std::logic_error("PrefixScan: the input and output overlap without being the same array");

    std::optional<CommandRecorder::Scope> scope;
    if (timingScope_) scope.emplace(rec, "scan");
    // A count on the GPU: each level dispatched for that count, not for count.max.
    const bool indirect = count.onDevice();
    if (indirect) recordDispatchArgs(rec, plan, count);
    if (plan.top() > 0) {
        recordReduceLevel0(rec, plan, input.address, count, /* normalize = */ false, scratch, indirect);
        recordUpperLevels(rec, plan, count, scratch, totalAddress, indirect);
    }
    gpu::ScanPush push = basePush(count);
    push.src = input.address;
    push.dst = output.address;
    push.offsets = plan.top() > 0 ? scratch.address + plan.offset[1] : 0;
    push.totalAddress = totalAddress;  // only the top level writes it: level 0 is the top when offsets == 0
    push.level = 0;
    push.flags = mode == ScanMode::Inclusive ? gpu::kScanInclusive : 0;
    bool aligned = input.address % 8 == 0 && output.address % 8 == 0;
    rec.bind(downsweep_[aligned ? 1 : 0]);
    rec.push(push);
    dispatchLevel(rec, plan, 0, indirect);
    rec.barrier();
}

}  // namespace rt
