#include "engine/bvh/split_list_hierarchy.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt {

uint64_t splitListMarkerBound(uint64_t triangleCount, uint32_t mortonBits) {
    if (triangleCount < 2) return 0;
    uint64_t pairsLeft = triangleCount - 1;
    uint64_t bound = 0;
    for (uint32_t h = 1; h <= mortonBits && pairsLeft > 0; ++h) {
        uint64_t atLevel = h - 1 >= 63 ? pairsLeft : std::min(pairsLeft, uint64_t(1) << (h - 1));
        bound += atLevel * (mortonBits - h + 1);
        pairsLeft -= atLevel;
    }
    return bound;  // pairs left over must have equal codes, which output no markers
}

SplitListHierarchy::SplitListHierarchy(const Context& ctx, uint32_t mortonBits)
    : ctx_(ctx),
      mortonBits_(mortonBits),
      compaction_(ctx),
      markers_(ctx, mortonBits),
      args_(ctx),
      unpack_(ctx, mortonBits),
      nodes_(ctx, mortonBits) {}

SplitListHierarchy::Sizes SplitListHierarchy::sizesFor(uint32_t triangleCount, const RadixSort& sort) const {
    Sizes s;
    s.slots = triangleCount > 1 ? uint64_t(mortonBits_) * (triangleCount - 1) : 0;
    s.markers = splitListMarkerBound(triangleCount, mortonBits_);
    if (s.slots > kMaxPrimElements)
        throw std::runtime_error("split-list build of " + std::to_string(triangleCount) + " triangles with " +
                                 std::to_string(mortonBits_) + "-bit codes needs " + std::to_string(s.slots) +
                                 " marker slots, more than the 2^31 the compaction supports");
    s.listBytes = std::max<uint64_t>({4 * s.slots, 8 * s.markers, 16});
    s.scratchBytes = std::max<uint64_t>({compaction_.scratchBytes(static_cast<uint32_t>(s.slots)),
                                         sort.scratchBytes(static_cast<uint32_t>(s.markers)), 16});
    return s;
}

uint64_t SplitListHierarchy::requiredBytes(uint32_t triangleCount, const RadixSort& sort) const {
    Sizes s = sizesFor(triangleCount, sort);
    return 2 * s.listBytes + s.scratchBytes + 16;
}

void SplitListHierarchy::reserve(uint32_t triangleCount, const RadixSort& sort) {
    if (triangleCount <= capacity_ && flags_.valid()) return;
    sizes_ = sizesFor(triangleCount, sort);
    flags_ = Buffer();
    list_ = Buffer();
    flags_ = Buffer(ctx_, sizes_.listBytes, MemoryUsage::DeviceLocal, "bvh/split-list/flags+markers");
    list_ = Buffer(ctx_, sizes_.listBytes, MemoryUsage::DeviceLocal, "bvh/split-list/slots+sorted");
    scratch_ = Buffer(ctx_, sizes_.scratchBytes, MemoryUsage::DeviceLocal, "bvh/split-list/scratch");
    markerCount_ = Buffer(ctx_, 4, MemoryUsage::DeviceLocal, "bvh/split-list/marker-count");
    dispatchArgs_ = Buffer(ctx_, 12, MemoryUsage::DeviceLocal, "bvh/split-list/dispatch-args",
                           VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
    capacity_ = triangleCount;
}

uint64_t SplitListHierarchy::deviceBytes() const {
    if (!flags_.valid()) return 0;
    return flags_.sizeBytes() + list_.sizeBytes() + scratch_.sizeBytes() + markerCount_.sizeBytes() +
           dispatchArgs_.sizeBytes();
}

void SplitListHierarchy::record(CommandRecorder& rec, const RadixSort& sort, VkDeviceAddress keys,
                                uint32_t triangleCount, VkDeviceAddress buildNodes, VkDeviceAddress header) {
    if (triangleCount < 2) return;
    reserve(triangleCount, sort);
    const uint64_t slots = uint64_t(mortonBits_) * (triangleCount - 1);
    const uint64_t markers = sizes_.markers;
    {
        auto scope = rec.scope("markers");
        markers_.record(rec, gpu::BvhSplitMarkersPush{keys, flags_.address(), triangleCount, 0});
        rec.barrier();
    }
    compaction_.record(rec, DeviceSpan(flags_, 0, 4 * slots), DeviceSpan(), CompactElement::Index,
                       DeviceSpan(list_, 0, 4 * slots), ElementCount::fromHost(static_cast<uint32_t>(slots)),
                       markerCount_.address(), DeviceSpan(scratch_));
    // The flags are dead now: their buffer takes the unpacked markers, the slot list's the sorted ones.
    DeviceSpan levels(flags_, 0, 4 * markers);
    DeviceSpan pairs(flags_, 4 * markers, 4 * markers);
    DeviceSpan sortedLevels(list_, 0, 4 * markers);
    DeviceSpan sortedPairs(list_, 4 * markers, 4 * markers);
    {
        auto scope = rec.scope("unpack");
        args_.record(rec,
                     gpu::BvhSplitArgsPush{markerCount_.address(), dispatchArgs_.address(), triangleCount,
                                           gpu::kBvhWorkgroupSize, ctx_.info().maxComputeWorkGroupCountX, 0});
        rec.barrier();
        unpack_.record(
            rec,
            gpu::BvhSplitUnpackPush{list_.address(), markerCount_.address(), levels.address, pairs.address},
            dispatchArgs_);
        rec.barrier();
    }
    // Levels are 1..63: 7 key bits, one pass; stability keeps each level's pairs in ascending order.
    RadixSortResult result = sort.record(
        rec, RadixSortBuffers{levels, pairs, sortedLevels, sortedPairs}, KeyWidth::Bits32,
        /* keyBits = */ 7, ElementCount::fromDevice(markerCount_.address(), static_cast<uint32_t>(markers)),
        DeviceSpan(scratch_));
    {
        auto scope = rec.scope("nodes");
        nodes_.record(rec,
                      gpu::BvhSplitNodesPush{keys, result.keys.address, result.values.address,
                                             markerCount_.address(), buildNodes, header, triangleCount, 0},
                      dispatchArgs_);
        rec.barrier();
    }
}

}  // namespace rt
