// PrefixScan, SegmentedScan, RunHeads and StreamCompaction against CPU references (std::exclusive_scan,
// std::inclusive_scan, hand-written loops) with fixed seeds, at the edge sizes of the subgroup, the
// workgroup, the tile and the scan levels, with host and GPU counts, under the validation layer.
// Many sizes share one submit: the validation layer makes each submit slow on lavapipe.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "engine/prims/prefix_scan.h"
#include "engine/prims/run_heads.h"
#include "engine/prims/segmented_scan.h"
#include "engine/prims/stream_compaction.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

constexpr uint32_t kSentinel = 0xDEADBEEFu;

template <class T>
Buffer makeBuffer(Context& ctx, const std::vector<T>& values, const std::string& name,
                  size_t extraElements = 0) {
    std::vector<T> padded = values;
    padded.resize(values.size() + extraElements, static_cast<T>(kSentinel));
    Buffer buffer(ctx, std::max<size_t>(padded.size(), 1) * sizeof(T), MemoryUsage::DeviceLocal, name);
    buffer.upload(padded);
    return buffer;
}

template <class T>
std::vector<T> readBack(const Buffer& buffer, size_t count) {
    return buffer.download<T>(count);
}

std::vector<uint32_t> randomWords(size_t count, uint32_t seed, uint32_t mask = ~0u) {
    std::mt19937 rng(seed);
    std::vector<uint32_t> v(count);
    for (auto& x : v) x = rng() & mask;
    return v;
}

std::vector<uint32_t> randomFlags(size_t count, uint32_t seed, double density) {
    std::mt19937 rng(seed);
    std::bernoulli_distribution coin(density);
    std::vector<uint32_t> v(count);
    // Non-zero values other than 1 must count as heads too.
    for (auto& x : v) x = coin(rng) ? 1u + (rng() % 3u) : 0u;
    return v;
}

class PrimsScanTest : public test::GpuTest {
protected:
    // Sizes around every boundary the kernels have: subgroup, workgroup, tile, a level of tiles.
    std::vector<uint32_t> edgeSizes(uint32_t tile) const {
        uint32_t subgroup = const_cast<PrimsScanTest*>(this)->ctx().subgroupSize();
        return {0,           1,        2,    subgroup - 1, subgroup,     subgroup + 1, 255,  256,
                257,         tile - 1, tile, tile + 1,     3 * tile + 5, 4095,         4097, (1u << 16) + 1,
                tile * 7 + 1};
    }
};

TEST_F(PrimsScanTest, ExclusiveAndInclusiveMatchStdAtEdgeSizes) {
    PrefixScan scan(ctx());
    uint32_t tile = scan.tileSize();
    struct Case {
        uint32_t n;
        ScanMode mode;
        bool inPlace;
        std::vector<uint32_t> input;
        uint32_t shift = 0;  // elements between the buffer start and the array
        Buffer in, out, scratch, total;
    };
    std::vector<std::unique_ptr<Case>> cases;
    CommandRecorder rec(ctx());
    uint32_t seed = 1;
    for (uint32_t n : edgeSizes(tile)) {
        for (ScanMode mode : {ScanMode::Exclusive, ScanMode::Inclusive}) {
            auto c = std::make_unique<Case>();
            c->n = n;
            c->mode = mode;
            c->inPlace = (seed % 3) == 0;
            c->input = randomWords(n, seed++);
            // Every fourth case starts its arrays 4 bytes into the buffer: the scan's uint32 path (the
            // uint64-pair kernels need 8-byte alignment).
            c->shift = seed % 4 == 0 ? 1 : 0;
            std::vector<uint32_t> stored(c->shift, kSentinel);
            stored.insert(stored.end(), c->input.begin(), c->input.end());
            c->in = makeBuffer(ctx(), stored, "test/scan-in", 3);
            c->out = c->inPlace
                         ? Buffer()
                         : makeBuffer(ctx(), std::vector<uint32_t>(n + c->shift, 0), "test/scan-out", 3);
            c->scratch = Buffer(ctx(), std::max<VkDeviceSize>(scan.scratchBytes(n), 4),
                                MemoryUsage::DeviceLocal, "test/scan-scratch");
            c->total = makeBuffer(ctx(), std::vector<uint32_t>{kSentinel}, "test/scan-total");
            const Buffer& out = c->inPlace ? c->in : c->out;
            VkDeviceSize offset = c->shift * 4ull, bytes = (n + 3) * 4ull;
            scan.record(rec, DeviceSpan(c->in, offset, bytes), DeviceSpan(out, offset, bytes),
                        ElementCount::fromHost(n), mode, c->scratch, c->total.address());
            cases.push_back(std::move(c));
        }
    }
    rec.submitAndWait();
    for (const auto& c : cases) {
        std::vector<uint32_t> expected(c->n + 3, kSentinel);
        if (c->mode == ScanMode::Exclusive)
            std::exclusive_scan(c->input.begin(), c->input.end(), expected.begin(), 0u);
        else
            std::inclusive_scan(c->input.begin(), c->input.end(), expected.begin());
        const Buffer& out = c->inPlace ? c->in : c->out;
        std::vector<uint32_t> got = readBack<uint32_t>(out, c->shift + c->n + 3);
        got.erase(got.begin(), got.begin() + c->shift);
        EXPECT_EQ(got, expected) << "n " << c->n
                                 << (c->mode == ScanMode::Exclusive ? " exclusive" : " inclusive")
                                 << (c->inPlace ? " in place" : "");
        uint32_t sum = std::accumulate(c->input.begin(), c->input.end(), 0u);
        EXPECT_EQ(readBack<uint32_t>(c->total, 1)[0], sum) << "total, n " << c->n;
    }
}

// The device picks one shape (lavapipe: 64 invocations x 16 elements). GPUs use 256 x 8, which on an 8-wide
// device also has more subgroups than lanes (the chunked subgroup-sum scan of lib/scan.glsl); 32 x 2 makes
// 64-element tiles, so 300001 elements take four levels.
TEST_F(PrimsScanTest, OtherDeviceShapes) {
    uint32_t sg = ctx().subgroupSize();
    for (PrefixScanOptions options : {PrefixScanOptions{256, 8}, PrefixScanOptions{std::max(32u, sg), 2}}) {
        PrefixScan scan(ctx(), options);
        uint32_t tile = scan.tileSize();
        for (uint32_t n : {0u, 1u, tile - 1, tile + 1, tile * tile + 7, 300001u}) {
            std::vector<uint32_t> input = randomWords(n, n + tile);
            Buffer in = makeBuffer(ctx(), input, "test/scan-in", 1);
            Buffer out = makeBuffer(ctx(), std::vector<uint32_t>(n, 0), "test/scan-out", 1);
            Buffer total = makeBuffer(ctx(), std::vector<uint32_t>{kSentinel}, "test/scan-total");
            Buffer scratch(ctx(), std::max<VkDeviceSize>(scan.scratchBytes(n), 4), MemoryUsage::DeviceLocal,
                           "test/scan-scratch");
            CommandRecorder rec(ctx());
            scan.record(rec, in, out, ElementCount::fromHost(n), ScanMode::Inclusive, scratch,
                        total.address());
            rec.submitAndWait();
            std::vector<uint32_t> expected(n + 1, kSentinel);
            std::inclusive_scan(input.begin(), input.end(), expected.begin());
            EXPECT_TRUE(readBack<uint32_t>(out, n + 1) == expected) << "tile " << tile << ", n " << n;
            EXPECT_EQ(readBack<uint32_t>(total, 1)[0], std::accumulate(input.begin(), input.end(), 0u));
        }
    }
    EXPECT_THROW(PrefixScan(ctx(), {sg + 1, 8}), std::logic_error);
    EXPECT_THROW(PrefixScan(ctx(), {0, 3}), std::logic_error);
}

// Three levels (2^26 > tile^2), in place, with the count read from the GPU.
TEST_F(PrimsScanTest, LargeInPlaceWithDeviceCount) {
    PrefixScan scan(ctx());
    const uint32_t n = (1u << 26) - 3;
    std::vector<uint32_t> input = randomWords(n, 77, 0xFF);
    Buffer data = makeBuffer(ctx(), input, "test/scan-large", 3);
    Buffer count = makeBuffer(ctx(), std::vector<uint32_t>{n, kSentinel}, "test/scan-count");
    Buffer scratch(ctx(), scan.scratchBytes(1u << 26), MemoryUsage::DeviceLocal, "test/scan-scratch");
    CommandRecorder rec(ctx());
    scan.record(rec, data, data, ElementCount::fromDevice(count.address(), 1u << 26), ScanMode::Exclusive,
                scratch, count.address() + 4);
    rec.submitAndWait();
    std::vector<uint32_t> expected(n + 3, kSentinel);
    std::exclusive_scan(input.begin(), input.end(), expected.begin(), 0u);
    std::vector<uint32_t> got = readBack<uint32_t>(data, n + 3);
    size_t firstBad = std::mismatch(got.begin(), got.end(), expected.begin()).first - got.begin();
    EXPECT_EQ(firstBad, got.size()) << "first mismatch at " << firstBad;
    EXPECT_EQ(readBack<uint32_t>(count, 2)[1], std::accumulate(input.begin(), input.end(), 0u));
}

// A GPU count below `max` scans only the prefix and leaves the rest alone; counts above `max` are clamped.
TEST_F(PrimsScanTest, DeviceCountsBelowAndAboveMax) {
    PrefixScan scan(ctx());
    const uint32_t maxCount = 3 * scan.tileSize() * scan.tileSize() / 2;  // two levels
    std::vector<uint32_t> input = randomWords(maxCount, 5);
    struct Case {
        uint32_t deviceCount;
        Buffer data, count, scratch;
    };
    std::vector<std::unique_ptr<Case>> cases;
    CommandRecorder rec(ctx());
    for (uint32_t deviceCount : {0u, 1u, 2049u, maxCount / 3, maxCount, maxCount + 1000}) {
        auto c = std::make_unique<Case>();
        c->deviceCount = deviceCount;
        c->data = makeBuffer(ctx(), input, "test/scan-data", 1);
        c->count = makeBuffer(ctx(), std::vector<uint32_t>{deviceCount, kSentinel}, "test/scan-count");
        c->scratch =
            Buffer(ctx(), scan.scratchBytes(maxCount), MemoryUsage::DeviceLocal, "test/scan-scratch");
        scan.record(rec, c->data, c->data, ElementCount::fromDevice(c->count.address(), maxCount),
                    ScanMode::Inclusive, c->scratch, c->count.address() + 4);
        cases.push_back(std::move(c));
    }
    rec.submitAndWait();
    for (const auto& c : cases) {
        uint32_t n = std::min(c->deviceCount, maxCount);
        std::vector<uint32_t> expected = input;
        expected.push_back(kSentinel);
        std::inclusive_scan(input.begin(), input.begin() + n, expected.begin());
        EXPECT_TRUE(readBack<uint32_t>(c->data, maxCount + 1) == expected)
            << "device count " << c->deviceCount;
        EXPECT_EQ(readBack<uint32_t>(c->count, 2)[1], std::accumulate(input.begin(), input.begin() + n, 0u));
    }
}

std::vector<uint32_t> segmentedReference(const std::vector<uint32_t>& values,
                                         const std::vector<uint32_t>& flags) {
    std::vector<uint32_t> out(values.size());
    uint32_t run = 0;
    for (size_t i = 0; i < values.size(); ++i) {
        run = (flags[i] != 0 ? 0 : run) + values[i];
        out[i] = run;
    }
    return out;
}

TEST_F(PrimsScanTest, SegmentedScanMatchesReference) {
    SegmentedScan segscan(ctx());
    uint32_t tile = PrefixScan(ctx()).tileSize();
    struct Case {
        uint32_t n;
        double density;
        std::vector<uint32_t> values, flags;
        Buffer valuesBuffer, flagsBuffer, out, scratch;
    };
    std::vector<std::unique_ptr<Case>> cases;
    CommandRecorder rec(ctx());
    uint32_t seed = 100;
    std::vector<uint32_t> sizes = edgeSizes(tile);
    sizes.push_back(tile * tile + 3);  // three levels
    for (uint32_t n : sizes) {
        for (double density : {0.0, 0.3, 1.0, 0.0005}) {
            if (n > 100000 && density != 0.0005) continue;
            auto c = std::make_unique<Case>();
            c->n = n;
            c->density = density;
            c->values = randomWords(n, seed++, 0xFFFF);
            c->flags = randomFlags(n, seed++, density);
            c->valuesBuffer = makeBuffer(ctx(), c->values, "test/segscan-values", 2);
            c->flagsBuffer = makeBuffer(ctx(), c->flags, "test/segscan-flags");
            c->out = makeBuffer(ctx(), std::vector<uint32_t>(n, 0), "test/segscan-out", 2);
            c->scratch = Buffer(ctx(), std::max<VkDeviceSize>(segscan.scratchBytes(n), 4),
                                MemoryUsage::DeviceLocal, "test/segscan-scratch");
            bool inPlace = seed % 4 == 0;
            segscan.record(rec, c->valuesBuffer, c->flagsBuffer, inPlace ? c->valuesBuffer : c->out,
                           ElementCount::fromHost(n), c->scratch);
            if (inPlace) std::swap(c->valuesBuffer, c->out);
            cases.push_back(std::move(c));
        }
    }
    rec.submitAndWait();
    for (const auto& c : cases) {
        std::vector<uint32_t> expected = segmentedReference(c->values, c->flags);
        expected.resize(c->n + 2, kSentinel);
        EXPECT_TRUE(readBack<uint32_t>(c->out, c->n + 2) == expected)
            << "n " << c->n << " density " << c->density;
    }
}

TEST_F(PrimsScanTest, SegmentedScanWithDeviceCount) {
    SegmentedScan segscan(ctx());
    const uint32_t maxCount = 300000;
    std::vector<uint32_t> values = randomWords(maxCount, 9, 0xFF);
    std::vector<uint32_t> flags = randomFlags(maxCount, 10, 0.001);
    Buffer valuesBuffer = makeBuffer(ctx(), values, "test/segscan-values");
    Buffer flagsBuffer = makeBuffer(ctx(), flags, "test/segscan-flags");
    Buffer out = makeBuffer(ctx(), std::vector<uint32_t>(maxCount, kSentinel), "test/segscan-out");
    const uint32_t n = 123457;
    Buffer count = makeBuffer(ctx(), std::vector<uint32_t>{n}, "test/segscan-count");
    Buffer scratch(ctx(), segscan.scratchBytes(maxCount), MemoryUsage::DeviceLocal, "test/segscan-scratch");
    CommandRecorder rec(ctx());
    segscan.record(rec, valuesBuffer, flagsBuffer, out, ElementCount::fromDevice(count.address(), maxCount),
                   scratch);
    rec.submitAndWait();
    std::vector<uint32_t> expected =
        segmentedReference(std::vector<uint32_t>(values.begin(), values.begin() + n),
                           std::vector<uint32_t>(flags.begin(), flags.begin() + n));
    expected.resize(maxCount, kSentinel);
    EXPECT_TRUE(readBack<uint32_t>(out, maxCount) == expected);
}

TEST_F(PrimsScanTest, RunHeadsFor32And64BitKeys) {
    RunHeads heads(ctx());
    for (uint32_t n : {0u, 1u, 2u, 255u, 256u, 257u, 100003u}) {
        // Runs of random length; the 64-bit keys of neighbouring runs differ only above bit 32.
        std::mt19937 rng(n);
        std::vector<uint32_t> keys32(n);
        std::vector<uint64_t> keys64(n);
        uint32_t key = 0;
        for (uint32_t i = 0; i < n; ++i) {
            if (rng() % 4 == 0) key += 1 + rng() % 3;
            keys32[i] = key;
            keys64[i] = (uint64_t(key) << 32) | 0x1234u;
        }
        std::vector<uint32_t> expected(n);
        for (uint32_t i = 0; i < n; ++i) expected[i] = (i == 0 || keys32[i] != keys32[i - 1]) ? 1u : 0u;
        expected.push_back(kSentinel);
        Buffer k32 = makeBuffer(ctx(), keys32, "test/heads-keys32");
        Buffer k64 = makeBuffer(ctx(), keys64, "test/heads-keys64", 1000);
        Buffer f32 = makeBuffer(ctx(), std::vector<uint32_t>(n, 7), "test/heads-flags32", 1);
        Buffer f64 = makeBuffer(ctx(), std::vector<uint32_t>(n, 7), "test/heads-flags64", 1000);
        Buffer count = makeBuffer(ctx(), std::vector<uint32_t>{n}, "test/heads-count");
        CommandRecorder rec(ctx());
        heads.record(rec, k32, KeyWidth::Bits32, f32, ElementCount::fromHost(n));
        heads.record(rec, k64, KeyWidth::Bits64, f64, ElementCount::fromDevice(count.address(), n + 1000));
        rec.submitAndWait();
        EXPECT_EQ(readBack<uint32_t>(f32, n + 1), expected) << "32-bit keys, n " << n;
        EXPECT_EQ(readBack<uint32_t>(f64, n + 1), expected) << "64-bit keys, n " << n;
    }
}

TEST_F(PrimsScanTest, StreamCompactionKeepsFlaggedElementsInOrder) {
    StreamCompaction compaction(ctx());
    uint32_t tile = PrefixScan(ctx()).tileSize();
    struct Case {
        uint32_t n;
        CompactElement element;
        bool deviceCount;
        std::vector<uint32_t> flags;
        std::vector<uint64_t> values;
        Buffer flagsBuffer, valuesBuffer, out, count, scratch;
    };
    std::vector<std::unique_ptr<Case>> cases;
    CommandRecorder rec(ctx());
    uint32_t seed = 500;
    std::vector<uint32_t> sizes = edgeSizes(tile);
    sizes.push_back(tile * tile + 7);
    for (uint32_t n : sizes) {
        for (CompactElement element :
             {CompactElement::Index, CompactElement::Uint32, CompactElement::Uint64}) {
            auto c = std::make_unique<Case>();
            c->n = n;
            c->element = element;
            c->deviceCount = seed % 2 == 0;
            double density = seed % 3 == 0 ? 0.02 : 0.5;
            c->flags = randomFlags(n, seed++, density);
            std::mt19937_64 rng(seed++);
            c->values.resize(n);
            for (auto& v : c->values) v = rng();
            c->flagsBuffer = makeBuffer(ctx(), c->flags, "test/compact-flags");
            if (element == CompactElement::Uint64) {
                c->valuesBuffer = makeBuffer(ctx(), c->values, "test/compact-values64");
            } else {
                std::vector<uint32_t> low(c->values.begin(), c->values.end());
                c->valuesBuffer = makeBuffer(ctx(), low, "test/compact-values32");
            }
            size_t words = element == CompactElement::Uint64 ? 2 : 1;
            c->out = makeBuffer(ctx(), std::vector<uint32_t>(n * words + 2, kSentinel), "test/compact-out");
            c->count = makeBuffer(ctx(), std::vector<uint32_t>{n, kSentinel}, "test/compact-count");
            c->scratch = Buffer(ctx(), std::max<VkDeviceSize>(compaction.scratchBytes(n), 4),
                                MemoryUsage::DeviceLocal, "test/compact-scratch");
            ElementCount count =
                c->deviceCount ? ElementCount::fromDevice(c->count.address(), n) : ElementCount::fromHost(n);
            compaction.record(rec, c->flagsBuffer, c->valuesBuffer, element, c->out, count,
                              c->count.address() + 4, c->scratch);
            cases.push_back(std::move(c));
        }
    }
    rec.submitAndWait();
    for (const auto& c : cases) {
        std::vector<uint64_t> expected;
        for (uint32_t i = 0; i < c->n; ++i) {
            if (c->flags[i] == 0) continue;
            expected.push_back(c->element == CompactElement::Index    ? i
                               : c->element == CompactElement::Uint32 ? uint32_t(c->values[i])
                                                                      : c->values[i]);
        }
        uint32_t kept = readBack<uint32_t>(c->count, 2)[1];
        ASSERT_EQ(kept, expected.size()) << "n " << c->n;
        std::vector<uint64_t> got;
        if (c->element == CompactElement::Uint64) {
            got = readBack<uint64_t>(c->out, kept);
        } else {
            std::vector<uint32_t> words = readBack<uint32_t>(c->out, kept + 1);
            EXPECT_EQ(words[kept], kSentinel) << "wrote past the kept elements, n " << c->n;
            got.assign(words.begin(), words.begin() + kept);
        }
        EXPECT_TRUE(got == expected) << "n " << c->n << " element " << static_cast<int>(c->element);
    }
}

// A GPU count far below the maximum the buffers were sized for (the ray sorter's live rays): the dispatches
// are sized for the count, and what lies past it is neither read nor written.
TEST_F(PrimsScanTest, StreamCompactionWithAGpuCountBelowItsMaximum) {
    const uint32_t maxCount = 300000;
    StreamCompaction compaction(ctx());
    std::vector<uint32_t> flags = randomFlags(maxCount, 91, 0.3);
    struct Case {
        uint32_t count;
        Buffer counts, out, scratch;
    };
    std::vector<std::unique_ptr<Case>> cases;
    Buffer flagsBuffer = makeBuffer(ctx(), flags, "test/compact-flags");
    CommandRecorder rec(ctx());
    for (uint32_t count : {0u, 1u, 777u, 5000u, 123457u}) {
        auto c = std::make_unique<Case>();
        c->count = count;
        c->counts = makeBuffer(ctx(), std::vector<uint32_t>{count, kSentinel}, "test/compact-count");
        c->out = makeBuffer(ctx(), std::vector<uint32_t>(maxCount, kSentinel), "test/compact-out");
        c->scratch = Buffer(ctx(), std::max<VkDeviceSize>(compaction.scratchBytes(maxCount), 4),
                            MemoryUsage::DeviceLocal, "test/compact-scratch");
        compaction.record(rec, flagsBuffer, DeviceSpan(), CompactElement::Index, c->out,
                          ElementCount::fromDevice(c->counts.address(), maxCount), c->counts.address() + 4,
                          c->scratch);
        cases.push_back(std::move(c));
    }
    rec.submitAndWait();
    for (const auto& c : cases) {
        std::vector<uint32_t> expected;
        for (uint32_t i = 0; i < c->count; ++i)
            if (flags[i] != 0) expected.push_back(i);
        uint32_t kept = readBack<uint32_t>(c->counts, 2)[1];
        ASSERT_EQ(kept, expected.size()) << "count " << c->count;
        std::vector<uint32_t> got = readBack<uint32_t>(c->out, maxCount);
        EXPECT_TRUE(std::equal(expected.begin(), expected.end(), got.begin())) << "count " << c->count;
        EXPECT_TRUE(std::all_of(got.begin() + kept, got.end(), [](uint32_t w) { return w == kSentinel; }))
            << "wrote past the kept elements, count " << c->count;
    }
}

}  // namespace
}  // namespace rt
