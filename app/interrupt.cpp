#include "app/interrupt.h"

#include <atomic>
#include <stdexcept>
#include <string>

namespace rt {
namespace {

constinit std::atomic<int> receivedSignal{0};
static_assert(std::atomic<int>::is_always_lock_free);

// Only async-signal-safe work here: lock-free atomic stores and sigaction (POSIX.1-2017 2.4.3).
extern "C" void onStopSignal(int signalNumber) {
    struct sigaction defaultAction {};
    defaultAction.sa_handler = SIG_DFL;
    sigemptyset(&defaultAction.sa_mask);
    sigaction(SIGINT, &defaultAction, nullptr);
    sigaction(SIGTERM, &defaultAction, nullptr);
    receivedSignal.store(signalNumber, std::memory_order_relaxed);
    interruptFlag().store(true, std::memory_order_relaxed);
}

void install(int signalNumber, struct sigaction* previous) {
    if (sigaction(signalNumber, nullptr, previous) != 0)
        throw std::runtime_error("cannot read the handler of signal " + std::to_string(signalNumber));
    if (previous->sa_handler == SIG_IGN) return;
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    // Both stop signals are blocked while the handler runs, so SIGTERM cannot land half-way through SIGINT's.
    sigaddset(&action.sa_mask, SIGINT);
    sigaddset(&action.sa_mask, SIGTERM);
    // SA_RESTART: a system call the signal lands in (a file write, a driver wait) resumes instead of
    // failing with EINTR; the stop is seen at the next poll of the flag, not as a spurious I/O error.
    action.sa_flags = SA_RESTART;
    if (sigaction(signalNumber, &action, nullptr) != 0)
        throw std::runtime_error("cannot install a handler for signal " + std::to_string(signalNumber));
}

}  // namespace

InterruptGuard::InterruptGuard() {
    interruptFlag().store(false, std::memory_order_relaxed);
    receivedSignal.store(0, std::memory_order_relaxed);
    install(SIGINT, &previousInt_);
    try {
        install(SIGTERM, &previousTerm_);
    } catch (...) {
        sigaction(SIGINT, &previousInt_, nullptr);
        throw;
    }
}

InterruptGuard::~InterruptGuard() {
    sigaction(SIGTERM, &previousTerm_, nullptr);
    sigaction(SIGINT, &previousInt_, nullptr);
}

int InterruptGuard::signalReceived() { return receivedSignal.load(std::memory_order_relaxed); }

}  // namespace rt
