#include "engine/prims/stream_compaction.h"

#include <stdexcept>

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/prims.h"

namespace rt {

StreamCompaction::StreamCompaction(const Context& ctx) : scan_(ctx), shape_(prims_detail::scanShape(ctx)) {
    for (uint32_t element = 0; element < 3; ++element)
        compact_[element] = ComputePipeline(ctx, PipelineDesc{"prims/compact",
                                                              shape_.workgroupSize,
                                                              sizeof(gpu::CompactPush),
                                                              {shape_.itemsPerThread, element}});
}

VkDeviceSize StreamCompaction::scratchBytes(uint32_t maxCount) const {
    return scan_.scratchBytes(maxCount);
}

void StreamCompaction::record(CommandRecorder& rec, DeviceSpan flags, DeviceSpan values,
                              CompactElement element, DeviceSpan output, ElementCount count,
                              VkDeviceAddress keptCountAddress, DeviceSpan scratch) const {
    requireCount(count, "StreamCompaction");
    if (keptCountAddress == 0 || keptCountAddress % 4 != 0)
        throw std::logic_error("StreamCompaction: the kept-count address is null or not 4-byte aligned");
    prims_detail::ScanLevels plan = scan_.levels(count.capacity());
    VkDeviceSize n = count.capacity();
    VkDeviceSize elementBytes = element == CompactElement::Uint64 ? 8 : 4;
    requireSpan(flags, n * 4, "StreamCompaction", "the flags");
    if (element != CompactElement::Index)
        requireSpan(values, n * elementBytes, "StreamCompaction", "the values");
    requireSpan(output, n * elementBytes, "StreamCompaction", "the output");
    requireSpan(scratch, plan.scratchBytes, "StreamCompaction", "the scratch");
    if (element == CompactElement::Uint64 && (values.address % 8 != 0 || output.address % 8 != 0))
        throw std::logic_error("StreamCompaction: uint64 elements must start at 8-byte aligned addresses");

    auto scope = rec.scope("compact");
    // A count on the GPU: every dispatch sized for it, not for count.max (as PrefixScan::record does).
    const bool indirect = count.onDevice();
    if (indirect) scan_.recordDispatchArgs(rec, plan, count);
    if (plan.top() > 0) {
        scan_.recordReduceLevel0(rec, plan, flags.address, count, /* normalize = */ true, scratch, indirect);
        scan_.recordUpperLevels(rec, plan, count, scratch, keptCountAddress, indirect);
    }
    gpu::CompactPush push{};
    push.flags = flags.address;
    push.values = element == CompactElement::Index ? 0 : values.address;
    push.dst = output.address;
    push.offsets = plan.top() > 0 ? scratch.address + plan.offset[1] : 0;
    push.countAddress = count.device;
    push.keptAddress = keptCountAddress;  // written here only when this is the top level (offsets == 0)
    push.hostCount = count.host;
    push.maxCount = count.max;
    rec.bind(compact_[static_cast<uint32_t>(element)]);
    rec.push(push);
    scan_.dispatchLevel(rec, plan, 0, indirect);
    rec.barrier();
}

}  // namespace rt
