// The ray-sorting options of rendertool (app/cli_options.cpp): their defaults are the sorter's own, and a
// bad value is one line naming the option, before any GPU work.
#include <gtest/gtest.h>

#include <string>

#include "app/cli_options.h"
#include "engine/raysort/ray_sorter.h"
#include "tests/support/run_command.h"

namespace rt {
namespace {

TEST(RaySortCli, DefaultsAreTheSortersOwn) {
    const RaySortSettings fromCli = raySortSettings(CliOptions{});
    const RaySortSettings defaults;
    EXPECT_EQ(fromCli.mode, defaults.mode);
    EXPECT_EQ(fromCli.extensionQueue, defaults.extensionQueue);
    EXPECT_EQ(fromCli.shadowQueue, defaults.shadowQueue);
    EXPECT_EQ(fromCli.fromBounce, defaults.fromBounce);
    EXPECT_EQ(fromCli.originBits, defaults.originBits);
    EXPECT_EQ(fromCli.dirBits, defaults.dirBits);
    EXPECT_EQ(fromCli.packetSize, defaults.packetSize);
    EXPECT_EQ(fromCli.orderUse, defaults.orderUse);
}

TEST(RaySortCli, OptionsReachTheSettings) {
    CliOptions o;
    o.sortMode = "auto";
    o.sortQueues = {"shadow"};
    o.sortFromBounce = 3;
    o.sortOriginBits = 7;
    o.sortDirBits = 2;
    o.packetSize = 32;
    const RaySortSettings s = raySortSettings(o);
    EXPECT_EQ(s.mode, RaySortMode::Auto);
    EXPECT_FALSE(s.extensionQueue);
    EXPECT_TRUE(s.shadowQueue);
    EXPECT_EQ(s.fromBounce, 3u);
    EXPECT_EQ(s.originBits, 7u);
    EXPECT_EQ(s.dirBits, 2u);
    EXPECT_EQ(s.packetSize, 32u);
    for (const char* mode : {"off", "gl", "direct", "morton", "auto"})
        EXPECT_STREQ(raySortModeName(parseRaySortMode(mode)), mode);
    EXPECT_THROW(parseRaySortMode("fast"), std::invalid_argument);
}

TEST(RaySortCli, BadValuesAreOneLineNamingTheOption) {
    struct Case {
        const char* args;
        const char* named;
    };
    for (Case c : {Case{"--sort fast", "--sort"}, Case{"--sort gl --sort-queues primary", "--sort-queues"},
                   Case{"--sort gl --sort-origin-bits 11", "--sort-origin-bits"},
                   Case{"--sort gl --sort-dir-bits 9", "--sort-dir-bits"},
                   Case{"--sort gl --packet-size 65", "--packet-size"},
                   Case{"--sort gl --sort-from-bounce 65", "--sort-from-bounce"},
                   Case{"--sort gl --renderer preview", "--sort"}}) {
        auto r = test::runRendertool(std::string(c.args) + " -q -o /tmp/rt-sort-cli.exr");
        EXPECT_EQ(r.exitCode, 2) << c.args << ": " << r.output;
        EXPECT_NE(r.output.find(c.named), std::string::npos) << c.args << ": " << r.output;
        EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << c.args << ": one line: " << r.output;
    }
}

}  // namespace
}  // namespace rt
