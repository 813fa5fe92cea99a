#pragma once
// The up-front check that a scene fits the device, so a scene too large is refused with its size and the
// device's limit before any GPU work, not halfway through a build with an allocation error.
#include <cstdint>
#include <string>

namespace rt {

struct DeviceInfo;
namespace scene {
struct Scene;
}

// Empty when the scene (plus `frameBytes` of per-frame buffers) fits, else one sentence.
std::string sceneFitProblem(const scene::Scene& scene, uint64_t frameBytes, const DeviceInfo& device);

}  // namespace rt
