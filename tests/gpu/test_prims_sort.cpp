// RadixSort against std::stable_sort with fixed seeds: edge sizes (subgroup, workgroup, tile +-1, 2^k +-1),
// key distributions (all equal, sorted, reversed, random, only high bits set), 32- and 64-bit keys,
// keyBits below the key width (bits above must be ignored, keeping the pairs' order), 64-bit keys that
// differ only above bit 32, counts read from the GPU, and one large sort. Values are input indices, so
// comparing values checks stability. Many cases share one submit (the validation layer makes submits slow).
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "engine/prims/radix_sort.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

constexpr uint32_t kSentinel = 0xDEADBEEFu;

enum class Distribution { Random, AllEqual, Sorted, Reversed, HighBitsOnly, FewDistinct };

const char* name(Distribution d) {
    switch (d) {
        case Distribution::Random:
            return "random";
        case Distribution::AllEqual:
            return "all equal";
        case Distribution::Sorted:
            return "sorted";
        case Distribution::Reversed:
            return "reversed";
        case Distribution::HighBitsOnly:
            return "high bits only";
        case Distribution::FewDistinct:
            return "few distinct";
    }
    return "?";
}

// Keys of `bits` width (32 or 64), masked to nothing: sorts must ignore bits at or above keyBits themselves.
std::vector<uint64_t> makeKeys(size_t n, Distribution d, uint32_t width, uint32_t seed) {
    std::mt19937_64 rng(seed);
    uint64_t widthMask = width == 64 ? ~0ull : 0xFFFFFFFFull;
    std::vector<uint64_t> keys(n);
    for (size_t i = 0; i < n; ++i) {
        uint64_t r = rng() & widthMask;
        switch (d) {
            case Distribution::Random:
                keys[i] = r;
                break;
            case Distribution::AllEqual:
                keys[i] = 0x5A5A5A5A5A5A5A5Aull & widthMask;
                break;
            case Distribution::Sorted:
                keys[i] = i * 2654435761ull % (1ull << 20) + (uint64_t(i) << 20);
                break;
            case Distribution::Reversed:
                keys[i] = (uint64_t(n - i) << (width - 24)) & widthMask;
                break;
            case Distribution::HighBitsOnly:
                keys[i] = (r >> (width - 3)) << (width - 3);
                break;
            case Distribution::FewDistinct:
                keys[i] = (r % 5) * 0x0101010101010101ull & widthMask;
                break;
        }
        keys[i] &= widthMask;
    }
    if (d == Distribution::Sorted) std::sort(keys.begin(), keys.end());
    return keys;
}

struct SortCase {
    uint32_t n = 0;
    KeyWidth width = KeyWidth::Bits32;
    uint32_t keyBits = 32;
    Distribution distribution = Distribution::Random;
    bool deviceCount = false;
    std::vector<uint64_t> keys;
    Buffer keysBuffer, valuesBuffer, keysAlt, valuesAlt, count, scratch;
    bool inAlternate = false;
};

class PrimsSortTest : public test::GpuTest {
protected:
    // Uploads the case, records the sort; the caller submits. maxCount > n only with a device count.
    std::unique_ptr<SortCase> prepare(RadixSort& sort, CommandRecorder& rec, uint32_t n, KeyWidth width,
                                      uint32_t keyBits, Distribution d, bool deviceCount, uint32_t seed,
                                      uint32_t maxCount = 0) {
        auto c = std::make_unique<SortCase>();
        c->n = n;
        c->width = width;
        c->keyBits = keyBits;
        c->distribution = d;
        c->deviceCount = deviceCount;
        uint32_t words = static_cast<uint32_t>(width);
        c->keys = makeKeys(n, d, 32 * words, seed);
        uint32_t capacity = deviceCount ? std::max(maxCount, n) : n;
        // One sentinel element past the capacity catches writes out of range.
        size_t slots = size_t(capacity) + 1;
        std::vector<uint32_t> keyWords(slots * words, kSentinel);
        for (uint32_t i = 0; i < n; ++i) {
            if (words == 2) {
                keyWords[2 * i] = uint32_t(c->keys[i]);
                keyWords[2 * i + 1] = uint32_t(c->keys[i] >> 32);
            } else {
                keyWords[i] = uint32_t(c->keys[i]);
            }
        }
        std::vector<uint32_t> values(slots, kSentinel);
        std::iota(values.begin(), values.begin() + n, 0u);
        auto make = [&](const std::vector<uint32_t>& data, const char* debugName) {
            Buffer b(ctx(), data.size() * 4, MemoryUsage::DeviceLocal, debugName);
            b.upload(data);
            return b;
        };
        c->keysBuffer = make(keyWords, "test/sort-keys");
        c->valuesBuffer = make(values, "test/sort-values");
        c->keysAlt = make(std::vector<uint32_t>(slots * words, kSentinel), "test/sort-keys-alt");
        c->valuesAlt = make(std::vector<uint32_t>(slots, kSentinel), "test/sort-values-alt");
        c->count = make({n}, "test/sort-count");
        c->scratch =
            Buffer(ctx(), sort.scratchBytes(capacity), MemoryUsage::DeviceLocal, "test/sort-scratch");
        RadixSortBuffers buffers{c->keysBuffer, c->valuesBuffer, c->keysAlt, c->valuesAlt};
        ElementCount count =
            deviceCount ? ElementCount::fromDevice(c->count.address(), capacity) : ElementCount::fromHost(n);
        RadixSortResult result = sort.record(rec, buffers, width, keyBits, count, c->scratch);
        c->inAlternate = result.inAlternate;
        EXPECT_EQ(result.inAlternate, sort.resultInAlternate(keyBits));
        return c;
    }

    // Compares with std::stable_sort on the key bits below keyBits; values are input indices.
    void check(const SortCase& c) {
        uint64_t mask = c.keyBits >= 64 ? ~0ull : (1ull << c.keyBits) - 1;
        std::vector<uint32_t> order(c.n);
        std::iota(order.begin(), order.end(), 0u);
        std::stable_sort(order.begin(), order.end(),
                         [&](uint32_t a, uint32_t b) { return (c.keys[a] & mask) < (c.keys[b] & mask); });
        uint32_t words = static_cast<uint32_t>(c.width);
        const Buffer& keys = c.inAlternate ? c.keysAlt : c.keysBuffer;
        const Buffer& values = c.inAlternate ? c.valuesAlt : c.valuesBuffer;
        std::vector<uint32_t> gotKeys = keys.download<uint32_t>((size_t(c.n) + 1) * words);
        std::vector<uint32_t> gotValues = values.download<uint32_t>(size_t(c.n) + 1);
        std::string what = std::string(name(c.distribution)) + ", n " + std::to_string(c.n) + ", " +
                           std::to_string(32 * words) + "-bit keys, keyBits " + std::to_string(c.keyBits) +
                           (c.deviceCount ? ", device count" : "");
        size_t bad = c.n;
        for (uint32_t i = 0; i < c.n && bad == c.n; ++i) {
            uint64_t key = words == 2 ? (uint64_t(gotKeys[2 * i + 1]) << 32) | gotKeys[2 * i] : gotKeys[i];
            if (gotValues[i] != order[i] || key != c.keys[order[i]]) bad = i;
        }
        EXPECT_EQ(bad, c.n) << what << ": first wrong pair at " << bad;
        EXPECT_EQ(gotValues[c.n], kSentinel) << what << ": wrote past the count";
    }
};

TEST_F(PrimsSortTest, EdgeSizesAndDistributions32) {
    RadixSort sort(ctx());
    uint32_t tile = sort.chunkSize();
    uint32_t sg = ctx().subgroupSize();
    std::vector<uint32_t> sizes = {0,    1,    2,     sg - 1, sg,       sg + 1, 127,      128,
                                   129,  255,  256,   257,    tile - 1, tile,   tile + 1, 2 * tile + 17,
                                   4095, 4097, 65535, 65537};
    std::vector<std::unique_ptr<SortCase>> cases;
    CommandRecorder rec(ctx());
    uint32_t seed = 1;
    for (uint32_t n : sizes) {
        cases.push_back(prepare(sort, rec, n, KeyWidth::Bits32, 32, Distribution::Random, false, seed++));
        if (n > 2 && n % 2 == 1)
            cases.push_back(
                prepare(sort, rec, n, KeyWidth::Bits32, 32, Distribution::FewDistinct, true, seed++));
    }
    for (Distribution d : {Distribution::AllEqual, Distribution::Sorted, Distribution::Reversed,
                           Distribution::HighBitsOnly, Distribution::FewDistinct})
        cases.push_back(prepare(sort, rec, 3 * tile + 101, KeyWidth::Bits32, 32, d, false, seed++));
    rec.submitAndWait();
    for (const auto& c : cases) check(*c);
}

TEST_F(PrimsSortTest, FewerKeyBitsIgnoreTheBitsAbove) {
    RadixSort sort(ctx());
    EXPECT_EQ(sort.passCount(30), 4u);
    EXPECT_EQ(sort.passCount(32), 4u);
    EXPECT_EQ(sort.passCount(33), 5u);
    EXPECT_EQ(sort.passCount(63), 8u);
    EXPECT_EQ(RadixSort::passCount(30, 10), 3u);
    EXPECT_EQ(RadixSort::passCount(64, 11), 6u);
    std::vector<std::unique_ptr<SortCase>> cases;
    CommandRecorder rec(ctx());
    uint32_t seed = 50;
    // 0 bits: nothing moves. 3, 9, 24 bits: odd pass counts leave the result in the alternate buffers.
    for (uint32_t bits : {0u, 3u, 9u, 16u, 24u, 30u})
        for (Distribution d : {Distribution::Random, Distribution::HighBitsOnly})
            cases.push_back(prepare(sort, rec, 10007, KeyWidth::Bits32, bits, d, bits % 2 == 0, seed++));
    for (uint32_t bits : {1u, 31u, 40u, 57u})
        cases.push_back(
            prepare(sort, rec, 10007, KeyWidth::Bits64, bits, Distribution::Random, false, seed++));
    rec.submitAndWait();
    for (const auto& c : cases) check(*c);
}

TEST_F(PrimsSortTest, SixtyFourBitKeys) {
    RadixSort sort(ctx());
    uint32_t tile = sort.chunkSize();
    std::vector<std::unique_ptr<SortCase>> cases;
    CommandRecorder rec(ctx());
    uint32_t seed = 80;
    for (uint32_t n : {0u, 1u, 2u, 257u, tile - 1, tile + 1, 3 * tile + 3})
        cases.push_back(
            prepare(sort, rec, n, KeyWidth::Bits64, 64, Distribution::Random, n % 2 == 1, seed++));
    for (Distribution d : {Distribution::AllEqual, Distribution::Sorted, Distribution::Reversed,
                           Distribution::HighBitsOnly, Distribution::FewDistinct})
        cases.push_back(prepare(sort, rec, 2 * tile + 5, KeyWidth::Bits64, 63, d, false, seed++));
    // Keys equal in their low 32 bits: only the upper passes order them.
    auto c = prepare(sort, rec, 5000, KeyWidth::Bits64, 64, Distribution::Random, false, seed++);
    rec.submitAndWait();
    for (const auto& sc : cases) check(*sc);

    std::mt19937 rng(7);
    for (auto& k : c->keys) k = (uint64_t(rng() % 1000) << 32) | 0xCAFEF00Du;
    std::vector<uint32_t> words(2 * size_t(c->n));
    for (uint32_t i = 0; i < c->n; ++i) {
        words[2 * i] = uint32_t(c->keys[i]);
        words[2 * i + 1] = uint32_t(c->keys[i] >> 32);
    }
    std::vector<uint32_t> values(c->n);
    std::iota(values.begin(), values.end(), 0u);
    c->keysBuffer.upload(words);
    c->valuesBuffer.upload(values);
    RadixSortBuffers buffers{c->keysBuffer, c->valuesBuffer, c->keysAlt, c->valuesAlt};
    sort.record(rec, buffers, KeyWidth::Bits64, 64, ElementCount::fromHost(c->n), c->scratch);
    rec.submitAndWait();
    check(*c);
}

// Keys-only sorts (no value spans): 64-bit keys whose high word is a payload that only rides along, as the
// LBVH build's 30-bit Morton codes carry their triangle ids. Equal key bits keep their input order.
TEST_F(PrimsSortTest, KeysOnlyCarryTheBitsAbove) {
    for (uint32_t sortShape = 0; sortShape < 2; ++sortShape) {
        RadixSort sort(ctx(), sortShape == 0 ? RadixSortOptions{} : RadixSortOptions{RadixRanking::Ballots, 2048, 8});
        for (uint32_t keyBits : {30u, 12u}) {
            for (uint32_t n : {1u, 1000u, 3 * sort.chunkSize() + 7, 100003u}) {
                SCOPED_TRACE("shape " + std::to_string(sortShape) + ", " + std::to_string(keyBits) + " bits, n " +
                             std::to_string(n));
                std::mt19937_64 rng(n + keyBits);
                std::vector<uint64_t> keys(n);
                for (uint32_t i = 0; i < n; ++i) keys[i] = (rng() & ((1ull << keyBits) - 1)) | (uint64_t(i) << 32);
                Buffer in(ctx(), uint64_t(n) * 8, MemoryUsage::DeviceLocal, "test/keys-only");
                Buffer alt(ctx(), uint64_t(n) * 8, MemoryUsage::DeviceLocal, "test/keys-only-alt");
                Buffer scratch(ctx(), sort.scratchBytes(n), MemoryUsage::DeviceLocal, "test/keys-only-scratch");
                in.upload(keys);
                CommandRecorder rec(ctx());
                RadixSortResult result =
                    sort.record(rec, RadixSortBuffers{in, DeviceSpan(), alt, DeviceSpan()}, KeyWidth::Bits64,
                                keyBits, ElementCount::fromHost(n), scratch);
                rec.submitAndWait();
                std::vector<uint64_t> got = (result.inAlternate ? alt : in).download<uint64_t>(n);
                std::vector<uint64_t> expected = keys;
                std::stable_sort(expected.begin(), expected.end(),
                                 [](uint64_t x, uint64_t y) { return uint32_t(x) < uint32_t(y); });
                ASSERT_EQ(got, expected);
            }
        }
    }
    // One value span without the other is a mistake, not a keys-only sort.
    RadixSort sort(ctx());
    Buffer keys(ctx(), 64 * 8, MemoryUsage::DeviceLocal, "test/keys-only-bad");
    Buffer scratch(ctx(), sort.scratchBytes(64), MemoryUsage::DeviceLocal, "test/keys-only-bad-scratch");
    CommandRecorder rec(ctx());
    EXPECT_THROW(sort.record(rec, RadixSortBuffers{keys, keys, keys, DeviceSpan()}, KeyWidth::Bits64, 30,
                             ElementCount::fromHost(64), scratch),
                 std::logic_error);
}

// Digits other than 8 bits: 10 (the LBVH build's 30-bit codes on CPU devices: 3 passes, the result in the
// alternates), 11 (the widest), and the narrowest the subgroup allows. 64-bit keys with 10- or 11-bit digits
// have digits that straddle the two words (bits 30-39, 33-43); device counts; both rankings and the GPU
// shape; keys-only 64-bit sorts that carry a payload above keyBits.
TEST_F(PrimsSortTest, DigitWidths) {
    uint32_t sg = ctx().subgroupSize();
    uint32_t narrowest = 0;
    while ((1u << narrowest) < sg) ++narrowest;
    // (digit width, shape): 0 = the device's, 1 = the GPU shape with ballots. Each RadixSort compiles its
    // own seven pipelines, so three of them keep the test short.
    const std::pair<uint32_t, uint32_t> configs[] = {{10u, 0u}, {11u, 1u}, {narrowest, 0u}};
    for (auto [digitBits, shape] : configs) {
        {
            RadixSortOptions options;
            if (shape == 1) options = RadixSortOptions{RadixRanking::Ballots, 2048 / sg * sg, 2};
            options.digitBits = digitBits;
            RadixSort sort(ctx(), options);
            ASSERT_EQ(sort.digitBits(), digitBits);
            SCOPED_TRACE(std::to_string(digitBits) + "-bit digits, shape " + std::to_string(shape));
            std::vector<std::unique_ptr<SortCase>> cases;
            CommandRecorder rec(ctx());
            uint32_t seed = 300 + digitBits * 10 + shape;
            uint32_t tile = sort.chunkSize();
            for (uint32_t n : {0u, 1u, 257u, tile + 1, 3 * tile + 5})
                cases.push_back(
                    prepare(sort, rec, n, KeyWidth::Bits32, 32, Distribution::Random, n % 2 == 1, seed++));
            for (uint32_t bits : {30u, 7u, 20u})
                cases.push_back(prepare(sort, rec, 20011, KeyWidth::Bits32, bits, Distribution::FewDistinct,
                                        false, seed++));
            for (uint32_t bits : {64u, 40u, 63u})
                cases.push_back(prepare(sort, rec, 2 * tile + 3, KeyWidth::Bits64, bits, Distribution::Random,
                                        bits == 40u, seed++));
            cases.push_back(
                prepare(sort, rec, 5003, KeyWidth::Bits64, 64, Distribution::HighBitsOnly, false, seed++));
            rec.submitAndWait();
            for (const auto& c : cases) check(*c);

            // Keys only: 30 code bits below a 32-bit payload that must ride along unsorted.
            const uint32_t n = 30011;
            std::mt19937_64 rng(digitBits + shape);
            std::vector<uint64_t> keys(n);
            for (uint32_t i = 0; i < n; ++i) keys[i] = (rng() & ((1ull << 30) - 1)) | (uint64_t(i) << 32);
            Buffer in(ctx(), uint64_t(n) * 8, MemoryUsage::DeviceLocal, "test/digits-keys");
            Buffer alt(ctx(), uint64_t(n) * 8, MemoryUsage::DeviceLocal, "test/digits-keys-alt");
            Buffer scratch(ctx(), sort.scratchBytes(n), MemoryUsage::DeviceLocal, "test/digits-scratch");
            in.upload(keys);
            RadixSortResult result = sort.record(rec, RadixSortBuffers{in, DeviceSpan(), alt, DeviceSpan()},
                                                 KeyWidth::Bits64, 30, ElementCount::fromHost(n), scratch);
            rec.submitAndWait();
            EXPECT_EQ(result.inAlternate, sort.resultInAlternate(30));
            std::vector<uint64_t> expected = keys;
            std::stable_sort(expected.begin(), expected.end(),
                             [](uint64_t x, uint64_t y) { return uint32_t(x) < uint32_t(y); });
            EXPECT_EQ((result.inAlternate ? alt : in).download<uint64_t>(n), expected);
        }
    }
    EXPECT_THROW(RadixSort(ctx(), RadixSortOptions{.digitBits = 12}), std::logic_error);
    if (sg > 1) {
        EXPECT_THROW(RadixSort(ctx(), RadixSortOptions{.digitBits = narrowest - 1}), std::logic_error);
    }
}

// A GPU count well below the maximum the scratch was sized for, and one above it (clamped to the maximum).
TEST_F(PrimsSortTest, DeviceCountBelowMax) {
    RadixSort sort(ctx());
    std::vector<std::unique_ptr<SortCase>> cases;
    CommandRecorder rec(ctx());
    cases.push_back(prepare(sort, rec, 777, KeyWidth::Bits32, 32, Distribution::Random, true, 3, 200000));
    cases.push_back(prepare(sort, rec, 54321, KeyWidth::Bits64, 48, Distribution::Random, true, 4, 100000));
    rec.submitAndWait();
    for (const auto& c : cases) check(*c);

    auto clamped = prepare(sort, rec, 3000, KeyWidth::Bits32, 32, Distribution::Random, true, 5);
    clamped->count.upload(std::vector<uint32_t>{3000 + 5000});
    rec.submitAndWait();
    check(*clamped);
}

// The device picks one shape and one ranking (on lavapipe: 8192-key chunks, one per workgroup, shuffles).
// These run the others on whatever device runs the tests: the GPU shape (2048-key chunks, 8 per
// workgroup) with ballots and with shuffles, and a tiny odd shape that makes many chunks and workgroups.
TEST_F(PrimsSortTest, EveryRankingAndShape) {
    uint32_t sg = ctx().subgroupSize();
    struct Config {
        const char* name;
        RadixSortOptions options;
    };
    const Config configs[] = {
        {"gpu shape, ballots", {RadixRanking::Ballots, 2048, 8}},
        {"gpu shape, shuffles", {RadixRanking::Shuffles, 2048, 8}},
        {"default shape, ballots", {RadixRanking::Ballots, 0, 0}},
        {"3-row chunks, 3 per workgroup, shuffles", {RadixRanking::Shuffles, 3 * sg, 3}},
    };
    for (const Config& config : configs) {
        SCOPED_TRACE(config.name);
        RadixSort sort(ctx(), config.options);
        uint32_t chunk = sort.chunkSize();
        std::vector<std::unique_ptr<SortCase>> cases;
        CommandRecorder rec(ctx());
        uint32_t seed = 900;
        for (uint32_t n : {0u, 1u, sg - 1, sg + 1, chunk - 1, chunk, chunk + 1, 17 * chunk + 5, 30011u}) {
            cases.push_back(
                prepare(sort, rec, n, KeyWidth::Bits32, 32, Distribution::Random, n % 2 == 1, seed++));
            cases.push_back(
                prepare(sort, rec, n, KeyWidth::Bits64, 40, Distribution::FewDistinct, false, seed++));
        }
        cases.push_back(
            prepare(sort, rec, 5 * chunk + 3, KeyWidth::Bits32, 32, Distribution::AllEqual, false, seed++));
        cases.push_back(
            prepare(sort, rec, 5 * chunk + 3, KeyWidth::Bits32, 24, Distribution::Reversed, true, seed++));
        rec.submitAndWait();
        for (const auto& c : cases) check(*c);
    }
}

// On CPU devices a large host-counted sort takes larger chunks (RadixSort::chunkSizeFor): sizes that pick
// different chunks, one that is an exact multiple of its chunk, and the fixed and device-count cases.
TEST_F(PrimsSortTest, LargeSortsTakeLargerChunks) {
    RadixSort sort(ctx());
    const uint32_t smallest = sort.chunkSize();
    const uint32_t largest = RadixSort::kMaxChunkRows * ctx().subgroupSize();
    std::vector<std::unique_ptr<SortCase>> cases;
    CommandRecorder rec(ctx());
    uint32_t seed = 1200;
    std::vector<uint32_t> chunks;
    for (uint32_t n : {300007u, (1u << 20) + 5}) {
        uint32_t chunk = sort.chunkSizeFor(ElementCount::fromHost(n));
        EXPECT_EQ(chunk % smallest, 0u) << n;
        EXPECT_GE(chunk, smallest) << n;
        EXPECT_LE(chunk, std::max(smallest, largest)) << n;
        if (ctx().info().type == "CPU") {
            EXPECT_GT(chunk, smallest) << n;
        }
        chunks.push_back(chunk);
        uint32_t multiple = n / chunk * chunk;
        for (uint32_t m : {n, multiple}) {
            cases.push_back(prepare(sort, rec, m, KeyWidth::Bits64, 40, Distribution::Random, true, seed++));
            cases.push_back(
                prepare(sort, rec, m, KeyWidth::Bits32, 32, Distribution::FewDistinct, false, seed++));
        }
    }
    if (ctx().info().type == "CPU") {
        EXPECT_GT(chunks[1], chunks[0]);
    }
    EXPECT_EQ(sort.chunkSizeFor(ElementCount::fromDevice(0x1000, 1u << 20)), smallest);
    RadixSort fixed(ctx(), {RadixRanking::Auto, 2 * smallest, 0});
    EXPECT_EQ(fixed.chunkSizeFor(ElementCount::fromHost(1u << 22)), 2 * smallest);
    rec.submitAndWait();
    for (const auto& c : cases) check(*c);
}

TEST_F(PrimsSortTest, RejectsBadOptionsAndSpans) {
    uint32_t sg = ctx().subgroupSize();
    EXPECT_THROW(RadixSort(ctx(), {RadixRanking::Auto, sg + 1, 0}), std::logic_error);
    EXPECT_THROW(RadixSort(ctx(), {RadixRanking::Auto, 0, 9}), std::logic_error);
    RadixSort sort(ctx());
    Buffer small(ctx(), 64, MemoryUsage::DeviceLocal, "test/sort-small");
    Buffer scratch(ctx(), sort.scratchBytes(1000), MemoryUsage::DeviceLocal, "test/sort-scratch");
    CommandRecorder rec(ctx());
    RadixSortBuffers buffers{small, small, small, small};
    EXPECT_THROW(sort.record(rec, buffers, KeyWidth::Bits32, 32, ElementCount::fromHost(1000), scratch),
                 std::logic_error);
    EXPECT_THROW(sort.record(rec, buffers, KeyWidth::Bits32, 33, ElementCount::fromHost(4), scratch),
                 std::logic_error);
    // A first histogram recorded by the caller: only for a host count and a full first digit.
    Buffer keys(ctx(), 4000, MemoryUsage::DeviceLocal, "test/sort-keys");
    RadixSortBuffers keysOnly{keys, {}, keys, {}};
    EXPECT_THROW(sort.record(rec, keysOnly, KeyWidth::Bits32, sort.digitBits() - 1,
                             ElementCount::fromHost(1000), scratch, /* firstHistogramRecorded = */ true),
                 std::logic_error);
    EXPECT_THROW(
        sort.record(rec, keysOnly, KeyWidth::Bits32, 32, ElementCount::fromDevice(keys.address(), 1000),
                    scratch, /* firstHistogramRecorded = */ true),
        std::logic_error);
}

TEST_F(PrimsSortTest, Large32BitSort) {
    RadixSort sort(ctx());
    CommandRecorder rec(ctx());
    auto c = prepare(sort, rec, (1u << 24) + 3, KeyWidth::Bits32, 32, Distribution::Random, false, 11);
    rec.submitAndWait();
    check(*c);
}

}  // namespace
}  // namespace rt
