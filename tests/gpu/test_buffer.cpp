// Buffer round trips through every memory kind, including sizes past maxStorageBufferRange.
#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "tests/support/gpu_test_env.h"

namespace rt {
namespace {

class BufferTest : public test::GpuTest {};

std::vector<uint32_t> pattern(size_t count, uint32_t seed) {
    std::vector<uint32_t> v(count);
    std::mt19937 rng(seed);
    for (auto& x : v) x = rng();
    return v;
}

TEST_F(BufferTest, RoundTripsSmallAndOddSizesInEveryMemoryKind) {
    for (MemoryUsage usage : {MemoryUsage::DeviceLocal, MemoryUsage::Upload, MemoryUsage::Readback}) {
        for (size_t count : {0u, 1u, 3u, 63u, 64u, 65u, 1000003u}) {
            Buffer buffer(ctx(), count * 4, usage, "test/roundtrip");
            EXPECT_EQ(buffer.sizeBytes(), count * 4);
            EXPECT_NE(buffer.address(), 0u);
            auto values = pattern(count, static_cast<uint32_t>(count));
            buffer.upload(values);
            EXPECT_EQ(buffer.download<uint32_t>(count), values) << "count " << count;
        }
    }
}

TEST_F(BufferTest, OddByteSizesAndOffsets) {
    Buffer buffer(ctx(), 13, MemoryUsage::DeviceLocal, "test/odd-bytes");
    std::vector<uint8_t> bytes = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13};
    buffer.upload(bytes.data(), bytes.size());
    std::vector<uint8_t> tail(5);
    buffer.download(tail.data(), 5, 8);
    EXPECT_EQ(tail, std::vector<uint8_t>({9, 10, 11, 12, 13}));
    EXPECT_THROW(buffer.download(tail.data(), 5, 9), std::out_of_range);
}

TEST_F(BufferTest, GpuCopyBetweenBuffers) {
    auto values = pattern(4099, 7);
    Buffer src(ctx(), values.size() * 4, MemoryUsage::DeviceLocal, "test/src");
    Buffer dst(ctx(), values.size() * 4, MemoryUsage::Readback, "test/dst");
    src.upload(values);
    CommandRecorder rec(ctx());
    rec.copy(src, dst, values.size() * 4);
    rec.submitAndWait();
    EXPECT_EQ(dst.download<uint32_t>(values.size()), values);
}

TEST_F(BufferTest, MoveTransfersOwnership) {
    Buffer a(ctx(), 64, MemoryUsage::Upload, "test/move");
    VkBuffer handle = a.handle();
    Buffer b = std::move(a);
    EXPECT_EQ(b.handle(), handle);
    EXPECT_FALSE(a.valid());
    Buffer c;
    c = std::move(b);
    EXPECT_EQ(c.handle(), handle);
}

TEST_F(BufferTest, RoundTripLargerThanMaxStorageBufferRange) {
    uint64_t range = ctx().info().maxStorageBufferRange;
    uint64_t bytes = std::min<uint64_t>(range, 1ull << 31) + (64ull << 20) + 12;  // past the range, odd tail
    size_t count = bytes / 4;
    std::vector<uint32_t> values(count);
    std::iota(values.begin(), values.end(), 0x1234u);
    Buffer buffer(ctx(), count * 4, MemoryUsage::DeviceLocal, "test/huge");
    buffer.upload(values);
    auto back = buffer.download<uint32_t>(count);
    ASSERT_EQ(back.size(), values.size());
    EXPECT_TRUE(back == values);
}

TEST_F(BufferTest, RefusesAllocationsPastTheDeviceLimit) {
    uint64_t limit = ctx().info().maxMemoryAllocationSize;
    ASSERT_GT(limit, 0u);
    try {
        Buffer tooBig(ctx(), limit + 1, MemoryUsage::DeviceLocal, "test/too-big");
        FAIL() << "expected an error";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("test/too-big"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace rt
