#pragma once
// A user's request to stop (Ctrl-C, SIGTERM), seen by the engine without knowing where it came from: the
// application's signal handler sets interruptFlag(), and a renderer calls throwIfInterrupted() between
// batches, so no batch is cut in half and every GPU object is released by the usual unwinding.
#include <atomic>
#include <stdexcept>

namespace rt {

class Interrupted : public std::runtime_error {
public:
    Interrupted() : std::runtime_error("interrupted") {}
};

// Lock-free, so a signal handler may store to it (C++20 [support.signal]: lock-free atomics only).
static_assert(std::atomic<bool>::is_always_lock_free);

// The one process-wide flag. Constant-initialized: taking it in a signal handler runs no initialization.
std::atomic<bool>& interruptFlag();

inline bool interruptRequested() { return interruptFlag().load(std::memory_order_relaxed); }

// Throws Interrupted once a stop was requested.
inline void throwIfInterrupted() {
    if (interruptRequested()) throw Interrupted();
}

}  // namespace rt
