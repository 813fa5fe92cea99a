#pragma once
// A one-line progress display on stderr for long renders:
//   [##########..........]  50%  32/64 spp  12.3 Mrays/s  0:07 elapsed  0:07 left
// redrawn in place (carriage return, erase to end of line) at most kMinRedrawSeconds apart, and erased by
// finish(), so the stage table or an error message that follows starts on a clean line. Show it only on a
// terminal and without --quiet (ProgressBar::wanted): a log file or pipe would fill with redraws.
#include <cstdint>
#include <cstdio>
#include <string>

namespace rt {

struct ProgressState {
    uint64_t samplesDone = 0;
    uint64_t totalSamples = 0;
    uint64_t raysTraced = 0;  // every ray so far (camera, bounce, shadow), for the throughput
    double elapsedSeconds = 0.0;
};

// "0:07", "12:34", "1:02:03" (rounded down to whole seconds); "--:--" for a negative or non-finite time.
std::string formatDuration(double seconds);
// Counts up to 99999 as they are, larger ones to three significant digits with k, M or G: "1.23M".
std::string formatCount(uint64_t count);
// The whole line, at most columns - 1 characters (writing the last column makes some terminals wrap) and
// without control characters. The bar gets what the figures leave, up to 30 characters, and is dropped
// below 10. Time left is elapsed * remaining / done: "--:--" before the first sample.
std::string formatProgressLine(const ProgressState& state, const std::string& unit, int columns);

class ProgressBar {
public:
    static constexpr double kMinRedrawSeconds = 0.25;

    // `unit` names what totalSamples counts: "spp" when the caller counts samples per pixel, "samples" for
    // pixel samples. A disabled bar prints nothing, so callers need no branch of their own.
    ProgressBar(uint64_t totalSamples, bool enabled, std::string unit = "spp", std::FILE* stream = stderr);
    ~ProgressBar();  // finish()
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;

    // Redraws when nothing was drawn yet, when kMinRedrawSeconds have passed since the last redraw, or when
    // the last sample is done; otherwise only remembers nothing and returns. Returns whether it redrew.
    bool update(uint64_t samplesDone, uint64_t raysTraced, double elapsedSeconds);
    // Erases the line if one was drawn. Further updates draw nothing.
    void finish();

    // The caller's policy in one place: stderr is a terminal and --quiet was not given.
    static bool wanted(bool quiet);

private:
    uint64_t totalSamples_;
    bool enabled_;
    std::string unit_;
    std::FILE* stream_;
    int columns_;
    bool drawn_ = false;
    double lastDrawSeconds_ = 0.0;
    uint64_t lastDrawnSamples_ = 0;
};

}  // namespace rt
