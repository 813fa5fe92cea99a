#pragma once
// Vocabulary shared by the GPU primitives in engine/prims (PrefixScan, SegmentedScan, RunHeads,
// StreamCompaction, RadixSort): element counts known on the host or only on the GPU, views of device
// memory, and the level plan of a reduce-then-scan. See docs/prims.md for algorithms and contracts.
//
// Barrier contract of every record() in engine/prims: the caller makes the inputs visible first (one
// CommandRecorder::barrier() after whatever wrote them, the count included); record() inserts the barriers
// between its own dispatches and ends with a barrier(), so its outputs can be read by the next dispatch or
// transfer at once. record() only records: no allocation, no submit, no host read.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

namespace rt {

class Buffer;
class Context;

// How many elements a primitive processes. A host count is fixed at record time; a device count is the
// uint32 at `device` (4-byte aligned), read when the commands execute — the ray queues' counts live on the
// GPU — and clamped to `max`, which sizes the dispatches and the scratch memory. Work-groups past the real
// count return at once, so a small count in a large `max` costs only empty work-groups.
struct ElementCount {
    uint32_t host = 0;
    VkDeviceAddress device = 0;
    uint32_t max = 0;

    static ElementCount fromHost(uint32_t count) { return {count, 0, count}; }
    static ElementCount fromDevice(VkDeviceAddress address, uint32_t maxCount) {
        return {0, address, maxCount};
    }
    bool onDevice() const { return device != 0; }
    // The most elements this count can mean: what scratch and output buffers must hold.
    uint32_t capacity() const { return onDevice() ? max : host; }
};

// Counts up to 2^31 keep every index computation in 32 bits.
inline constexpr uint32_t kMaxPrimElements = 1u << 31;

enum class KeyWidth : uint32_t { Bits32 = 1, Bits64 = 2 };  // value = 32-bit words per key

// A range of device memory: shaders reach every array through its address. Converts implicitly from a
// whole Buffer; sub-ranges let a caller pack several arrays (or a count) into one allocation.
struct DeviceSpan {
    VkDeviceAddress address = 0;
    VkDeviceSize sizeBytes = 0;

    DeviceSpan() = default;
    DeviceSpan(VkDeviceAddress address_, VkDeviceSize sizeBytes_)
        : address(address_), sizeBytes(sizeBytes_) {}
    DeviceSpan(const Buffer& buffer);  // NOLINT(google-explicit-constructor): the whole buffer
    DeviceSpan(const Buffer& buffer, VkDeviceSize offset, VkDeviceSize bytes);

    DeviceSpan subspan(VkDeviceSize offset, VkDeviceSize bytes) const;
    bool empty() const { return address == 0; }
};

// Throws std::logic_error naming `primitive` and `what` when `span` is null or smaller than `bytes` (a
// span of 0 bytes may be null).
void requireSpan(const DeviceSpan& span, VkDeviceSize bytes, const std::string& primitive, const char* what);
// Throws std::logic_error when a count is past kMaxPrimElements or a device count has no `max`.
void requireCount(const ElementCount& count, const std::string& primitive);

namespace prims_detail {

// Work-group shape of the scan-like kernels on one device: the workgroup is a multiple of the subgroup
// size (so engine/vk/pipeline.cpp can pin it), each invocation owns `itemsPerThread` elements.
struct PrimsShape {
    uint32_t workgroupSize = 256;
    uint32_t itemsPerThread = 8;
    uint32_t tileSize() const { return workgroupSize * itemsPerThread; }
};

// The scan kernels' shape.
PrimsShape scanShape(const Context& ctx);

// The radix sort's unit of work is a chunk of `rows` rows of subgroupSize keys owned by one subgroup;
// a workgroup holds `subgroups` independent chunks. matchWithShuffles picks the in-row ranking (see
// shaders/prims/radix_scatter.comp): shuffles for subgroups of at most 16 lanes, ballots above.
struct SortShape {
    uint32_t subgroupSize = 32;
    uint32_t subgroups = 8;
    uint32_t rows = 64;
    bool matchWithShuffles = false;
    bool adaptiveChunks = false;  // larger chunks for larger host-counted sorts (RadixSort::chunkSizeFor)
    uint32_t workgroupSize() const { return subgroupSize * subgroups; }
    uint32_t chunkSize() const { return subgroupSize * rows; }
};
SortShape sortShape(const Context& ctx);

// Throws a sentence when the device may change its subgroup size under a pipeline and cannot be pinned:
// every shared array here is sized by the kSubgroupSize specialization constant.
void requirePinnedSubgroupSize(const Context& ctx, const std::string& primitive);

// The levels of a reduce-then-scan over at most `maxCount` elements: level 0 is the input, level l + 1
// holds one entry per tile of level l, and the top level fits one tile. Levels 1.. live in scratch.
struct ScanLevels {
    uint32_t tileSize = 0;
    std::vector<uint32_t> maxLength;   // [0] = maxCount, [l] = ceil([l-1] / tileSize)
    std::vector<VkDeviceSize> offset;  // byte offset of level l in scratch (level 0: unused)
    VkDeviceSize scratchBytes = 0;

    uint32_t top() const { return static_cast<uint32_t>(maxLength.size() - 1); }
    // Work-groups of a level's kernels: one per tile, at least one (the top level runs even when empty).
    uint64_t groups(uint32_t level) const;
};
ScanLevels planScanLevels(uint32_t maxCount, uint32_t tileSize, uint32_t bytesPerEntry);

inline VkDeviceSize alignUp(VkDeviceSize value, VkDeviceSize alignment) {
    return (value + alignment - 1) / alignment * alignment;
}

}  // namespace prims_detail
}  // namespace rt
