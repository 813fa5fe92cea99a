#include "engine/prims/radix_sort.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/prims.h"

namespace rt {
namespace {

// Scratch layout: the histogram length for device counts, the digit histograms, then their scan's scratch.
constexpr VkDeviceSize kHistogramCountBytes = 256;

uint32_t chunksFor(uint32_t count, uint32_t chunkSize) {
    return count / chunkSize + (count % chunkSize != 0 ? 1 : 0);
}

}  // namespace

RadixSort::RadixSort(const Context& ctx, const RadixSortOptions& options)
    : scan_(ctx), shape_(prims_detail::sortShape(ctx)) {
    prims_detail::requirePinnedSubgroupSize(ctx, "RadixSort");
    if (options.ranking != RadixRanking::Auto)
        shape_.matchWithShuffles = options.ranking == RadixRanking::Shuffles;
    if (options.chunkKeys != 0) {
        if (options.chunkKeys % shape_.subgroupSize != 0)
            throw std::logic_error("RadixSort: chunkKeys " + std::to_string(options.chunkKeys) +
                                   " is not a multiple of the subgroup size " +
                                   std::to_string(shape_.subgroupSize));
        shape_.rows = options.chunkKeys / shape_.subgroupSize;
        shape_.adaptiveChunks = false;
    }
    if (options.subgroupsPerWorkgroup != 0) {
        if (options.subgroupsPerWorkgroup > 8)
            throw std::logic_error("RadixSort: more than 8 subgroups per workgroup");
        shape_.subgroups = options.subgroupsPerWorkgroup;
    }
    if (options.digitBits != 0) {
        if (options.digitBits > gpu::kRadixMaxDigitBits ||
            (1u << options.digitBits) % shape_.subgroupSize != 0)
            throw std::logic_error("RadixSort: " + std::to_string(options.digitBits) +
                                   "-bit digits; 2^digitBits must be a multiple of the subgroup size (" +
                                   std::to_string(shape_.subgroupSize) + ") and digitBits at most " +
                                   std::to_string(gpu::kRadixMaxDigitBits));
        digitBits_ = options.digitBits;
    }
    if (uint64_t{shape_.subgroups} * buckets() * 4 > ctx.info().maxComputeSharedMemoryBytes)
        throw std::logic_error("RadixSort: " + std::to_string(digitBits_) + "-bit digits need " +
                               std::to_string(uint64_t{shape_.subgroups} * buckets() * 4) +
                               " bytes of shared memory per workgroup, more than the device has");
    setup_ = ComputePipeline(
        ctx, PipelineDesc{"prims/radix_setup", ctx.subgroupSize(), sizeof(gpu::RadixSetupPush), {buckets()}});
    dispatchArgs_ = Buffer(ctx, 16, MemoryUsage::DeviceLocal, "prims/radix-dispatch-args");
    for (uint32_t words = 1; words <= 2; ++words) {
        std::vector<uint32_t> spec = {words, shape_.matchWithShuffles ? 1u : 0u};
        std::vector<uint32_t> histogramSpec = spec;
        histogramSpec.push_back(digitBits_);
        histogram_[words - 1] =
            ComputePipeline(ctx, PipelineDesc{"prims/radix_histogram", shape_.workgroupSize(),
                                              sizeof(gpu::RadixPush), histogramSpec});
        for (uint32_t withValues = 0; withValues <= 1; ++withValues) {
            std::vector<uint32_t> scatterSpec = spec;
            scatterSpec.push_back(withValues);
            scatterSpec.push_back(digitBits_);
            scatter_[words - 1][withValues] = ComputePipeline(
                ctx,
                PipelineDesc{"prims/radix_scatter", shape_.workgroupSize(), sizeof(gpu::RadixPush), scatterSpec});
        }
    }
}

uint32_t RadixSort::chunkSizeFor(ElementCount count) const {
    const uint32_t smallest = shape_.chunkSize();
    if (!shape_.adaptiveChunks || count.onDevice()) return smallest;
    // About 8 chunks per host thread that the CPU device can run work-groups on, in whole multiples of the
    // smallest chunk, at most kMaxChunkRows rows (lavapipe's loop limit).
    const uint64_t threads = std::max(1u, std::thread::hardware_concurrency());
    const uint64_t wanted = (uint64_t{count.host} + 8 * threads - 1) / (8 * threads);
    const uint64_t largest = uint64_t{kMaxChunkRows} * shape_.subgroupSize;
    const uint64_t multiple = (wanted + smallest - 1) / smallest * smallest;
    return static_cast<uint32_t>(
        std::clamp<uint64_t>(multiple, smallest, std::max<uint64_t>(smallest, largest)));
}

VkDeviceSize RadixSort::scratchBytes(uint32_t maxCount) const {
    uint32_t histogramLength = chunksFor(maxCount, shape_.chunkSize()) * buckets();
    return kHistogramCountBytes + prims_detail::alignUp(VkDeviceSize(histogramLength) * 4, 256) +
           scan_.scratchBytes(histogramLength);
}

DeviceSpan RadixSort::histogram(DeviceSpan scratch) {
    return scratch.subspan(kHistogramCountBytes, scratch.sizeBytes - kHistogramCountBytes);
}

RadixSortResult RadixSort::record(CommandRecorder& rec, const RadixSortBuffers& buffers, KeyWidth width,
                                  uint32_t keyBits, ElementCount count, DeviceSpan scratch,
                                  bool firstHistogramRecorded) const {
    requireCount(count, "RadixSort");
    if (firstHistogramRecorded && (count.onDevice() || keyBits < digitBits_))
        throw std::logic_error(
            "RadixSort: a first histogram recorded by the caller needs a host count and "
            "a full first digit");
    const uint32_t keyWords = static_cast<uint32_t>(width);
    if (keyBits > 32 * keyWords)
        throw std::logic_error("RadixSort: " + std::to_string(keyBits) + " key bits in " +
                               std::to_string(32 * keyWords) + "-bit keys");
    const uint32_t n = count.capacity();
    VkDeviceSize keyBytes = VkDeviceSize(n) * 4 * keyWords;
    requireSpan(buffers.keys, keyBytes, "RadixSort", "keys");
    const bool keysOnly = buffers.values.empty() && buffers.valuesAlt.empty();
    if (!keysOnly) requireSpan(buffers.values, VkDeviceSize(n) * 4, "RadixSort", "values");
    requireSpan(buffers.keysAlt, keyBytes, "RadixSort", "keysAlt");
    if (!keysOnly) requireSpan(buffers.valuesAlt, VkDeviceSize(n) * 4, "RadixSort", "valuesAlt");
    requireSpan(scratch, scratchBytes(n), "RadixSort", "the scratch");
    if (width == KeyWidth::Bits64 && (buffers.keys.address % 8 != 0 || buffers.keysAlt.address % 8 != 0))
        throw std::logic_error("RadixSort: 64-bit keys must start at 8-byte aligned addresses");

    const uint32_t passes = passCount(keyBits);
    const bool alternate = passes % 2 == 1;
    RadixSortResult result{alternate ? buffers.keysAlt : buffers.keys,
                           alternate ? buffers.valuesAlt : buffers.values, alternate};
    auto scope = rec.scope("sort");
    const uint32_t chunk = chunkSizeFor(count);
    const uint32_t maxChunks = chunksFor(n, chunk);
    if (passes == 0 || maxChunks == 0) {
        rec.barrier();
        return result;
    }
    const uint32_t maxHistogram = maxChunks * buckets();
    const uint64_t workgroups = (maxChunks + shape_.subgroups - 1) / shape_.subgroups;
    DeviceSpan histogramCount = scratch.subspan(0, 4);
    DeviceSpan histogram = scratch.subspan(kHistogramCountBytes, VkDeviceSize(maxHistogram) * 4);
    VkDeviceSize scanOffset =
        kHistogramCountBytes + prims_detail::alignUp(VkDeviceSize(maxHistogram) * 4, 256);
    DeviceSpan scanScratch = scratch.subspan(scanOffset, scratch.sizeBytes - scanOffset);

    // The histogram scan needs its own length: known here for a host count, computed on the GPU otherwise.
    ElementCount scanCount = ElementCount::fromHost(chunksFor(count.host, chunk) * buckets());
    if (count.onDevice()) {
        gpu::RadixSetupPush setup{count.device,
                                  histogramCount.address,
                                  dispatchArgs_.address(),
                                  count.max,
                                  chunk,
                                  shape_.subgroups,
                                  rec.context().info().maxComputeWorkGroupCountX};
        rec.bind(setup_);
        rec.push(setup);
        rec.dispatch(1);
        rec.barrier();
        scanCount = ElementCount::fromDevice(histogramCount.address, maxHistogram);
    }

    // Sized for the count: by the host, or by radix_setup for a count on the GPU.
    auto dispatchChunks = [&] {
        if (count.onDevice()) {
            rec.dispatchIndirect(dispatchArgs_, 0);
        } else {
            rec.dispatchGroups(workgroups);
        }
    };
    const ComputePipeline& histogramPipeline = histogram_[keyWords - 1];
    const ComputePipeline& scatterPipeline = scatter_[keyWords - 1][keysOnly ? 0 : 1];
    for (uint32_t pass = 0; pass < passes; ++pass) {
        bool fromAlt = pass % 2 == 1;
        gpu::RadixPush push{};
        push.keysIn = (fromAlt ? buffers.keysAlt : buffers.keys).address;
        push.valuesIn = (fromAlt ? buffers.valuesAlt : buffers.values).address;
        push.keysOut = (fromAlt ? buffers.keys : buffers.keysAlt).address;
        push.valuesOut = (fromAlt ? buffers.values : buffers.valuesAlt).address;
        push.histogram = histogram.address;
        push.countAddress = count.device;
        push.hostCount = count.host;
        push.maxCount = count.max;
        push.shift = pass * digitBits_;
        push.digitBits = std::min(digitBits_, keyBits - pass * digitBits_);
        push.chunkRows = chunk / shape_.subgroupSize;
        if (pass > 0 || !firstHistogramRecorded) {
            auto stage = rec.scope("histogram");
            rec.bind(histogramPipeline);
            rec.push(push);
            dispatchChunks();
            rec.barrier();
        }
        scan_.record(rec, histogram, histogram, scanCount, ScanMode::Exclusive, scanScratch);
        {
            auto stage = rec.scope("scatter");
            rec.bind(scatterPipeline);
            rec.push(push);
            dispatchChunks();
            rec.barrier();
        }
    }
    return result;
}

}  // namespace rt
