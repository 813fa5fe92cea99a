#include "engine/render/interrupted.h"

namespace rt {
namespace {

constinit std::atomic<bool> processInterruptFlag{false};

}  // namespace

std::atomic<bool>& interruptFlag() { return processInterruptFlag; }

}  // namespace rt
