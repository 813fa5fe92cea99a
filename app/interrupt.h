#pragma once
// Ctrl-C and SIGTERM as a clean stop: while an InterruptGuard lives, either signal only sets the engine's
// interrupt flag (engine/render/interrupted.h), which the renderer polls between batches; main() then
// catches rt::Interrupted, writes nothing and exits 128 + the signal (130 for Ctrl-C, as shells report).
// The first signal also puts both back to their default action, so a second Ctrl-C during a slow shutdown
// (a batch still on the device, a driver wait) ends the process at once.
#include <csignal>

#include "engine/render/interrupted.h"

namespace rt {

class InterruptGuard {
public:
    // Clears the flag and installs the handlers. A signal the process was started with ignored (a
    // background job of a non-interactive shell ignores SIGINT) stays ignored, as the shell intended.
    InterruptGuard();
    // Puts back the dispositions found at construction.
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

    // The signal that requested the stop (SIGINT or SIGTERM), 0 while none has.
    static int signalReceived();

private:
    struct sigaction previousInt_ {};
    struct sigaction previousTerm_ {};
};

}  // namespace rt
