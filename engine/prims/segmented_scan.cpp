#include "engine/prims/segmented_scan.h"

#include <stdexcept>

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/prims.h"

namespace rt {
namespace {

constexpr uint32_t kPairBytes = 8;  // uvec2(anyHead, sum) per tile

}  // namespace

SegmentedScan::SegmentedScan(const Context& ctx) : shape_(prims_detail::scanShape(ctx)) {
    prims_detail::requirePinnedSubgroupSize(ctx, "SegmentedScan");
    auto make = [&](const char* shader, uint32_t pairs) {
        return ComputePipeline(
            ctx, PipelineDesc{
                     shader, shape_.workgroupSize, sizeof(gpu::SegScanPush), {shape_.itemsPerThread, pairs}});
    };
    reduce_ = make("prims/segscan_reduce", 0);
    reducePairs_ = make("prims/segscan_reduce", 1);
    downsweep_ = make("prims/segscan_downsweep", 0);
    downsweepPairs_ = make("prims/segscan_downsweep", 1);
}

VkDeviceSize SegmentedScan::scratchBytes(uint32_t maxCount) const {
    return prims_detail::planScanLevels(maxCount, shape_.tileSize(), kPairBytes).scratchBytes;
}

void SegmentedScan::record(CommandRecorder& rec, DeviceSpan values, DeviceSpan flags, DeviceSpan output,
                           ElementCount count, DeviceSpan scratch) const {
    requireCount(count, "SegmentedScan");
    prims_detail::ScanLevels plan =
        prims_detail::planScanLevels(count.capacity(), shape_.tileSize(), kPairBytes);
    VkDeviceSize bytes = static_cast<VkDeviceSize>(count.capacity()) * sizeof(uint32_t);
    requireSpan(values, bytes, "SegmentedScan", "the values");
    requireSpan(flags, bytes, "SegmentedScan", "the head flags");
    requireSpan(output, bytes, "SegmentedScan", "the output");
    requireSpan(scratch, plan.scratchBytes, "SegmentedScan", "the scratch");
    if (output.address != values.address && output.address < values.address + bytes &&
        values.address < output.address + bytes)
        throw std::logic_error("SegmentedScan: the values and output overlap without being the same array");

    auto scope = rec.scope("segscan");
    const uint32_t top = plan.top();
    auto levelAddress = [&](uint32_t level) { return scratch.address + plan.offset[level]; };
    gpu::SegScanPush push{};
    push.countAddress = count.device;
    push.hostCount = count.host;
    push.maxCount = count.max;
    if (top > 0) {
        push.values = values.address;
        push.flags = flags.address;
        push.dst = levelAddress(1);
        push.level = 0;
        rec.bind(reduce_);
        rec.push(push);
        rec.dispatchGroups(plan.groups(0));
        rec.barrier();
        if (top >= 2) rec.bind(reducePairs_);
        for (uint32_t level = 1; level < top; ++level) {
            push.values = levelAddress(level);
            push.flags = 0;
            push.dst = levelAddress(level + 1);
            push.level = level;
            rec.push(push);
            rec.dispatchGroups(plan.groups(level));
            rec.barrier();
        }
        // Upper levels become, in place, the sum carried into each tile of the level below.
        rec.bind(downsweepPairs_);
        for (uint32_t level = top; level >= 1; --level) {
            push.values = levelAddress(level);
            push.flags = 0;
            push.dst = levelAddress(level);
            push.offsets = level == top ? 0 : levelAddress(level + 1);
            push.level = level;
            rec.push(push);
            rec.dispatchGroups(plan.groups(level));
            rec.barrier();
        }
    }
    push.values = values.address;
    push.flags = flags.address;
    push.dst = output.address;
    push.offsets = top > 0 ? levelAddress(1) : 0;
    push.level = 0;
    rec.bind(downsweep_);
    rec.push(push);
    rec.dispatchGroups(plan.groups(0));
    rec.barrier();
}

}  // namespace rt
