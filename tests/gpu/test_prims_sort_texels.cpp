// RadixSort's texel passes (RadixSortOptions::keysFromTexels, the LBVH build's sort on CPU devices) against
// std::stable_sort: keys through texel views, counters and running offsets in RadixKeyTexels' storage
// texels, and the checks record() makes of the sets it is given.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

#include "engine/prims/radix_sort.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "shaders/shared/prims.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

class PrimsSortTexelTest : public test::GpuTest {};

// Random keys of `width` bits (32 or 64).
std::vector<uint64_t> randomKeys(size_t n, uint32_t width, uint32_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<uint64_t> keys(n);
    for (uint64_t& k : keys) k = width == 64 ? rng() : rng() & 0xFFFFFFFFull;
    return keys;
}

// The passes that read their input keys through texel views (RadixSortOptions::keysFromTexels, the LBVH
// build's on CPU devices): both key widths, with values and keys only, one pass and several (the result in
// either buffer), a count on the GPU, and the widest digits over chunks of the most rows (their per-lane
// counters and rows are the most loop iterations a histogram subgroup runs), against std::stable_sort.
TEST_F(PrimsSortTexelTest, KeysThroughTexelViews) {
    RadixSortOptions options;
    options.keysFromTexels = true;
    RadixSort narrow(ctx(), options);
    ASSERT_TRUE(narrow.buildsTexelPasses());
    options.digitBits = gpu::kRadixMaxDigitBits;
    RadixSort wide(ctx(), options);
    const VkBufferUsageFlags texelUsage = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    struct Case {
        KeyWidth width;
        uint32_t keyBits;
        bool values;
        bool deviceCount;
        uint32_t n;
        bool wideDigits = false;
    };
    const uint32_t d = narrow.digitBits();
    // Enough keys for chunks of kMaxChunkRows rows whatever the host's thread count
    // (RadixSort::chunkSizeFor).
    const uint32_t longChunks = std::min<uint32_t>(RadixSort::kMaxChunkRows * ctx().subgroupSize() * 8 *
                                                       std::max(1u, std::thread::hardware_concurrency()),
                                                   (1u << 24)) +
                                9;
    const Case cases[] = {{KeyWidth::Bits32, 32, true, false, 100003},
                          {KeyWidth::Bits32, d, true, true, 5000},
                          {KeyWidth::Bits64, 30, false, false, 70001},
                          {KeyWidth::Bits64, 64, true, false, 20000},
                          {KeyWidth::Bits64, 2 * d, false, true, 3 * narrow.chunkSize() + 5},
                          {KeyWidth::Bits32, 2 * gpu::kRadixMaxDigitBits, false, false, longChunks, true}};
    for (const Case& c : cases) {
        const RadixSort& sort = c.wideDigits ? wide : narrow;
        const uint32_t words = static_cast<uint32_t>(c.width);
        SCOPED_TRACE(std::to_string(32 * words) + "-bit keys, " + std::to_string(c.keyBits) +
                     " key bits, n " + std::to_string(c.n) + (c.values ? ", values" : ", keys only") +
                     (c.deviceCount ? ", device count" : "") + (c.wideDigits ? ", widest digits" : ""));
        std::vector<uint64_t> keys = randomKeys(c.n, 32 * words, c.n + c.keyBits);
        std::vector<uint32_t> keyWords(size_t(c.n) * words);
        for (uint32_t i = 0; i < c.n; ++i) {
            keyWords[size_t(i) * words] = uint32_t(keys[i]);
            if (words == 2) keyWords[size_t(i) * 2 + 1] = uint32_t(keys[i] >> 32);
        }
        std::vector<uint32_t> values(c.n);
        std::iota(values.begin(), values.end(), 0u);
        Buffer in(ctx(), keyWords.size() * 4, MemoryUsage::DeviceLocal, "test/texel-keys", texelUsage);
        Buffer alt(ctx(), keyWords.size() * 4, MemoryUsage::DeviceLocal, "test/texel-keys-alt", texelUsage);
        Buffer valuesIn(ctx(), size_t(c.n) * 4, MemoryUsage::DeviceLocal, "test/texel-values");
        Buffer valuesAlt(ctx(), size_t(c.n) * 4, MemoryUsage::DeviceLocal, "test/texel-values-alt");
        Buffer count(ctx(), 4, MemoryUsage::DeviceLocal, "test/texel-count");
        Buffer scratch(ctx(), sort.scratchBytes(c.n), MemoryUsage::DeviceLocal, "test/texel-scratch");
        in.upload(keyWords);
        valuesIn.upload(values);
        count.upload(std::vector<uint32_t>{c.n});
        RadixKeyTexels texels(ctx(), sort, in, alt, c.width, "test/texel-views");
        RadixSortBuffers buffers{in, c.values ? DeviceSpan(valuesIn) : DeviceSpan(), alt,
                                 c.values ? DeviceSpan(valuesAlt) : DeviceSpan()};
        buffers.keyTexels = texels.keys();
        buffers.keyAltTexels = texels.keysAlt();
        buffers.scratchTexels = texels.scratchTexels();
        ElementCount n =
            c.deviceCount ? ElementCount::fromDevice(count.address(), c.n) : ElementCount::fromHost(c.n);
        CommandRecorder rec(ctx());
        RadixSortResult result = sort.record(rec, buffers, c.width, c.keyBits, n, scratch);
        rec.submitAndWait();
        const uint64_t mask = c.keyBits >= 64 ? ~0ull : (1ull << c.keyBits) - 1;
        std::vector<uint32_t> order(c.n);
        std::iota(order.begin(), order.end(), 0u);
        std::stable_sort(order.begin(), order.end(),
                         [&](uint32_t a, uint32_t b) { return (keys[a] & mask) < (keys[b] & mask); });
        std::vector<uint32_t> got = (result.inAlternate ? alt : in).download<uint32_t>(keyWords.size());
        std::vector<uint32_t> gotValues =
            c.values ? (result.inAlternate ? valuesAlt : valuesIn).download<uint32_t>(c.n)
                     : std::vector<uint32_t>();
        size_t bad = c.n;
        for (uint32_t i = 0; i < c.n && bad == c.n; ++i) {
            uint64_t key =
                words == 2 ? (uint64_t(got[2 * size_t(i) + 1]) << 32) | got[2 * size_t(i)] : got[i];
            if (key != keys[order[i]] || (c.values && gotValues[i] != order[i])) bad = i;
        }
        EXPECT_EQ(bad, c.n) << "first wrong pair at " << bad;
    }
}

// The texel path reads the views, not the addresses: a one-pass sort whose key texels view other keys sorts
// those. Sets for one buffer only, or for a sort built without the texel passes, are refused.
TEST_F(PrimsSortTexelTest, TexelViewsAreWhatTheKeysAreReadFrom) {
    RadixSortOptions options;
    options.keysFromTexels = true;
    RadixSort sort(ctx(), options);
    const uint32_t n = 4000, keyBits = sort.digitBits();
    std::vector<uint32_t> addressKeys(n), viewedKeys(n);
    for (uint32_t i = 0; i < n; ++i) {
        addressKeys[i] = i % 7;
        viewedKeys[i] = (n - i) * 2654435761u % (1u << keyBits);
    }
    const VkBufferUsageFlags texelUsage = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    Buffer in(ctx(), n * 4, MemoryUsage::DeviceLocal, "test/view-keys", texelUsage);
    Buffer viewed(ctx(), n * 4, MemoryUsage::DeviceLocal, "test/view-other", texelUsage);
    Buffer alt(ctx(), n * 4, MemoryUsage::DeviceLocal, "test/view-alt", texelUsage);
    Buffer scratch(ctx(), sort.scratchBytes(n), MemoryUsage::DeviceLocal, "test/view-scratch");
    in.upload(addressKeys);
    viewed.upload(viewedKeys);
    RadixKeyTexels texels(ctx(), sort, viewed, alt, KeyWidth::Bits32, "test/view-views");
    RadixSortBuffers buffers{in, {}, alt, {}};
    buffers.keyTexels = texels.keys();
    buffers.keyAltTexels = texels.keysAlt();
    buffers.scratchTexels = texels.scratchTexels();
    CommandRecorder rec(ctx());
    RadixSortResult result =
        sort.record(rec, buffers, KeyWidth::Bits32, keyBits, ElementCount::fromHost(n), scratch);
    rec.submitAndWait();
    ASSERT_TRUE(result.inAlternate);
    std::vector<uint32_t> expected = viewedKeys;
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(alt.download<uint32_t>(n), expected);

    // Sets whose running offsets are too few for the count are refused before anything is recorded.
    RadixSortBuffers fewTexels = buffers;
    fewTexels.scratchTexels = static_cast<uint32_t>(sort.scratchTexels(n) - 1);
    EXPECT_THROW(sort.record(rec, fewTexels, KeyWidth::Bits32, keyBits, ElementCount::fromHost(n), scratch),
                 std::logic_error);
    EXPECT_GE(texels.scratchTexels(), sort.scratchTexels(n));
    RadixSortBuffers oneSet{in, {}, alt, {}};
    oneSet.keyTexels = texels.keys();
    EXPECT_THROW(sort.record(rec, oneSet, KeyWidth::Bits32, keyBits, ElementCount::fromHost(n), scratch),
                 std::logic_error);
    RadixSort plain(ctx());
    EXPECT_FALSE(plain.buildsTexelPasses());
    EXPECT_THROW(plain.record(rec, buffers, KeyWidth::Bits32, keyBits, ElementCount::fromHost(n), scratch),
                 std::logic_error);
}

}  // namespace
}  // namespace rt
