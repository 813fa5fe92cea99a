#pragma once
// The up-front check that a scene fits the device, so a scene too large is refused with its size and the
// device's limit before any GPU work, not halfway through a build with an allocation error.
#include <cstdint>
#include <string>
#include <vector>

namespace rt {

struct DeviceInfo;
struct MemoryBudget;
namespace scene {
struct Scene;
}

// A buffer the upload, the BVH build or traversal allocates for a scene, at the size it will have.
// `texels`: the texels of the view it is read through where that view has no fallback (a view too long
// for the device fails); 0 for buffers read by address, or whose views fall back to addresses.
struct SceneBuffer {
    std::string name;
    uint64_t bytes = 0;
    uint64_t texels = 0;
};

// The scene-sized buffers of a scene with these counts (the largest ones; per-frame buffers are the
// caller's frameBytes).
std::vector<SceneBuffer> sceneBuffers(uint64_t vertexCount, uint64_t triangleCount);

// Empty, or one sentence naming the scene, the first of `buffers` that is larger than the device allocates
// at once (maxMemoryAllocationSize) or binds in a texel view (maxTexelBufferElements), and the limit.
std::string bufferLimitProblem(const std::string& sceneName, const std::vector<SceneBuffer>& buffers,
                               const DeviceInfo& device);

// Empty when the scene (plus `frameBytes` of per-frame buffers) fits, else one sentence: the estimated
// total against `budget` (deviceMemoryBudget(device) in the first form), then each scene buffer against
// maxMemoryAllocationSize and, where read through a texel view, maxTexelBufferElements.
std::string sceneFitProblem(const scene::Scene& scene, uint64_t frameBytes, const DeviceInfo& device);
std::string sceneFitProblem(const scene::Scene& scene, uint64_t frameBytes, const DeviceInfo& device,
                            const MemoryBudget& budget);

}  // namespace rt
