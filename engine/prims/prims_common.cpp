#include "engine/prims/prims_common.h"

#include <algorithm>
#include <stdexcept>

#include "engine/vk/buffer.h"
#include "engine/vk/context.h"

namespace rt {

DeviceSpan::DeviceSpan(const Buffer& buffer) : address(buffer.address()), sizeBytes(buffer.sizeBytes()) {}

DeviceSpan::DeviceSpan(const Buffer& buffer, VkDeviceSize offset, VkDeviceSize bytes)
    : DeviceSpan(DeviceSpan(buffer).subspan(offset, bytes)) {}

DeviceSpan DeviceSpan::subspan(VkDeviceSize offset, VkDeviceSize bytes) const {
    if (offset > sizeBytes || bytes > sizeBytes - offset)
        throw std::out_of_range("device span of " + std::to_string(sizeBytes) + " bytes has no range [" +
                                std::to_string(offset) + ", " + std::to_string(offset + bytes) + ")");
    return DeviceSpan(address + offset, bytes);
}

void requireSpan(const DeviceSpan& span, VkDeviceSize bytes, const std::string& primitive, const char* what) {
    if (bytes == 0) return;
    if (span.empty()) throw std::logic_error(primitive + ": " + what + " has no device address");
    if (span.sizeBytes < bytes)
        throw std::logic_error(primitive + ": " + what + " holds " + std::to_string(span.sizeBytes) +
                               " bytes, " + std::to_string(bytes) + " needed");
}

void requireCount(const ElementCount& count, const std::string& primitive) {
    if (count.capacity() > kMaxPrimElements)
        throw std::logic_error(primitive + ": " + std::to_string(count.capacity()) +
                               " elements is more than the " + std::to_string(kMaxPrimElements) +
                               " supported");
    if (count.onDevice() && count.device % 4 != 0)
        throw std::logic_error(primitive + ": the device count address is not 4-byte aligned");
}

namespace prims_detail {

PrimsShape scanShape(const Context& ctx) {
    // GPUs: 256 invocations x 8 consecutive elements, a 2048-element tile (2^26 elements take three levels).
    // CPU devices: 64 x 16. lavapipe runs every subgroup through the masked-off "subgroup 0 scans the
    // subgroup sums" step of lib/scan.glsl and switches coroutines at each barrier, so fewer subgroups per
    // tile measured 1.3-1.6x faster at 2^22.
    uint32_t subgroup = ctx.subgroupSize();
    if (ctx.info().isCpu()) return PrimsShape{std::max(64u, subgroup), 16};
    return PrimsShape{std::max(256u, subgroup), 8};
}

SortShape sortShape(const Context& ctx) {
    // GPUs: 2048 keys per chunk, so the digit histogram is 1/8 of the keys and a 2^20-key sort still has
    // 512 independent subgroups; up to 8 chunks per workgroup keep shared memory at 8 KiB.
    // CPU devices (lavapipe runs each subgroup as one SIMD loop): 8192 keys per chunk, one per workgroup,
    // measured 1.2-1.4x faster at 2^22 keys than 2048 x 8 (a smaller histogram to scan, fewer chunk setups);
    // larger host-counted sorts take chunks of up to 262144 keys, about 8 per host thread (RadixSort::
    // chunkSizeFor): spheres-1M bvh/sort x0.77-0.83, where each chunk's 1024 counters cost 1/8 of its keys
    // and each output line was written by several chunks (docs/prims.md).
    SortShape shape;
    shape.subgroupSize = ctx.subgroupSize();
    bool cpu = ctx.info().isCpu();
    shape.rows = std::max(1u, (cpu ? 8192u : 2048u) / shape.subgroupSize);
    shape.subgroups = cpu ? 1 : std::clamp(256u / shape.subgroupSize, 1u, 8u);
    shape.matchWithShuffles = shape.subgroupSize <= 16;
    shape.adaptiveChunks = cpu;
    return shape;
}

void requirePinnedSubgroupSize(const Context& ctx, const std::string& primitive) {
    const DeviceInfo& info = ctx.info();
    if (info.subgroupSize == 0 || (info.subgroupSize & (info.subgroupSize - 1)) != 0 ||
        info.subgroupSize > 128)
        throw std::runtime_error(primitive + " needs a power-of-two subgroup size of at most 128; " +
                                 info.name + " reports " + std::to_string(info.subgroupSize));
    if (info.minSubgroupSize != info.maxSubgroupSize && !ctx.canRequireSubgroupSize())
        throw std::runtime_error(primitive + " needs a fixed subgroup size, but " + info.name +
                                 " varies it (" + std::to_string(info.minSubgroupSize) + " to " +
                                 std::to_string(info.maxSubgroupSize) +
                                 ") and lacks subgroupSizeControl with computeFullSubgroups");
}

uint64_t ScanLevels::groups(uint32_t level) const {
    uint64_t length = maxLength.at(level);
    return std::max<uint64_t>(1, (length + tileSize - 1) / tileSize);
}

ScanLevels planScanLevels(uint32_t maxCount, uint32_t tileSize, uint32_t bytesPerEntry) {
    ScanLevels levels;
    levels.tileSize = tileSize;
    levels.maxLength.push_back(maxCount);
    levels.offset.push_back(0);
    while (levels.maxLength.back() > tileSize) {
        uint32_t length = levels.maxLength.back();
        uint32_t next = length / tileSize + (length % tileSize != 0 ? 1 : 0);
        levels.offset.push_back(levels.scratchBytes);
        levels.maxLength.push_back(next);
        // 256-byte steps keep every level's address aligned for any element type and cache line.
        levels.scratchBytes += alignUp(static_cast<VkDeviceSize>(next) * bytesPerEntry, 256);
    }
    return levels;
}

}  // namespace prims_detail
}  // namespace rt
