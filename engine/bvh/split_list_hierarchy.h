#pragma once
// bvh/hierarchy for --bvh split-list: the seed's construction, sequenced. Split markers into a
// statically sized list (3k slots per adjacent pair), stream compaction, the unpacking into <i, h>
// pairs, a stable radix sort by level h, then the nodes of each level with singletons removed, linked
// into the intermediate tree (shaders/shared/bvh_build.h) that bvh/layout and bvh/boxes finish. The
// marker count is known only on the GPU, so the later passes are dispatched indirectly.
// Owns the split list's buffers; correctness first: the list needs 4 * 3k bytes per triangle twice.
#include <cstdint>

#include "engine/passes/split_args_pass.h"
#include "engine/passes/split_markers_pass.h"
#include "engine/passes/split_nodes_pass.h"
#include "engine/passes/split_unpack_pass.h"
#include "engine/prims/radix_sort.h"
#include "engine/prims/stream_compaction.h"
#include "engine/vk/buffer.h"

namespace rt {

class CommandRecorder;
class Context;

// The most markers n sorted codes can produce: at most 2^(h-1) pairs split at level h (one per node of
// level h - 1), and a pair first split at level h outputs 3k - h + 1 markers, so the worst case fills
// the lowest levels first. About 11 n for 30-bit and 45 n for 63-bit codes at a million triangles,
// against 3k n slots.
uint64_t splitListMarkerBound(uint64_t triangleCount, uint32_t mortonBits);

class SplitListHierarchy {
public:
    SplitListHierarchy(const Context& ctx, uint32_t mortonBits);

    // Device bytes the split list needs for triangleCount triangles (for the builder's memory check).
    uint64_t requiredBytes(uint32_t triangleCount, const RadixSort& sort) const;
    void reserve(uint32_t triangleCount, const RadixSort& sort);
    uint64_t deviceBytes() const;

    // Writes buildNodes and the header's root from the sorted codes at `keys` (n >= 2).
    void record(CommandRecorder& rec, const RadixSort& sort, VkDeviceAddress keys, uint32_t triangleCount,
                VkDeviceAddress buildNodes, VkDeviceAddress header);

    const Buffer& markerCount() const { return markerCount_; }

private:
    struct Sizes {
        uint64_t slots = 0;    // 3k (n - 1)
        uint64_t markers = 0;  // splitListMarkerBound
        uint64_t listBytes = 0;
        uint64_t scratchBytes = 0;
    };
    Sizes sizesFor(uint32_t triangleCount, const RadixSort& sort) const;

    const Context& ctx_;
    uint32_t mortonBits_;
    StreamCompaction compaction_;
    SplitMarkersPass markers_;
    SplitArgsPass args_;
    SplitUnpackPass unpack_;
    SplitNodesPass nodes_;
    uint32_t capacity_ = 0;
    Sizes sizes_;
    // flags_: the marker flags, then (after the compaction) the unpacked levels and pairs;
    // list_: the compacted slots, then the sorted levels and pairs. Each is max(4 slots, 8 markers) bytes.
    Buffer flags_;
    Buffer list_;
    Buffer scratch_;
    Buffer markerCount_;
    Buffer dispatchArgs_;
};

}  // namespace rt
