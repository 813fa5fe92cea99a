#include "engine/render/scene_fit.h"

#include "engine/scene/scene.h"
#include "engine/scene/scene_stats.h"
#include "engine/vk/context.h"

namespace rt {

std::string sceneFitProblem(const scene::Scene& scene, uint64_t frameBytes, const DeviceInfo& device) {
    scene::GpuFootprint footprint = scene::gpuFootprint(scene);
    uint64_t needed = footprint.totalBytes() + frameBytes;
    uint64_t available = device.deviceLocalBytes();
    std::string name = scene.sourcePath.filename().string();
    if (available > 0 && needed > available)
        return name + " needs about " + scene::humanBytes(needed) + " of device memory, but " + device.name +
               " has " + scene::humanBytes(available);
    if (device.maxMemoryAllocationSize > 0 && footprint.largestBufferBytes > device.maxMemoryAllocationSize)
        return name + " needs a " + scene::humanBytes(footprint.largestBufferBytes) + " buffer, but " + device.name +
               " allocates at most " + scene::humanBytes(device.maxMemoryAllocationSize) + " at once";
    return {};
}

}  // namespace rt
