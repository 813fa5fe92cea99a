#include "engine/prims/prefix_scan.h"

#include <stdexcept>

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/prims.h"

namespace rt {
namespace {

gpu::ScanPush basePush(const ElementCount& count) {
    gpu::ScanPush push{};
    push.countAddress = count.device;
    push.hostCount = count.host;
    push.maxCount = count.max;
    return push;
}

}  // namespace

PrefixScan::PrefixScan(const Context& ctx) : shape_(prims_detail::scanShape(ctx)) {
    prims_detail::requirePinnedSubgroupSize(ctx, "PrefixScan");
    std::vector<uint32_t> spec = {shape_.itemsPerThread};
    reduce_ = ComputePipeline(ctx, PipelineDesc{"prims/scan_reduce", shape_.workgroupSize, sizeof(gpu::ScanPush), spec});
    downsweep_ =
        ComputePipeline(ctx, PipelineDesc{"prims/scan_downsweep", shape_.workgroupSize, sizeof(gpu::ScanPush), spec});
}

prims_detail::ScanLevels PrefixScan::levels(uint32_t maxCount) const {
    return prims_detail::planScanLevels(maxCount, shape_.tileSize(), sizeof(uint32_t));
}

VkDeviceSize PrefixScan::scratchBytes(uint32_t maxCount) const { return levels(maxCount).scratchBytes; }

void PrefixScan::recordReduceLevel0(CommandRecorder& rec, const prims_detail::ScanLevels& levels,
                                    VkDeviceAddress input, const ElementCount& count, bool normalize,
                                    const DeviceSpan& scratch) const {
    gpu::ScanPush push = basePush(count);
    push.src = input;
    push.dst = scratch.address + levels.offset[1];
    push.level = 0;
    push.flags = normalize ? gpu::kScanNormalize : 0;
    rec.bind(reduce_);
    rec.push(push);
    rec.dispatchGroups(levels.groups(0));
    rec.barrier();
}

void PrefixScan::recordUpperLevels(CommandRecorder& rec, const prims_detail::ScanLevels& levels,
                                   const ElementCount& count, const DeviceSpan& scratch,
                                   VkDeviceAddress totalAddress) const {
    const uint32_t top = levels.top();
    gpu::ScanPush push = basePush(count);
    auto levelAddress = [&](uint32_t level) { return scratch.address + levels.offset[level]; };
    if (top >= 2) rec.bind(reduce_);
    for (uint32_t level = 1; level < top; ++level) {
        push.src = levelAddress(level);
        push.dst = levelAddress(level + 1);
        push.level = level;
        rec.push(push);
        rec.dispatchGroups(levels.groups(level));
        rec.barrier();
    }
    // The upper levels hold tile sums: always an exclusive scan, in place, giving each tile its offset.
    rec.bind(downsweep_);
    for (uint32_t level = top; level >= 1; --level) {
        push.src = levelAddress(level);
        push.dst = levelAddress(level);
        push.offsets = level == top ? 0 : levelAddress(level + 1);
        push.totalAddress = level == top ? totalAddress : 0;
        push.level = level;
        rec.push(push);
        rec.dispatchGroups(levels.groups(level));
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

    auto scope = rec.scope("scan");
    if (plan.top() > 0) {
        recordReduceLevel0(rec, plan, input.address, count, /* normalize = */ false, scratch);
        recordUpperLevels(rec, plan, count, scratch, totalAddress);
    }
    gpu::ScanPush push = basePush(count);
    push.src = input.address;
    push.dst = output.address;
    push.offsets = plan.top() > 0 ? scratch.address + plan.offset[1] : 0;
    push.totalAddress = totalAddress;  // only the top level writes it: level 0 is the top when offsets == 0
    push.level = 0;
    push.flags = mode == ScanMode::Inclusive ? gpu::kScanInclusive : 0;
    rec.bind(downsweep_);
    rec.push(push);
    rec.dispatchGroups(plan.groups(0));
    rec.barrier();
}

}  // namespace rt
