// `--sort auto`'s policy (engine/raysort/auto_sort_policy.h): the lower bound of a sort's time from earlier
// sorts, when a sorted trial could pay, and the decision after one.
#include <gtest/gtest.h>

#include <vector>

#include "engine/raysort/auto_sort_policy.h"

namespace rt {
namespace {

TEST(AutoSortPolicy, TheLowerBoundScalesDownButNeverUpAndTakesTheLargestMeasurement) {
    EXPECT_EQ(sortCostLowerBound({}, 1000), 0.0);
    const std::vector<MeasuredSortCost> one = {{1000, 10}};
    EXPECT_DOUBLE_EQ(sortCostLowerBound(one, 500), 5.0);    // a fixed part may make it more, never less
    EXPECT_DOUBLE_EQ(sortCostLowerBound(one, 4000), 10.0);  // a fixed part may be all of it
    // A small queue's sort that cost nearly as much as a large one's reveals the fixed cost.
    const std::vector<MeasuredSortCost> two = {{100000, 40}, {1000, 12}};
    EXPECT_DOUBLE_EQ(sortCostLowerBound(two, 2000), 12.0);
    EXPECT_DOUBLE_EQ(sortCostLowerBound(two, 50000), 20.0);
}

TEST(AutoSortPolicy, ATrialIsMadeOnlyWhereTheLargestGainCouldCoverTheSort) {
    const std::vector<MeasuredSortCost> measured = {{40000, 16}, {750, 6}};
    // 40K rays at 1.2 us each unsorted: 48 ms, of which 35 % is 16.8 ms, above the bound 16 ms.
    EXPECT_TRUE(sortTrialCouldPay(measured, 40000, 1.2e-3));
    // 750 rays tracing in 2 ms cannot repay a sort that costs at least 6 ms.
    EXPECT_FALSE(sortTrialCouldPay(measured, 750, 2.0 / 750));
    EXPECT_FALSE(sortTrialCouldPay(measured, 40000, 1.2e-3, 0.3));  // 14.4 ms < 16 ms
    // Nothing measured yet: any queue could pay; nothing timed, or an empty queue, cannot.
    EXPECT_TRUE(sortTrialCouldPay({}, 10, 1e-3));
    EXPECT_FALSE(sortTrialCouldPay(measured, 40000, 0.0));
    EXPECT_FALSE(sortTrialCouldPay(measured, 0, 1e-3));
}

TEST(AutoSortPolicy, TrialsOnlyInRendersLongEnoughToAmortizeThem) {
    EXPECT_FALSE(autoSortTrialsAmortize(1));
    EXPECT_FALSE(autoSortTrialsAmortize(kAutoSortMinBatches - 1));
    EXPECT_TRUE(autoSortTrialsAmortize(kAutoSortMinBatches));
}

TEST(AutoSortPolicy, TheDecisionComparesTimePerRay) {
    // Sort 10 ms + sorted trace 80 ms for 100K rays (0.9 us/ray) against 1.0 us/ray unsorted: sort.
    EXPECT_TRUE(sortPaid(10, 80, 100000, 50, 50000));
    // The same against 0.85 us/ray unsorted: keep.
    EXPECT_FALSE(sortPaid(10, 80, 100000, 42.5, 50000));
    EXPECT_FALSE(sortPaid(10, 80, 0, 50, 50000));
    EXPECT_FALSE(sortPaid(10, 80, 100000, 50, 0));
}

}  // namespace
}  // namespace rt
