// Push-constant layouts of the GPU primitives (engine/prims, shaders/prims): prefix scan, segmented scan,
// run heads, stream compaction, radix sort and the copy kernel the benchmark measures against.
// Every array is reached through a device address. A count is either `hostCount` (countAddress == 0) or the
// uint32 at `countAddress`, read at execution time and clamped to `maxCount` (which sized the scratch and
// the dispatch). Work-groups past the count return at once.
#ifndef RT_SHARED_PRIMS_H
#define RT_SHARED_PRIMS_H
#include "prelude.h"

RT_GPU_BEGIN

// Radix sort digits: 8 bits (256 buckets) unless RadixSortOptions::digitBits says otherwise (up to
// kRadixMaxDigitBits); a 32-bit key takes 4 passes, a 30-bit key 4 (8+8+8+6), or 3 with 10-bit digits.
RT_GPU_CONST kRadixBits = 8;
RT_GPU_CONST kRadixBuckets = 256;
RT_GPU_CONST kRadixMaxDigitBits = 11;

// ScanPush::flags bits.
RT_GPU_CONST kScanInclusive = 1;  // downsweep: out[i] = sum(in[0..i]) instead of sum(in[0..i))
RT_GPU_CONST kScanNormalize = 2;  // read each input as (x != 0 ? 1 : 0): head flags and keep flags

// prims/scan_reduce and prims/scan_downsweep: one level of a reduce-then-scan. Level l has
// ceil(count / tile^l) elements; level l+1 holds one partial sum per tile of level l.
struct ScanPush {
    RtDeviceAddress src;           // level input, uint32
    RtDeviceAddress dst;           // reduce: one sum per tile; downsweep: the scan (may equal input)
    RtDeviceAddress offsets;       // downsweep: exclusive scan of this level's tile sums; 0 at the top level
    RtDeviceAddress countAddress;  // 0: hostCount is the level-0 count
    RtDeviceAddress totalAddress;  // top-level downsweep writes the grand total here when non-zero
    uint hostCount;
    uint maxCount;
    uint level;
    uint flags;  // kScanInclusive | kScanNormalize
};

// prims/segscan_reduce and prims/segscan_downsweep: inclusive segmented sum, segments start where
// flags[i] != 0 (element 0 always starts one). Upper levels hold (anyHead, sumSinceLastHead) pairs as uvec2.
struct SegScanPush {
    RtDeviceAddress values;   // level 0: uint32 values; upper levels: uvec2 pairs
    RtDeviceAddress flags;    // level 0 only: uint32 head flags
    RtDeviceAddress dst;      // reduce: one pair per tile; downsweep: level 0 uint32 sums, upper levels pairs
    RtDeviceAddress offsets;  // downsweep: exclusive segmented scan of this level's tile pairs; 0 at the top
    RtDeviceAddress countAddress;
    uint hostCount;
    uint maxCount;
    uint level;
    uint pad0;
};

// prims/run_heads: flags[i] = (i == 0 || key[i] != key[i-1]) for 32- or 64-bit keys (spec constant).
struct RunHeadsPush {
    RtDeviceAddress keys;
    RtDeviceAddress flags;
    RtDeviceAddress countAddress;
    uint hostCount;
    uint maxCount;
};

// prims/compact: level 0 of the scan of the keep flags, scattering the kept elements instead of
// writing the scan. Element width is a spec constant: 0 = write the element's index, 1 = uint32, 2 = uint64.
struct CompactPush {
    RtDeviceAddress flags;
    RtDeviceAddress values;  // unused when writing indices
    RtDeviceAddress dst;
    RtDeviceAddress offsets;  // exclusive scan of the per-tile keep counts; 0 when one tile covers all
    RtDeviceAddress countAddress;
    RtDeviceAddress
        keptAddress;  // written with the kept count when offsets == 0 (else by the scan's top level)
    uint hostCount;
    uint maxCount;
};

// prims/radix_histogram and prims/radix_scatter: one LSD pass over a digit of up to the pipelines' digit
// width (their specialization constant kDigitBits, 1 << kDigitBits buckets). histogram[d * chunkCount + c]
// is the count of digit d in chunk c (digit-major, so one exclusive scan of it gives every chunk its
// offsets).
struct RadixPush {
    RtDeviceAddress keysIn;    // uint32, or uint64 when the kKeyWords spec constant is 2
    RtDeviceAddress valuesIn;  // uint32
    RtDeviceAddress keysOut;
    RtDeviceAddress valuesOut;
    RtDeviceAddress histogram;  // buckets * chunkCount uint32; scanned in place between the kernels
    RtDeviceAddress countAddress;
    uint hostCount;
    uint maxCount;
    uint shift;      // lowest key bit of this pass's digit, a multiple of the digit width
    uint digitBits;  // 1..digit width: fewer on the last pass of a keyBits that is not a multiple of it
    uint chunkRows;  // rows of subgroupSize keys per chunk (RadixSort::chunkSizeFor)
    uint pad0;
};

// prims/radix_setup: for a device count, writes ceil(min(count, maxCount) / chunkSize) * buckets, the
// histogram length, so the histogram scan can read its own count from the GPU (buckets: its
// specialization constant 2).
struct RadixSetupPush {
    RtDeviceAddress countAddress;
    RtDeviceAddress histogramCountAddress;
    RtDeviceAddress dispatchArgs;  // out: uvec4 (x, y, 1, 0), the histogram and scatter dispatch for the count
    uint maxCount;
    uint chunkSize;
    uint chunksPerGroup;  // subgroups per work-group: each owns one chunk
    uint maxGroupsX;      // groups past it fold into x * y (linearGroupIndex)
};

// prims/copy: out[i] = in[i] for uvec4 elements, the bandwidth ceiling the benchmark compares against.
struct CopyPush {
    RtDeviceAddress src;
    RtDeviceAddress dst;
    uint vec4Count;
    uint pad0;
};

// prims/scan_args: for a count on the GPU, the indirect dispatch of each level of the prefix sum, sized for
// the count rather than for its maximum (one VkDispatchIndirectCommand per level, 16 bytes apart).
struct ScanArgsPush {
    RtDeviceAddress countAddress;
    RtDeviceAddress args;  // out: uvec4 (x, y, 1, 0) per level
    uint maxCount;
    uint tileSize;
    uint levels;      // levels 0 .. levels - 1
    uint maxGroupsX;  // groups past it fold into x * y (CommandRecorder::dispatchGroups, linearGroupIndex)
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::ScanPush) == 56);
static_assert(sizeof(rt::gpu::ScanArgsPush) == 32);
static_assert(sizeof(rt::gpu::RadixSetupPush) == 40);
static_assert(sizeof(rt::gpu::SegScanPush) == 56);
static_assert(sizeof(rt::gpu::RunHeadsPush) == 32);
static_assert(sizeof(rt::gpu::CompactPush) == 56);
static_assert(sizeof(rt::gpu::RadixPush) == 72);
static_assert(sizeof(rt::gpu::CopyPush) == 24);
#endif
#endif
