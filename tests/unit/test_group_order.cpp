// engine/vk/group_order: the interleaved work-group order is a permutation, and every contiguous run of
// work-groups (what one lavapipe thread gets) samples the whole range of blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "engine/vk/group_order.h"

namespace rt {
namespace {

std::vector<uint32_t> blocks(uint32_t count) {
    uint32_t stride = interleavedGroupStride(count);
    std::vector<uint32_t> out(count);
    for (uint32_t g = 0; g < count; ++g) out[g] = static_cast<uint32_t>((uint64_t{g} * stride) % count);
    return out;
}

TEST(GroupOrder, EveryBlockIsTakenOnce) {
    for (uint32_t count : {1u, 2u, 3u, 4u, 5u, 6u, 64u, 100u, 768u, 1000u, 4096u, 65536u, 100003u}) {
        std::vector<uint32_t> b = blocks(count);
        std::sort(b.begin(), b.end());
        std::vector<uint32_t> want(count);
        std::iota(want.begin(), want.end(), 0u);
        EXPECT_EQ(b, want) << count << " work-groups";
    }
}

TEST(GroupOrder, ContiguousRunsSampleTheWholeRange) {
    // Split the work-groups into T contiguous runs (lavapipe's threads); each run's blocks must fall into
    // each tenth of the range about equally often (within the golden-ratio sequence's discrepancy), so an
    // image's busy half is shared by all threads.
    for (uint32_t count : {768u, 1000u, 4800u, 65536u}) {
        std::vector<uint32_t> b = blocks(count);
        for (uint32_t threads : {2u, 3u, 16u}) {
            for (uint32_t t = 0; t < threads; ++t) {
                uint32_t first = count * t / threads, last = count * (t + 1) / threads;
                std::vector<uint32_t> tenths(10, 0);
                for (uint32_t g = first; g < last; ++g) ++tenths[uint64_t{b[g]} * 10 / count];
                double expected = double(last - first) / 10.0;
                for (uint32_t k = 0; k < 10; ++k)
                    EXPECT_NEAR(double(tenths[k]), expected, 0.1 * expected + 3.0)
                        << count << " work-groups, " << threads << " threads, run " << t << ", tenth " << k;
            }
        }
    }
}

TEST(GroupOrder, TooManyGroupsAreRefused) {
    EXPECT_THROW(interleavedGroupStride(uint64_t{1} << 33), std::invalid_argument);
}

}  // namespace
}  // namespace rt
