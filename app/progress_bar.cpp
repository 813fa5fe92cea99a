#include "app/progress_bar.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace rt {
namespace {

constexpr int kDefaultColumns = 80;
constexpr int kMaxBarWidth = 30;
constexpr int kMinBarWidth = 10;

std::string printed(const char* format, double value) {
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

std::string formatRate(const ProgressState& state) {
    if (!(state.elapsedSeconds > 0.0) || !std::isfinite(state.elapsedSeconds)) return "-- Mrays/s";
    const double mraysPerSecond = static_cast<double>(state.raysTraced) / state.elapsedSeconds / 1e6;
    const char* format = mraysPerSecond < 10.0    ? "%.2f Mrays/s"
                         : mraysPerSecond < 100.0 ? "%.1f Mrays/s"
                                                  : "%.0f Mrays/s";
    return printed(format, mraysPerSecond);
}

int terminalColumns(std::FILE* stream) {
    winsize size{};
    if (stream && ::ioctl(::fileno(stream), TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
    return kDefaultColumns;
}

}  // namespace

std::string formatDuration(double seconds) {
    if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "--:--";
    const auto total = static_cast<uint64_t>(seconds);
    const uint64_t hours = total / 3600, minutes = total / 60 % 60, secs = total % 60;
    char text[40];
    if (hours > 0)
        std::snprintf(text, sizeof text, "%llu:%02llu:%02llu", static_cast<unsigned long long>(hours),
                      static_cast<unsigned long long>(minutes), static_cast<unsigned long long>(secs));
    else
        std::snprintf(text, sizeof text, "%llu:%02llu", static_cast<unsigned long long>(minutes),
                      static_cast<unsigned long long>(secs));
    return text;
}

std::string formatCount(uint64_t count) {
    if (count < 100000) return std::to_string(count);
    const char* suffixes[] = {"k", "M", "G", "T", "P", "E"};
    double value = static_cast<double>(count);
    int suffix = -1;
    // Divide until three significant digits remain, moving on when rounding would print "1000".
    while (value >= 999.5 && suffix < 5) {
        value /= 1000.0;
        ++suffix;
    }
    const char* format = value < 9.995 ? "%.2f%s" : value < 99.95 ? "%.1f%s" : "%.0f%s";
    char text[32];
    std::snprintf(text, sizeof text, format, value, suffixes[suffix]);
    return text;
}

std::string formatProgressLine(const ProgressState& state, const std::string& unit, int columns) {
    const uint64_t done = std::min(state.samplesDone, state.totalSamples);
    const double fraction =
        state.totalSamples == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(state.totalSamples);
    std::string left = "--:--";
    if (done >= state.totalSamples)
        left = formatDuration(0.0);
    else if (done > 0)
        left = formatDuration(state.elapsedSeconds * static_cast<double>(state.totalSamples - done) /
                              static_cast<double>(done));

    // Rounded down, so 100% means done rather than 99.5% of the way.
    const int percent = static_cast<int>(std::floor(fraction * 100.0));
    std::string figures = printed("%3.0f%%", percent) + "  " + formatCount(done) + "/" +
                          formatCount(state.totalSamples) + " " + unit + "  " + formatRate(state) + "  " +
                          formatDuration(state.elapsedSeconds) + " elapsed  " + left + " left";

    const int room = std::max(columns, 1) - 1;
    const int barWidth = std::min(kMaxBarWidth, room - static_cast<int>(figures.size()) - 4);  // "[", "]", "  "
    if (barWidth < kMinBarWidth) return figures.substr(0, static_cast<size_t>(room));
    const auto filled = static_cast<size_t>(std::floor(fraction * barWidth));
    std::string line = "[";
    line.append(filled, '#').append(static_cast<size_t>(barWidth) - filled, '.').append("]  ").append(figures);
    return line;
}

ProgressBar::ProgressBar(uint64_t totalSamples, bool enabled, std::string unit, std::FILE* stream)
    : totalSamples_(totalSamples),
      enabled_(enabled && stream != nullptr),
      unit_(std::move(unit)),
      stream_(stream),
      columns_(enabled_ ? terminalColumns(stream) : kDefaultColumns) {}

ProgressBar::~ProgressBar() { finish(); }

bool ProgressBar::update(uint64_t samplesDone, uint64_t raysTraced, double elapsedSeconds) {
    if (!enabled_) return false;
    const bool lastSample = samplesDone >= totalSamples_ && (!drawn_ || lastDrawnSamples_ < totalSamples_);
    if (drawn_ && !lastSample && elapsedSeconds - lastDrawSeconds_ < kMinRedrawSeconds) return false;
    const std::string line =
        formatProgressLine({samplesDone, totalSamples_, raysTraced, elapsedSeconds}, unit_, columns_);
    // "\r" back to the line's start, then the line, then "ESC [ K": erase what a longer earlier line left.
    std::fprintf(stream_, "\r%s\x1b[K", line.c_str());
    std::fflush(stream_);
    drawn_ = true;
    lastDrawSeconds_ = elapsedSeconds;
    lastDrawnSamples_ = samplesDone;
    return true;
}

void ProgressBar::finish() {
    if (enabled_ && drawn_) {
        std::fputs("\r\x1b[K", stream_);
        std::fflush(stream_);
    }
    enabled_ = false;
}

bool ProgressBar::wanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

}  // namespace rt
