#pragma once
// Inclusive segmented prefix sum of uint32 with head flags: output[i] = values[h] + ... + values[i], where
// h is the last index <= i with flags[h] != 0 (0 when there is none) — the ray sorter's decompression step,
// "inclusive segmented prefix-sum on S with bounds specified by HeadFlags" (Garanzha & Loop 2010,
// sec. 3.4). Reduce-then-scan over (anyHead, sum) pairs, like PrefixScan.
// Barrier contract: see engine/prims/prims_common.h. Timing scope: "segscan".
#include "engine/prims/prims_common.h"
#include "engine/vk/pipeline.h"

namespace rt {

class CommandRecorder;
class Context;

class SegmentedScan {
public:
    explicit SegmentedScan(const Context& ctx);

    // Scratch for up to maxCount elements: about 8 * maxCount / tile bytes, 0 when one tile holds them all.
    VkDeviceSize scratchBytes(uint32_t maxCount) const;

    // values, flags: count uint32 each (a flag is a head when non-zero). output may be values itself.
    void record(CommandRecorder& rec, DeviceSpan values, DeviceSpan flags, DeviceSpan output,
                ElementCount count, DeviceSpan scratch) const;

private:
    prims_detail::PrimsShape shape_;
    ComputePipeline reduce_;       // level 0: values + flags
    ComputePipeline reducePairs_;  // upper levels: (anyHead, sum) pairs
    ComputePipeline downsweep_;
    ComputePipeline downsweepPairs_;
};

}  // namespace rt
