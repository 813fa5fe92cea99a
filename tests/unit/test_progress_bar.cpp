// The progress line's formatting (a pure function of the counts and the time) and the bar's redraw policy:
// a few redraws per second at most, the last sample always shown, nothing at all when disabled, and the
// line erased at the end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "app/progress_bar.h"

namespace rt {
namespace {

TEST(ProgressBar, DurationsAndCounts) {
    EXPECT_EQ(formatDuration(0.0), "0:00");
    EXPECT_EQ(formatDuration(7.9), "0:07");
    EXPECT_EQ(formatDuration(754.0), "12:34");
    EXPECT_EQ(formatDuration(3723.0), "1:02:03");
    EXPECT_EQ(formatDuration(-1.0), "--:--");
    EXPECT_EQ(formatDuration(1.0 / 0.0), "--:--");
    EXPECT_EQ(formatCount(0), "0");
    EXPECT_EQ(formatCount(99999), "99999");
    EXPECT_EQ(formatCount(100000), "100k");
    EXPECT_EQ(formatCount(196608), "197k");
    EXPECT_EQ(formatCount(999999), "1.00M");  // not "1000k"
    EXPECT_EQ(formatCount(12345678), "12.3M");
    EXPECT_EQ(formatCount(4294967296ull), "4.29G");
}

TEST(ProgressBar, LineShowsBarPercentCountsRateAndTimes) {
    // Half done after 7 s, 86.1 M rays: 12.3 Mrays/s and 7 s left.
    ProgressState half{32, 64, 86100000, 7.0};
    EXPECT_EQ(formatProgressLine(half, "spp", 100),
              "[###############...............]   50%  32/64 spp  12.3 Mrays/s  0:07 elapsed  0:07 left");
    // Nothing done yet: no rate for zero time and no estimate of what is left.
    EXPECT_EQ(formatProgressLine({0, 4, 0, 0.0}, "spp", 100),
              "[..............................]    0%  0/4 spp  -- Mrays/s  0:00 elapsed  --:-- left");
    // Done: the full bar, 100% and nothing left; a slow device shows two decimals, a fast one none.
    EXPECT_EQ(formatProgressLine({4, 4, 5000000, 2.0}, "spp", 100),
              "[##############################]  100%  4/4 spp  2.50 Mrays/s  0:02 elapsed  0:00 left");
    EXPECT_NE(formatProgressLine({1, 3, 2500000000ull, 2.0}, "spp", 100).find("  1250 Mrays/s  "), std::string::npos);
    // 99.9% is not rounded up to 100.
    EXPECT_NE(formatProgressLine({999, 1000, 1, 1.0}, "spp", 100).find(" 99%"), std::string::npos);
    // Pixel samples: large counts are shortened.
    EXPECT_NE(formatProgressLine({196608, 786432, 1, 1.0}, "samples", 100).find("197k/786k samples"),
              std::string::npos);
}

TEST(ProgressBar, LineFitsTheTerminal) {
    ProgressState half{32, 64, 86100000, 7.0};
    for (int columns : {200, 100, 80, 60, 40, 1}) {
        std::string line = formatProgressLine(half, "spp", columns);
        EXPECT_LE(static_cast<int>(line.size()), std::max(columns - 1, 0)) << columns;
        for (char c : line) EXPECT_TRUE(c >= ' ' && c <= '~') << columns;
    }
    // The figures take 54 characters here. At 80 columns the bar shrinks to the 79 - 54 - 4 = 21 they
    // leave; at 60 it would be 1 and is dropped.
    EXPECT_EQ(formatProgressLine(half, "spp", 80).substr(0, 23), "[##########...........]");
    EXPECT_EQ(formatProgressLine(half, "spp", 60).rfind(" 50%  32/64 spp", 0), 0u);
    // The bar never grows past 30 characters.
    EXPECT_EQ(formatProgressLine(half, "spp", 500).find(']'), 31u);
}

// Everything the bar writes, through a real FILE*.
class CapturedStream {
public:
    CapturedStream() : file_(std::tmpfile()) {}
    ~CapturedStream() { std::fclose(file_); }
    std::FILE* get() { return file_; }
    std::string text() {
        std::fflush(file_);
        std::string out;
        std::rewind(file_);
        for (int c; (c = std::fgetc(file_)) != EOF;) out += static_cast<char>(c);
        return out;
    }

private:
    std::FILE* file_;
};

size_t redrawCount(const std::string& text) {
    size_t n = 0;
    for (size_t at = text.find("\r["); at != std::string::npos; at = text.find("\r[", at + 1)) ++n;
    return n;
}

TEST(ProgressBar, RedrawsAFewTimesASecondAndAlwaysTheLastSample) {
    CapturedStream stream;
    {
        ProgressBar bar(100, /* enabled = */ true, "spp", stream.get());
        EXPECT_TRUE(bar.update(0, 0, 0.0));      // the first update draws at once
        EXPECT_FALSE(bar.update(1, 10, 0.1));    // 0.1 s later: too soon
        EXPECT_FALSE(bar.update(2, 20, 0.24));
        EXPECT_TRUE(bar.update(3, 30, 0.25));    // a quarter second after the last draw
        for (int i = 4; i < 100; ++i) bar.update(i, i * 10, 0.25 + i * 0.001);  // a burst of fast batches
        EXPECT_TRUE(bar.update(100, 1000, 0.35));  // the last sample is drawn however soon
        EXPECT_FALSE(bar.update(100, 1000, 0.36)); // but only once
        bar.finish();
        EXPECT_FALSE(bar.update(100, 1000, 9.0));  // finished: nothing more
    }
    std::string text = stream.text();
    EXPECT_EQ(redrawCount(text), 3u) << text;
    EXPECT_NE(text.find("100/100 spp"), std::string::npos);
    // Each redraw erases the rest of the old line; finish() erases the whole line, exactly once.
    EXPECT_NE(text.find("left\x1b[K"), std::string::npos);
    EXPECT_EQ(text.size() - text.rfind("\r\x1b[K"), 4u);
    EXPECT_EQ(text.find('\n'), std::string::npos);
}

TEST(ProgressBar, DisabledBarWritesNothing) {
    CapturedStream stream;
    {
        ProgressBar bar(8, /* enabled = */ false, "spp", stream.get());
        EXPECT_FALSE(bar.update(0, 0, 0.0));
        EXPECT_FALSE(bar.update(8, 100, 5.0));
    }  // the destructor's finish() too
    EXPECT_EQ(stream.text(), "");
}

TEST(ProgressBar, DestructorErasesTheLineAfterAnError) {
    CapturedStream stream;
    try {
        ProgressBar bar(8, /* enabled = */ true, "spp", stream.get());
        bar.update(1, 100, 0.5);
        throw std::runtime_error("a failure mid-render");
    } catch (const std::runtime_error&) {
    }
    std::string text = stream.text();
    EXPECT_EQ(redrawCount(text), 1u);
    EXPECT_EQ(text.substr(text.size() - 4), "\r\x1b[K");  // the error message that follows starts clean
}

TEST(ProgressBar, WantedOnlyOnATerminalWithoutQuiet) {
    EXPECT_FALSE(ProgressBar::wanted(/* quiet = */ true));
    // Under ctest stderr is a pipe or file, so the bar stays off there without --quiet as well.
    if (!::isatty(2)) {
        EXPECT_FALSE(ProgressBar::wanted(/* quiet = */ false));
    }
}

}  // namespace
}  // namespace rt
