#pragma once
// Exclusive and inclusive prefix sums of uint32 (wrapping) over 0 to 2^31 elements, with the count from the
// host or from the GPU: a multi-level reduce-then-scan (reduce each tile of 1024-2048 elements to one sum,
// scan the sums the same way, add them back), never decoupled look-back, so no work-group waits for another.
// Barrier contract: see engine/prims/prims_common.h. Timing scope: "scan".
#include "engine/prims/prims_common.h"
#include "engine/vk/buffer.h"
#include "engine/vk/pipeline.h"

namespace rt {

class CommandRecorder;
class Context;

enum class ScanMode { Exclusive, Inclusive };

// Defaults come from the device (prims_detail::scanShape); tests force the other device class's shape.
struct PrefixScanOptions {
    uint32_t workgroupSize = 0;   // a multiple of the subgroup size; 0 = auto
    uint32_t itemsPerThread = 0;  // even, 2..32; 0 = auto
    // false: record() opens no "scan" timing scope, for callers that record it many times inside one
    // scope of their own (a scope's two timestamps cost tens of microseconds on lavapipe).
    bool timingScope = true;
};

class PrefixScan {
public:
    explicit PrefixScan(const Context& ctx, const PrefixScanOptions& options = {});

    // Scratch for up to maxCount elements: about 4 * maxCount / tileSize() bytes, 0 when one tile holds them
    // all.
    VkDeviceSize scratchBytes(uint32_t maxCount) const;

    // output[i] = input[0] + ... + input[i-1] (Exclusive) or + input[i] (Inclusive) for i < count.
    // output may be input itself (in place); other overlaps are not allowed. When totalAddress is not 0, the
    // sum of all `count` elements is written there (a uint32; 0 for an empty input).
    void record(CommandRecorder& rec, DeviceSpan input, DeviceSpan output, ElementCount count, ScanMode mode,
                DeviceSpan scratch, VkDeviceAddress totalAddress = 0) const;

    // Building blocks for primitives that replace level 0 of the scan with their own kernel
    // (StreamCompaction): the level plan for a count, and the scan of levels 1..top in scratch after level 0
    // has been reduced into level 1 by recordReduceLevel0. Both end with a barrier. With `indirect`, the
    // dispatches take their sizes from recordDispatchArgs (a count on the GPU only).
    prims_detail::ScanLevels levels(uint32_t maxCount) const;
    uint32_t tileSize() const { return shape_.tileSize(); }
    void recordReduceLevel0(CommandRecorder& rec, const prims_detail::ScanLevels& levels,
                            VkDeviceAddress input, const ElementCount& count, bool normalize,
                            const DeviceSpan& scratch, bool indirect = false) const;
    void recordUpperLevels(CommandRecorder& rec, const prims_detail::ScanLevels& levels,
                           const ElementCount& count, const DeviceSpan& scratch,
                           VkDeviceAddress totalAddress, bool indirect = false) const;
    // For a count on the GPU: every level's dispatch size for that count rather than for count.max
    // (one invocation and a barrier). record() does it itself.
    void recordDispatchArgs(CommandRecorder& rec, const prims_detail::ScanLevels& levels,
                            const ElementCount& count) const;
    // One work-group per tile of `level`: for the count.max the plan was made for, or with `indirect` for
    // the count recordDispatchArgs saw (for a primitive's own level-0 kernel with this scan's tile size).
    void dispatchLevel(CommandRecorder& rec, const prims_detail::ScanLevels& levels, uint32_t level,
                       bool indirect) const;

private:

    prims_detail::PrimsShape shape_;
    bool timingScope_ = true;
    // [1]: uint64 pair loads and stores, for 8-byte aligned arrays (half the load instructions); [0]: uint32.
    ComputePipeline reduce_[2];
    ComputePipeline downsweep_[2];
    ComputePipeline dispatchArgsPipeline_;
    // One VkDispatchIndirectCommand per level, rewritten by every scan with a GPU count; scans recorded
    // one after another may share it, as each one's barrier orders its reads before the next one's writes.
    Buffer dispatchArgs_;
};

}  // namespace rt
