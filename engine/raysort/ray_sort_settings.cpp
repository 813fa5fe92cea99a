// RaySortSettings (engine/raysort/ray_sorter.h): the --sort options' names and limits.
#include <stdexcept>
#include <string>

#include "engine/raysort/ray_sorter.h"
#include "engine/raysort/ray_sort_key.h"
#include "shaders/shared/pt.h"
#include "shaders/shared/raysort.h"
#include "shaders/shared/trace.h"

namespace rt {

RaySortMode parseRaySortMode(std::string_view text) {
    if (text == "off") return RaySortMode::Off;
    if (text == "gl") return RaySortMode::Gl;
    if (text == "direct") return RaySortMode::Direct;
    if (text == "morton") return RaySortMode::Morton;
    if (text == "auto") return RaySortMode::Auto;
    throw std::invalid_argument("--sort must be off, gl, direct, morton or auto, not '" + std::string(text) +
                                "'");
}

const char* raySortModeName(RaySortMode mode) {
    switch (mode) {
        case RaySortMode::Off:
            return "off";
        case RaySortMode::Gl:
            return "gl";
        case RaySortMode::Direct:
            return "direct";
        case RaySortMode::Morton:
            return "morton";
        case RaySortMode::Auto:
            return "auto";
    }
    return "?";
}

uint32_t raySortMaxPacketSize() {
    return gpu::kTraceWorkgroupSize;
}

void validate(const RaySortSettings& s) {
    if (s.originBits > gpu::kRaySortMaxOriginBits)
        throw std::invalid_argument("--sort-origin-bits must be at most " +
                                    std::to_string(gpu::kRaySortMaxOriginBits) + ", not " +
                                    std::to_string(s.originBits));
    if (s.dirBits > gpu::kRaySortMaxDirBits)
        throw std::invalid_argument("--sort-dir-bits must be at most " +
                                    std::to_string(gpu::kRaySortMaxDirBits) + ", not " +
                                    std::to_string(s.dirBits));
    if (s.packetSize > raySortMaxPacketSize())
        throw std::invalid_argument("--packet-size must be at most " +
                                    std::to_string(raySortMaxPacketSize()) +
                                    " (the trace stage's work-group), not " + std::to_string(s.packetSize));
    if (!s.extensionQueue && !s.shadowQueue)
        throw std::invalid_argument("--sort-queues must name extension, shadow or both");
    if (s.fromBounce > gpu::kPtMaxDepth)
        throw std::invalid_argument("--sort-from-bounce must be at most " + std::to_string(gpu::kPtMaxDepth) +
                                    ", not " + std::to_string(s.fromBounce));
}

uint64_t RaySorter::bytesPerRay(const RaySortSettings& settings) {
    const uint64_t keyBytes = raySortKeyBits(settings.originBits, settings.dirBits) <= 32 ? 4 : 8;
    // Three key arrays, twelve uint arrays, the packets; the scratch of the largest primitive (the radix
    // sort's histograms, well below one word per entry); the gather's copies of ray, slot and contribution.
    const uint64_t gather = settings.orderUse == RayOrderUse::Gather ? sizeof(gpu::Ray) + 4 + 16 : 0;
    return 3 * keyBytes + 12 * 4 + 8 + 4 + gather;
}

}  // namespace rt
