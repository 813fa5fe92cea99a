#pragma once
// Stream compaction: keeps the elements whose flag is non-zero, in input order, and writes how many were
// kept to a GPU address — the LBVH build's split markers, the ray sorter's run heads. Count the kept
// elements per tile, scan those counts (PrefixScan's upper levels), then scatter each tile's kept elements
// at its offset; the per-element positions never reach memory.
// Barrier contract: see engine/prims/prims_common.h. Timing scope: "compact".
#include "engine/prims/prefix_scan.h"
#include "engine/prims/prims_common.h"
#include "engine/vk/pipeline.h"

namespace rt {

class CommandRecorder;
class Context;

enum class CompactElement : uint32_t {
    Index = 0,   // output[k] = i, the index of the k-th kept element (values is not read)
    Uint32 = 1,  // output[k] = values[i] as uint32
    Uint64 = 2,  // output[k] = values[i] as uint64
};

class StreamCompaction {
public:
    explicit StreamCompaction(const Context& ctx);

    // Scratch for up to maxCount elements: about 4 * maxCount / tileSize() bytes, 0 when one tile holds them
    // all.
    VkDeviceSize scratchBytes(uint32_t maxCount) const;

    // flags: count uint32; values: count elements (unused for Index); output: room for count elements, must
    // not overlap values or flags. keptCountAddress (required, 4-byte aligned) receives the kept count.
    void record(CommandRecorder& rec, DeviceSpan flags, DeviceSpan values, CompactElement element,
                DeviceSpan output, ElementCount count, VkDeviceAddress keptCountAddress,
                DeviceSpan scratch) const;

private:
    PrefixScan scan_;
    prims_detail::PrimsShape shape_;
    ComputePipeline compact_[3];  // by CompactElement
};

}  // namespace rt
