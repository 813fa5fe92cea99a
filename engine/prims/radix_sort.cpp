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

VkFormat keyTexelFormat(KeyWidth width) {
    return width == KeyWidth::Bits64 ? VK_FORMAT_R32G32_UINT : VK_FORMAT_R32_UINT;
}

}  // namespace

std::vector<BindingDesc> radixKeyTexelBindings() {
    return {{0, BindingKind::UniformTexelBuffer}, {1, BindingKind::StorageTexelBuffer}};
}

RadixKeyTexelPlaceholder::RadixKeyTexelPlaceholder(const Context& ctx, const std::string& debugName)
    : buffer_(ctx, 16, MemoryUsage::DeviceLocal, debugName + "/placeholder",
              VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT),
      view_(ctx, buffer_, VK_FORMAT_R32_UINT, 4, debugName + "/placeholder-view"),
      set_(ctx, radixKeyTexelBindings(), debugName + "/placeholder-set") {
    set_.writeTexelBuffer(0, view_);
    set_.writeStorageTexelBuffer(1, view_);
}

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
    keysFromTexels_ = options.keysFromTexels;
    keyTexelPlaceholder_ = RadixKeyTexelPlaceholder(ctx, "prims/radix-key-texels");
    ctx_ = &ctx;
    dispatchArgs_ = Buffer(ctx, 16, MemoryUsage::DeviceLocal, "prims/radix-dispatch-args");
}

const ComputePipeline& RadixSort::setupPipeline() const {
    if (!setup_.handle())
        setup_ = ComputePipeline(
            *ctx_, PipelineDesc{
                       "prims/radix_setup", ctx_->subgroupSize(), sizeof(gpu::RadixSetupPush), {buckets()}});
    return setup_;
}

const ComputePipeline& RadixSort::histogramPipeline(bool texels, uint32_t words) const {
    ComputePipeline& p = histogram_[texels ? 1 : 0][words - 1];
    if (!p.handle())
        p = ComputePipeline(*ctx_, PipelineDesc{"prims/radix_histogram",
                                                shape_.workgroupSize(),
                                                sizeof(gpu::RadixPush),
                                                {words, shape_.matchWithShuffles ? 1u : 0u, digitBits_,
                                                 0u /* id 5, unused */, texels ? 1u : 0u},
                                                {keyTexelPlaceholder_.layout()}});
    return p;
}

const ComputePipeline& RadixSort::scatterPipeline(bool texels, uint32_t words, bool withValues) const {
    ComputePipeline& p = scatter_[texels ? 1 : 0][words - 1][withValues ? 1 : 0];
    if (!p.handle())
        p = ComputePipeline(*ctx_, PipelineDesc{"prims/radix_scatter",
                                                shape_.workgroupSize(),
                                                sizeof(gpu::RadixPush),
                                                {words, shape_.matchWithShuffles ? 1u : 0u,
                                                 withValues ? 1u : 0u, digitBits_, texels ? 1u : 0u},
                                                {keyTexelPlaceholder_.layout()}});
    return p;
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

uint32_t RadixSort::histogramLength(uint32_t maxCount) const {
    return chunksFor(maxCount, shape_.chunkSize()) * buckets();
}

VkDeviceSize RadixSort::scratchBytes(uint32_t maxCount) const {
    const uint32_t length = histogramLength(maxCount);
    return kHistogramCountBytes + prims_detail::alignUp(VkDeviceSize(length) * 4, 256) +
           scan_.scratchBytes(length);
}

uint64_t RadixSort::scratchTexels(uint32_t maxCount) const {
    return uint64_t{histogramLength(maxCount)} * shape_.subgroupSize;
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
    const bool texels = buffers.keyTexels != VK_NULL_HANDLE;
    if (texels != (buffers.keyAltTexels != VK_NULL_HANDLE))
        throw std::logic_error("RadixSort: key texel sets for one of keys and keysAlt only");
    if (texels && !keysFromTexels_)
        throw std::logic_error("RadixSort: key texel sets given to a sort built without keysFromTexels");
    if (texels && buffers.scratchTexels < scratchTexels(n))
        throw std::logic_error("RadixSort: the key texel sets hold " + std::to_string(buffers.scratchTexels) +
                               " scratch texels, a sort of " + std::to_string(n) + " keys needs " +
                               std::to_string(scratchTexels(n)));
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
        rec.bind(setupPipeline());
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
    const ComputePipeline& histogramKernel = histogramPipeline(texels, keyWords);
    const ComputePipeline& scatterKernel = scatterPipeline(texels, keyWords, !keysOnly);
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
        VkDescriptorSet keySet = !texels   ? keyTexelPlaceholder_.set()
                                 : fromAlt ? buffers.keyAltTexels
                                           : buffers.keyTexels;
        if (pass > 0 || !firstHistogramRecorded) {
            auto stage = rec.scope("histogram");
            rec.bind(histogramKernel);
            rec.bindSet(keySet);
            rec.push(push);
            dispatchChunks();
            rec.barrier();
        }
        scan_.record(rec, histogram, histogram, scanCount, ScanMode::Exclusive, scanScratch);
        {
            auto stage = rec.scope("scatter");
            rec.bind(scatterKernel);
            rec.bindSet(keySet);
            rec.push(push);
            dispatchChunks();
            rec.barrier();
        }
    }
    return result;
}

RadixKeyTexels::RadixKeyTexels(const Context& ctx, const RadixSort& sort, const Buffer& keys,
                               const Buffer& keysAlt, KeyWidth width, const std::string& debugName) {
    const VkDeviceSize keyBytes = 4 * static_cast<VkDeviceSize>(width);
    keysView_ = TexelBufferView(ctx, keys, keyTexelFormat(width), keyBytes, debugName + "/keys-view");
    keysAltView_ =
        TexelBufferView(ctx, keysAlt, keyTexelFormat(width), keyBytes, debugName + "/keys-alt-view");
    const auto capacity =
        static_cast<uint32_t>(std::min<VkDeviceSize>(keys.sizeBytes() / keyBytes, UINT32_MAX));
    const uint64_t texels = std::max<uint64_t>(sort.scratchTexels(capacity), 1);
    if (texels > ctx.info().maxTexelBufferElements)
        throw std::runtime_error("the texel sort of " + std::to_string(capacity) + " keys needs " +
                                 std::to_string(texels) + " scratch texels, more than this device's " +
                                 "maxTexelBufferElements (" +
                                 std::to_string(ctx.info().maxTexelBufferElements) + ")");
    scratchTexels_ = static_cast<uint32_t>(texels);
    scratch_ = Buffer(ctx, VkDeviceSize{scratchTexels_} * 4, MemoryUsage::DeviceLocal,
                      debugName + "/texel-scratch", VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT);
    scratchView_ = TexelBufferView(ctx, scratch_, VK_FORMAT_R32_UINT, 4, debugName + "/texel-scratch-view");
    keysSet_ = BindingSet(ctx, radixKeyTexelBindings(), debugName + "/keys-set");
    keysSet_.writeTexelBuffer(0, keysView_);
    keysSet_.writeStorageTexelBuffer(1, scratchView_);
    keysAltSet_ = BindingSet(ctx, radixKeyTexelBindings(), debugName + "/keys-alt-set");
    keysAltSet_.writeTexelBuffer(0, keysAltView_);
    keysAltSet_.writeStorageTexelBuffer(1, scratchView_);
}

bool RadixKeyTexels::fits(const Context& ctx, const RadixSort& sort, uint32_t capacity) {
    const uint64_t limit = ctx.info().maxTexelBufferElements;
    return capacity <= limit && sort.scratchTexels(capacity) <= limit;
}

}  // namespace rt
