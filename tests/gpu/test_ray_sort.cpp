// The ray sorter (engine/raysort/ray_sorter.h) on queues built on the host, against a CPU reference:
//  - the keys are the host's (engine/raysort/ray_sort_key.h) bit for bit, gl and morton, 32- and 64-bit;
//  - the order is a permutation that lists the queue by key and keeps rays with equal keys in queue order
//    (std::stable_sort of the host keys), and gl and direct give the same one;
//  - the compression finds one chunk per run of equal keys in queue order;
//  - packets cover every sorted position once, in order, hold one key and at most the packet size, and cut
//    a run only where a packet is full;
//  - gathering permutes the queue's rays, slots and contributions in place;
// for 0 and 1 rays, all keys equal, all distinct, a device count below the capacity, and more rays than
// one dispatch dimension holds (65535 work-groups of 64).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "engine/raysort/ray_sort_key.h"
#include "engine/raysort/ray_sorter.h"
#include "engine/trace/ray_buffer.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "shaders/shared/raysort.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

const glm::vec3 kSceneMin(-1.0f, 0.0f, 2.0f);
const glm::vec3 kSceneMax(3.0f, 2.0f, 2.5f);

// Rays in runs of random length (1..maxRun) of the same ray, so that the queue compresses; origins inside
// and around the scene box, directions anywhere (unnormalized, some axis-aligned, some on cube edges).
std::vector<gpu::Ray> makeRays(size_t n, uint32_t seed, uint32_t maxRun) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), signedUnit(-1.0f, 1.0f);
    std::uniform_int_distribution<uint32_t> run(1, maxRun), kind(0, 9);
    std::vector<gpu::Ray> rays;
    rays.reserve(n);
    while (rays.size() < n) {
        glm::vec3 t(unit(rng), unit(rng), unit(rng));
        glm::vec3 o = kSceneMin - 0.25f * (kSceneMax - kSceneMin) + t * 1.5f * (kSceneMax - kSceneMin);
        glm::vec3 d(signedUnit(rng), signedUnit(rng), signedUnit(rng));
        switch (kind(rng)) {
            case 0:
                d = glm::vec3(0.0f, -1.0f, 0.0f);
                break;  // axis-aligned
            case 1:
                d = glm::vec3(0.5f, 0.5f, -0.25f);
                break;  // a tie between x and y
            case 2:
                d = glm::vec3(-2.0f, 2.0f, 2.0f);
                break;  // a three-way tie
            case 3:
                d *= 1000.0f;
                break;  // long
            default:
                break;
        }
        if (d == glm::vec3(0.0f)) d = glm::vec3(0.0f, 0.0f, 1.0f);
        const gpu::Ray ray{glm::vec4(o, 0.0f), glm::vec4(d, 1e30f)};
        for (uint32_t r = run(rng); r > 0 && rays.size() < n; --r) rays.push_back(ray);
    }
    return rays;
}

RaySortKeyParams keyParams(const RaySortSettings& s) {
    RaySortKeyParams p;
    p.sceneMin = kSceneMin;
    p.sceneExtent = kSceneMax - kSceneMin;
    p.originBits = s.originBits;
    p.dirBits = s.dirBits;
    p.keyKind = s.mode == RaySortMode::Morton ? gpu::kRaySortKeyMorton : gpu::kRaySortKeyGl;
    return p;
}

std::vector<uint64_t> hostKeys(const std::vector<gpu::Ray>& rays, size_t count, const RaySortSettings& s) {
    std::vector<uint64_t> keys(count);
    const RaySortKeyParams p = keyParams(s);
    for (size_t i = 0; i < count; ++i) keys[i] = raySortKey(rays[i], p);
    return keys;
}

// The order the sorter must produce: queue entries by key, equal keys in queue order.
std::vector<uint32_t> stableOrder(const std::vector<uint64_t>& keys) {
    std::vector<uint32_t> order(keys.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
    return order;
}

uint32_t runsOf(const std::vector<uint64_t>& keys) {
    uint32_t runs = 0;
    for (size_t i = 0; i < keys.size(); ++i) runs += (i == 0 || keys[i] != keys[i - 1]) ? 1 : 0;
    return runs;
}

RaySortSettings settingsFor(RaySortMode mode, uint32_t originBits, uint32_t dirBits, uint32_t packetSize,
                            RayOrderUse use = RayOrderUse::Permutation) {
    RaySortSettings s;
    s.mode = mode;
    s.fromBounce = 0;
    s.originBits = originBits;
    s.dirBits = dirBits;
    s.packetSize = packetSize;
    s.orderUse = use;
    return s;
}

struct SortResult {
    std::vector<uint32_t> permutation;
    std::vector<uint64_t> keys;  // gl, morton: the GPU's keys in queue order
    std::vector<glm::uvec2> packets;
    uint32_t chunks = 0, runs = 0, packetCount = 0;
    bool reordered = false;
    std::vector<gpu::Ray> raysAfter;  // the queue's contents after the sort
    std::vector<uint32_t> slotsAfter;
    std::vector<glm::vec4> payloadAfter;
};

class RaySortTest : public test::GpuTest {
protected:
    // Sorts the first `count` of `rays` in a queue of `capacity` (>= rays.size()) entries, slot i = 1000 + i
    // and contribution i = (i, 2i, 3i, 4i), so that a gather can be followed.
    SortResult sort(const RaySortSettings& settings, const std::vector<gpu::Ray>& rays, uint32_t count,
                    uint32_t capacity, bool shadow = false) {
        RaySorter& sorter = sorterFor(settings);
        RayBuffer queueRays(ctx(), capacity, "test/queue-rays");
        if (!rays.empty()) queueRays.upload(rays);
        Buffer slots(ctx(), uint64_t{capacity} * 4, MemoryUsage::DeviceLocal, "test/slots");
        Buffer payload(ctx(), uint64_t{capacity} * 16, MemoryUsage::DeviceLocal, "test/payload");
        std::vector<uint32_t> slotValues(capacity);
        std::vector<glm::vec4> payloadValues(capacity);
        for (uint32_t i = 0; i < capacity; ++i) {
            slotValues[i] = 1000 + i;
            payloadValues[i] = glm::vec4(float(i), 2.0f * float(i), 3.0f * float(i), 4.0f * float(i));
        }
        slots.upload(slotValues);
        payload.upload(payloadValues);
        Buffer counters(ctx(), 16, MemoryUsage::DeviceLocal, "test/counters");
        const uint32_t words[4] = {0xFFFFFFFFu, count, 0xFFFFFFFFu, 0};  // the queue's length is word 1
        counters.upload(words, sizeof words);

        RayQueueView view{&queueRays,       &slots, shadow ? &payload : nullptr,
                          &counters,        1,      capacity,
                          /* bounce = */ 2, shadow, kSceneMin,
                          kSceneMax};
        view.traceWorkgroupSize = 64;
        view.stagePrefix = "test";
        view.traceStage = "test/trace";
        CommandRecorder rec(ctx());
        sorter.beginRender(4, 1);
        const TraceOrder order = sorter.record(rec, view);
        rec.submitAndWait();
        sorter.batchFinished(nullptr);

        SortResult r;
        r.reordered = order.reordered();
        const std::vector<uint32_t> countWords = sorter.state().download<uint32_t>(gpu::kRaySortCountWords);
        r.chunks = countWords[gpu::kRaySortWordChunks];
        r.runs = countWords[gpu::kRaySortWordRuns];
        r.packetCount = countWords[gpu::kRaySortWordPackets];
        if (count > 0) r.permutation = sorter.lastPermutation()->download<uint32_t>(count);
        if (settings.mode != RaySortMode::Direct && count > 0) {
            if (sorter.keyWidth() == KeyWidth::Bits64) {
                r.keys = sorter.lastKeys()->download<uint64_t>(count);
            } else {
                const std::vector<uint32_t> k = sorter.lastKeys()->download<uint32_t>(count);
                r.keys.assign(k.begin(), k.end());
            }
        }
        if (settings.packetSize > 0 && r.packetCount > 0 && r.packetCount <= capacity)
            r.packets = sorter.lastPackets()->download<glm::uvec2>(r.packetCount);
        r.raysAfter = queueRays.buffer().download<gpu::Ray>(capacity);
        r.slotsAfter = slots.download<uint32_t>(capacity);
        r.payloadAfter = payload.download<glm::vec4>(capacity);
        return r;
    }

private:
    // One sorter per settings, so that the cases of a test share its pipelines (lavapipe compiles each
    // pipeline at its first dispatch).
    RaySorter& sorterFor(const RaySortSettings& s) {
        const std::string key = std::string(raySortModeName(s.mode)) + "/" + std::to_string(s.originBits) +
                                "/" + std::to_string(s.dirBits) + "/" + std::to_string(s.packetSize) + "/" +
                                std::to_string(static_cast<int>(s.orderUse));
        std::unique_ptr<RaySorter>& sorter = sorters_[key];
        if (!sorter) sorter = std::make_unique<RaySorter>(ctx(), s);
        return *sorter;
    }
    std::map<std::string, std::unique_ptr<RaySorter>> sorters_;
};

// Checks the permutation against the stable order of `keys`, and the packets against the runs.
void expectOrder(const SortResult& r, const std::vector<uint64_t>& keys, uint32_t packetSize,
                 const char* what) {
    const std::vector<uint32_t> expected = stableOrder(keys);
    ASSERT_EQ(r.permutation.size(), expected.size()) << what;
    size_t wrong = 0;
    for (size_t i = 0; i < expected.size(); ++i) wrong += r.permutation[i] != expected[i] ? 1 : 0;
    EXPECT_EQ(wrong, 0u) << what << ": positions whose entry differs from the stable sort by key";
    std::vector<uint64_t> sortedKeys(keys.size());
    for (size_t i = 0; i < expected.size(); ++i) sortedKeys[i] = keys[expected[i]];
    const uint32_t runs = runsOf(sortedKeys);
    if (packetSize == 0) return;
    EXPECT_EQ(r.runs, runs) << what;
    uint32_t expectedPackets = 0;
    for (size_t i = 0, start = 0; i <= sortedKeys.size(); ++i) {
        if (i == sortedKeys.size() || (i > start && sortedKeys[i] != sortedKeys[start])) {
            expectedPackets += static_cast<uint32_t>((i - start + packetSize - 1) / packetSize);
            start = i;
        }
    }
    ASSERT_EQ(r.packetCount, expectedPackets) << what;
    ASSERT_EQ(r.packets.size(), expectedPackets) << what;
    uint32_t next = 0;
    for (size_t p = 0; p < r.packets.size(); ++p) {
        const glm::uvec2 packet = r.packets[p];
        ASSERT_EQ(packet.x, next) << what << ": packet " << p << " does not start where the last one ended";
        ASSERT_GE(packet.y, 1u) << what << ": packet " << p;
        ASSERT_LE(packet.y, packetSize) << what << ": packet " << p;
        for (uint32_t k = packet.x; k < packet.x + packet.y; ++k)
            ASSERT_EQ(sortedKeys[k], sortedKeys[packet.x]) << what << ": packet " << p << " mixes keys";
        const uint32_t end = packet.x + packet.y;
        const bool runEnds = end == sortedKeys.size() || sortedKeys[end] != sortedKeys[packet.x];
        EXPECT_TRUE(runEnds || packet.y == packetSize) << what << ": packet " << p << " cuts a run early";
        next = end;
    }
    EXPECT_EQ(next, keys.size()) << what << ": packets do not cover every ray";
}

TEST_F(RaySortTest, KeysMatchTheHostReference) {
    const std::vector<gpu::Ray> rays = makeRays(5000, 7, 3);
    struct Case {
        RaySortMode mode;
        uint32_t originBits, dirBits;
    };
    for (Case c : {Case{RaySortMode::Gl, 4, 2}, Case{RaySortMode::Gl, 0, 0}, Case{RaySortMode::Gl, 10, 8},
                   Case{RaySortMode::Gl, 9, 1}, Case{RaySortMode::Morton, 3, 5},
                   Case{RaySortMode::Morton, 10, 8}, Case{RaySortMode::Morton, 6, 0}}) {
        const RaySortSettings s = settingsFor(c.mode, c.originBits, c.dirBits, 0);
        const SortResult r = sort(s, rays, 5000, 5000);
        const std::vector<uint64_t> expected = hostKeys(rays, rays.size(), s);
        ASSERT_EQ(r.keys.size(), expected.size());
        size_t wrong = 0;
        for (size_t i = 0; i < expected.size(); ++i) wrong += r.keys[i] != expected[i] ? 1 : 0;
        EXPECT_EQ(wrong, 0u) << raySortModeName(c.mode) << " " << c.originBits << "/" << c.dirBits;
        for (uint64_t k : expected) ASSERT_LT(k, uint64_t{1} << raySortKeyBits(c.originBits, c.dirBits));
        expectOrder(r, expected, 0, raySortModeName(c.mode));
    }
}

TEST_F(RaySortTest, TheOrderIsTheStableSortByKeyWithPacketsOverTheRuns) {
    for (uint32_t n : {1u, 2u, 63u, 65u, 1000u, 70001u}) {
        const std::vector<gpu::Ray> rays = makeRays(n, 11 + n, 9);
        for (uint32_t packetSize : {0u, 1u, 8u, 64u}) {
            for (RaySortMode mode : {RaySortMode::Gl, RaySortMode::Direct, RaySortMode::Morton}) {
                if (mode != RaySortMode::Gl && (packetSize == 1 || packetSize == 64)) continue;
                const RaySortSettings s = settingsFor(mode, 3, 1, packetSize);
                const SortResult r = sort(s, rays, n, n);
                const std::string what = std::string(raySortModeName(mode)) + " n=" + std::to_string(n) +
                                         " packets=" + std::to_string(packetSize);
                const std::vector<uint64_t> keys = hostKeys(rays, n, s);
                expectOrder(r, keys, packetSize, what.c_str());
                if (mode != RaySortMode::Direct) {
                    EXPECT_EQ(r.chunks, runsOf(keys)) << what;
                }
                EXPECT_TRUE(r.reordered) << what << ": the trace stage gets the sorter's order";
            }
        }
    }
}

TEST_F(RaySortTest, GlAndDirectGiveTheSameOrder) {
    const std::vector<gpu::Ray> rays = makeRays(30000, 5, 40);
    for (auto [originBits, dirBits] : {std::pair{4u, 2u}, std::pair{10u, 8u}, std::pair{0u, 0u}}) {
        const SortResult gl = sort(settingsFor(RaySortMode::Gl, originBits, dirBits, 16), rays, 30000, 30000);
        const SortResult direct =
            sort(settingsFor(RaySortMode::Direct, originBits, dirBits, 16), rays, 30000, 30000);
        EXPECT_EQ(gl.permutation, direct.permutation) << originBits << "/" << dirBits;
        ASSERT_EQ(gl.packets.size(), direct.packets.size());
        for (size_t p = 0; p < gl.packets.size(); ++p) ASSERT_EQ(gl.packets[p], direct.packets[p]) << p;
        EXPECT_LT(gl.chunks, 30000u / 5) << "runs of up to 40 equal rays compress";
    }
}

TEST_F(RaySortTest, EdgeQueues) {
    // No rays at all, and a device count of 0 in a larger queue.
    for (RaySortMode mode : {RaySortMode::Gl, RaySortMode::Direct}) {
        const SortResult empty = sort(settingsFor(mode, 4, 2, 8), {}, 0, 1);
        EXPECT_EQ(empty.packetCount, 0u);
        EXPECT_EQ(empty.runs, 0u);
        const SortResult none = sort(settingsFor(mode, 4, 2, 8), makeRays(300, 3, 2), 0, 300);
        EXPECT_EQ(none.packetCount, 0u);
    }
    // All keys equal: one run, packets of the full size but the last.
    const std::vector<gpu::Ray> same(
        5000, gpu::Ray{glm::vec4(0.5f, 1.0f, 2.2f, 0.0f), glm::vec4(0.1f, -1.0f, 0.3f, 1e30f)});
    for (RaySortMode mode : {RaySortMode::Gl, RaySortMode::Direct}) {
        const SortResult r = sort(settingsFor(mode, 6, 3, 64), same, 5000, 5000);
        if (mode == RaySortMode::Gl) {
            EXPECT_EQ(r.chunks, 1u);
        }
        EXPECT_EQ(r.runs, 1u);
        expectOrder(r,
                    std::vector<uint64_t>(5000, raySortKey(same[0], keyParams(settingsFor(mode, 6, 3, 64)))),
                    64, "all equal");
    }
    // All keys distinct: every origin cell and direction cell of a small grid once, shuffled.
    RaySortSettings distinct = settingsFor(RaySortMode::Gl, 3, 1, 4);
    std::vector<gpu::Ray> cells;
    const glm::vec3 extent = kSceneMax - kSceneMin;
    for (uint32_t x = 0; x < 8; ++x)
        for (uint32_t y = 0; y < 8; ++y)
            for (uint32_t z = 0; z < 8; ++z)
                for (glm::vec3 d :
                     {glm::vec3(1, 0.5f, 0.5f), glm::vec3(-1, -0.5f, 0.5f), glm::vec3(0.5f, 1, -0.5f),
                      glm::vec3(0.5f, -1, 0.5f), glm::vec3(-0.5f, 0.5f, 1), glm::vec3(0.5f, -0.5f, -1)}) {
                    glm::vec3 o = kSceneMin + (glm::vec3(x, y, z) + 0.5f) / 8.0f * extent;
                    cells.push_back({glm::vec4(o, 0.0f), glm::vec4(d, 1e30f)});
                }
    std::shuffle(cells.begin(), cells.end(), std::mt19937(3));
    const auto n = static_cast<uint32_t>(cells.size());
    const SortResult r = sort(distinct, cells, n, n);
    const std::vector<uint64_t> keys = hostKeys(cells, n, distinct);
    std::vector<uint64_t> sortedKeys = keys;
    std::sort(sortedKeys.begin(), sortedKeys.end());
    ASSERT_EQ(runsOf(sortedKeys), n) << "the test's keys are distinct";
    EXPECT_EQ(r.chunks, n);
    expectOrder(r, keys, 4, "all distinct");
    // A device count below the capacity: entries past it are left alone.
    const std::vector<gpu::Ray> some = makeRays(4096, 9, 5);
    const SortResult part = sort(settingsFor(RaySortMode::Gl, 4, 2, 16), some, 1000, 4096);
    expectOrder(part, hostKeys(some, 1000, settingsFor(RaySortMode::Gl, 4, 2, 16)), 16, "1000 of 4096");
}

TEST_F(RaySortTest, GatheringPermutesTheQueueInPlace) {
    const std::vector<gpu::Ray> rays = makeRays(3000, 21, 6);
    for (bool shadow : {false, true}) {
        for (uint32_t packetSize : {0u, 32u}) {
            const RaySortSettings s = settingsFor(RaySortMode::Gl, 4, 2, packetSize, RayOrderUse::Gather);
            const SortResult r = sort(s, rays, 2500, 3000, shadow);
            const std::vector<uint32_t> order = stableOrder(hostKeys(rays, 2500, s));
            ASSERT_EQ(r.permutation, order);
            EXPECT_EQ(r.reordered, packetSize > 0)
                << "gathered without packets, the queue is traced as it is";
            for (uint32_t i = 0; i < 3000; ++i) {
                const uint32_t e = i < 2500 ? order[i] : i;
                ASSERT_EQ(std::memcmp(&r.raysAfter[i], &rays[e], sizeof(gpu::Ray)), 0) << i;
                ASSERT_EQ(r.slotsAfter[i], 1000 + e) << i;
                const glm::vec4 payload(float(e), 2.0f * float(e), 3.0f * float(e), 4.0f * float(e));
                ASSERT_EQ(
                    r.payloadAfter[i],
                    shadow ? payload : glm::vec4(float(i), 2.0f * float(i), 3.0f * float(i), 4.0f * float(i)))
                    << i;
            }
        }
    }
}

// Past 65535 work-groups of 64 the dispatches fold into x * y (linearGroupIndex) and the per-invocation
// work stays bounded (lavapipe ends an 8-lane group's loops after 65535 iterations in all).
TEST_F(RaySortTest, MoreRaysThanOneDispatchDimension) {
    const uint32_t n = 65535u * 64u + 4097u;
    const std::vector<gpu::Ray> rays = makeRays(n, 99, 300);
    for (RaySortMode mode : {RaySortMode::Gl}) {
        const RaySortSettings s = settingsFor(mode, 5, 2, 64);
        const SortResult r = sort(s, rays, n, n);
        expectOrder(r, hostKeys(rays, n, s), 64, "4.2M rays");
    }
}

}  // namespace
}  // namespace rt
