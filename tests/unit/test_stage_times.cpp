#include <gtest/gtest.h>

#include "engine/stats/report_json.h"
#include "engine/stats/stage_times.h"

namespace rt {
namespace {

TEST(StageTimes, AggregatesCountTotalMinMaxInFirstSeenOrder) {
    StageTimes t;
    t.add("bvh", 10, "gpu", 0);
    t.add("bvh/morton", 2, "gpu", 1);
    t.add("bvh", 30, "gpu", 0);
    t.add("pt", 60, "gpu", 0);
    t.add("setup/pipelines", 5, "host", 0);
    ASSERT_EQ(t.stages().size(), 4u);
    EXPECT_EQ(t.stages()[0].name, "bvh");
    EXPECT_EQ(t.stages()[1].name, "bvh/morton");
    const StageStat* bvh = t.find("bvh");
    ASSERT_NE(bvh, nullptr);
    EXPECT_EQ(bvh->count, 2u);
    EXPECT_DOUBLE_EQ(bvh->totalMs, 40);
    EXPECT_DOUBLE_EQ(bvh->minMs, 10);
    EXPECT_DOUBLE_EQ(bvh->maxMs, 30);
    EXPECT_DOUBLE_EQ(bvh->meanMs(), 20);
    EXPECT_DOUBLE_EQ(t.topLevelTotalMs("gpu"), 100);
    EXPECT_DOUBLE_EQ(t.topLevelTotalMs("host"), 5);
}

TEST(StageTimes, TableAndJsonCarryEveryStageAndShare) {
    StageTimes t;
    t.add("a", 25);
    t.add("b", 75);
    std::string table = formatStageTable(t, 123.0);
    EXPECT_NE(table.find("25.0%"), std::string::npos) << table;
    EXPECT_NE(table.find("75.0%"), std::string::npos) << table;
    EXPECT_NE(table.find("wall clock"), std::string::npos);
    auto json = stageTimesToJson(t);
    ASSERT_EQ(json.size(), 2u);
    EXPECT_EQ(json[1]["name"], "b");
    EXPECT_DOUBLE_EQ(json[1]["share"].get<double>(), 0.75);
}

TEST(StageTimes, MergeAddsCounts) {
    StageTimes a, b;
    a.add("x", 1);
    b.add("x", 3);
    b.add("y", 2);
    a.merge(b);
    EXPECT_EQ(a.find("x")->count, 2u);
    EXPECT_DOUBLE_EQ(a.find("x")->maxMs, 3);
    EXPECT_NE(a.find("y"), nullptr);
}

}  // namespace
}  // namespace rt
