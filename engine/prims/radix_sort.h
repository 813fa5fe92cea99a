#pragma once
// Stable LSD radix sort of key-value pairs: 32- or 64-bit keys, uint32 values, only the low `keyBits` key
// bits (ceil(keyBits / d) passes of d-bit digits, d = 8 unless RadixSortOptions::digitBits says otherwise:
// a 30-bit Morton code takes 4, or 3 with 10-bit digits, a 63-bit one 8). Each pass
// is reduce-then-scan (Merrill & Grimshaw 2011): digit histograms per chunk (2048 keys on GPUs, 8192 on CPU
// devices, each owned by one subgroup), one PrefixScan of them, then a scatter that ranks keys stably inside
// each chunk with subgroup ballots or shuffles. No work-group waits for another, no subgroup waits for
// another, and nothing assumes a subgroup size: it is a specialization constant (lavapipe 8, NVIDIA 32, AMD
// 64). Stability is part of the contract: pairs with equal key bits keep their input order. Barrier contract:
// see engine/prims/prims_common.h. Timing scope: "sort", with "histogram", "scan" and "scatter" inside.
#include "engine/prims/prefix_scan.h"
#include "engine/prims/prims_common.h"
#include "engine/vk/buffer.h"
#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"

namespace rt {

class CommandRecorder;
class Context;

// The pairs and their ping-pong partners, each with room for count.capacity() elements. Pass p reads
// (keys, values) when p is even and (keysAlt, valuesAlt) when odd, and writes the other pair.
// values and valuesAlt may both be empty: a keys-only sort, for 64-bit keys that carry a 32-bit payload
// above keyBits (8 bytes read and written per pair and pass instead of 4 + 4 read, 4 + 4 written).
struct RadixSortBuffers {
    DeviceSpan keys;  // the input; holds the result when passCount(keyBits) is even
    DeviceSpan values;
    DeviceSpan keysAlt;  // holds the result when passCount(keyBits) is odd; contents on entry are ignored
    DeviceSpan valuesAlt;
    // Optional, both or neither, with a sort built with RadixSortOptions::keysFromTexels: sets that view keys
    // and keysAlt as texels (RadixKeyTexels), which the passes then read the input keys through, and
    // scratchTexels, how many texels the sets' scratch holds (RadixKeyTexels::scratchTexels(); record()
    // refuses a sort that needs more).
    VkDescriptorSet keyTexels = VK_NULL_HANDLE;
    VkDescriptorSet keyAltTexels = VK_NULL_HANDLE;
    uint32_t scratchTexels = 0;
};

// How the scatter ranks equal digits within a row of a subgroup (shaders/prims/radix_scatter.comp). Auto
// picks shuffles on subgroups of at most 16 lanes (a vector permute on lavapipe) and ballots on wider ones.
enum class RadixRanking { Auto, Ballots, Shuffles };

// Defaults come from the device (prims_detail::sortShape); tests force the other choices so that every
// path stays covered on any device.
struct RadixSortOptions {
    RadixRanking ranking = RadixRanking::Auto;
    uint32_t chunkKeys = 0;              // keys per subgroup chunk, a multiple of the subgroup size; 0 = auto
    uint32_t subgroupsPerWorkgroup = 0;  // independent chunks per workgroup, 1..8; 0 = auto
    // Bits per digit (0 means 8): 1..11 (gpu::kRadixMaxDigitBits), with 2^digitBits a multiple of the
    // subgroup size. Wider digits mean fewer passes and a longer histogram: 10-bit digits sort 30-bit keys
    // in 3 passes.
    uint32_t digitBits = 0;
    // Also build the passes that read their input keys through texel views, used by record() for buffers
    // that carry key texel sets (RadixSortBuffers::keyTexels / keyAltTexels, made by RadixKeyTexels)
    // instead of by address: faster on lavapipe (docs/prims.md, "Keys through texel views"). Their
    // histogram counts per lane, and their scatter keeps its running offsets, in the sets' storage texels
    // instead of shared memory (each lane's counters: meant for CPU devices' narrow subgroups).
    bool keysFromTexels = false;
};

struct RadixSortResult {
    DeviceSpan keys;
    DeviceSpan values;
    bool inAlternate = false;  // the result is in keysAlt / valuesAlt
};

// The layout of a RadixKeyTexels set: binding 0 the keys as uniform texels, binding 1 the scratch as R32UI
// storage texels (bvh/morton's fused histogram counts in the same scratch, shaders/bvh/morton_codes.comp).
std::vector<BindingDesc> radixKeyTexelBindings();

// A set of that layout over a one-texel buffer (both bindings), and its layout: what pipelines declaring
// the set bind when they read nothing through it (the address passes, bvh/morton without lane counters).
class RadixKeyTexelPlaceholder {
public:
    RadixKeyTexelPlaceholder() = default;
    RadixKeyTexelPlaceholder(const Context& ctx, const std::string& debugName);
    VkDescriptorSetLayout layout() const { return set_.layout(); }
    VkDescriptorSet set() const { return set_.set(); }

private:
    Buffer buffer_;
    TexelBufferView view_;
    BindingSet set_;
};

class RadixSort {
public:
    explicit RadixSort(const Context& ctx, const RadixSortOptions& options = {});

    static uint32_t passCount(uint32_t keyBits, uint32_t digitBits) {
        return (keyBits + digitBits - 1) / digitBits;
    }
    uint32_t passCount(uint32_t keyBits) const { return passCount(keyBits, digitBits_); }
    bool resultInAlternate(uint32_t keyBits) const { return passCount(keyBits) % 2 == 1; }
    uint32_t digitBits() const { return digitBits_; }
    bool buildsTexelPasses() const { return keysFromTexels_; }  // RadixSortOptions::keysFromTexels

    // Scratch for up to maxCount pairs: the digit histograms (about maxCount / 8 uint32) and their scan.
    VkDeviceSize scratchBytes(uint32_t maxCount) const;
    // Storage texels the texel passes need for up to maxCount pairs: per chunk, one counter per digit and
    // lane (the histogram), reused for one running offset per digit (the scatter).
    uint64_t scratchTexels(uint32_t maxCount) const;
    // Keys per chunk (one subgroup's share of a pass) for a sort of count keys: the histogram holds
    // 2^digitBits counters per chunk. chunkSize() is the smallest, used for device counts and small sorts;
    // on CPU devices a large sort takes larger chunks, about 8 per host thread (chunkKeys fixes the size).
    uint32_t chunkSize() const { return shape_.chunkSize(); }
    uint32_t chunkSizeFor(ElementCount count) const;
    // The largest chunk, in rows: a subgroup walks its chunk in one loop, and llvmpipe ends every loop of
    // an 8-lane group after 65535 iterations in all.
    static constexpr uint32_t kMaxChunkRows = 32768;
    bool ranksWithShuffles() const { return shape_.matchWithShuffles; }

    // Sorts count pairs by key bits [0, keyBits) (1..32 for Bits32, 1..64 for Bits64; 0 leaves the input as
    // it is). Key bits at or above keyBits are carried along but do not take part in the order.
    // firstHistogramRecorded: the caller has already written the first pass's digit counts into
    // histogram(scratch), as prims/radix_histogram would (chunks of chunkSizeFor(count) keys,
    // subgroupsPerWorkgroup() per work-group, counts[d * chunks + c] for the keys' low digitBits() bits)
    // with a barrier after; host counts and keyBits >= digitBits() only. bvh/morton does this
    // (shaders/bvh/morton_codes.comp).
    RadixSortResult record(CommandRecorder& rec, const RadixSortBuffers& buffers, KeyWidth width,
                           uint32_t keyBits, ElementCount count, DeviceSpan scratch,
                           bool firstHistogramRecorded = false) const;
    // Where record() keeps the digit counts in its scratch, and the work-group shape of its chunks.
    static DeviceSpan histogram(DeviceSpan scratch);
    uint32_t subgroupsPerWorkgroup() const { return shape_.subgroups; }

private:
    uint32_t histogramLength(uint32_t maxCount) const;
    PrefixScan scan_;
    prims_detail::SortShape shape_;
    uint32_t digitBits_ = 8;  // gpu::kRadixBits
    uint32_t buckets() const { return 1u << digitBits_; }
    bool keysFromTexels_ = false;
    // Set 0 of the histogram and scatter pipelines when the keys come by address, so that it is always valid.
    RadixKeyTexelPlaceholder keyTexelPlaceholder_;
    // Pipelines are compiled on first use (a sort uses 2-3 of its 13; on lavapipe each takes a while).
    const ComputePipeline& setupPipeline() const;
    const ComputePipeline& histogramPipeline(bool texels, uint32_t words) const;
    const ComputePipeline& scatterPipeline(bool texels, uint32_t words, bool withValues) const;
    const Context* ctx_ = nullptr;
    mutable ComputePipeline setup_;
    // By keys from texels (only with RadixSortOptions::keysFromTexels), then key words - 1, then (scatter)
    // 1 with values.
    mutable ComputePipeline histogram_[2][2];
    mutable ComputePipeline scatter_[2][2][2];
    // A count on the GPU: the histogram and scatter dispatch for it (prims/radix_setup), shared by the
    // sorts recorded one after another (each one's barriers order its reads before the next one's write).
    Buffer dispatchArgs_;
};

// What a texel-path sort (RadixSortOptions::keysFromTexels) binds as set 0: texel views of its two key
// arrays (R32UI texels for 32-bit keys, RG32UI for 64-bit ones, over the whole of each buffer) and an R32UI
// storage texel buffer of its own for the passes' counters and running offsets, in the two descriptor sets
// RadixSortBuffers takes. The key buffers need VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT and must outlive
// this; the scratch is sized for `sort` and as many keys as `keys` holds. Throws if a buffer holds more
// keys, or the scratch would need more texels, than the device's maxTexelBufferElements (fits(): check
// first).
class RadixKeyTexels {
public:
    RadixKeyTexels() = default;
    RadixKeyTexels(const Context& ctx, const RadixSort& sort, const Buffer& keys, const Buffer& keysAlt,
                   KeyWidth width, const std::string& debugName);
    static bool fits(const Context& ctx, const RadixSort& sort, uint32_t capacity);
    VkDescriptorSet keys() const { return keysSet_.set(); }
    VkDescriptorSet keysAlt() const { return keysAltSet_.set(); }
    uint32_t scratchTexels() const { return scratchTexels_; }
    uint64_t deviceBytes() const {
        return scratch_.sizeBytes();
    }  // the scratch; the key buffers are the caller's

private:
    TexelBufferView keysView_, keysAltView_;
    Buffer scratch_;
    TexelBufferView scratchView_;
    BindingSet keysSet_, keysAltSet_;
    uint32_t scratchTexels_ = 0;
};

}  // namespace rt
