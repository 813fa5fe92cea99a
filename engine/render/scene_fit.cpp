#include "engine/render/scene_fit.h"

#include <algorithm>

#include "engine/scene/scene.h"
#include "engine/scene/scene_stats.h"
#include "engine/vk/context.h"
#include "shaders/shared/bvh_node.h"
#include "shaders/shared/trace.h"

namespace rt {

std::vector<SceneBuffer> sceneBuffers(uint64_t vertexCount, uint64_t triangleCount) {
    // Empty arrays still get one element (GpuSceneGeometry::upload), so that their views are valid.
    const uint64_t v = std::max<uint64_t>(vertexCount, 1);
    const uint64_t t = std::max<uint64_t>(triangleCount, 1);
    const uint64_t inner = std::max<uint64_t>(t - 1, 1);  // the LBVH's nodes, each with both children's boxes
    const uint64_t nodeBytes = inner * sizeof(gpu::BvhNode);
    return {
        // GpuSceneGeometry: vec4 positions and uvec4 triangles, both bound as texel buffers.
        {"scene/positions", v * 16, v},
        {"scene/triangles", t * 16, t},
        // PreviewRenderer's shading inputs, texel buffers too.
        {"scene/normals", v * 16, v},
        {"scene/triangle-materials", t * 4, t},
        // LbvhBuilder: 64-bit keys twice for the radix sort (their texel views fall back to addresses).
        {"bvh/keys", t * 8, 0},
        {"bvh/keys-alt", t * 8, 0},
        // The node array, which traversal reads in place through trace/nodes-view (4 texels a node).
        {"bvh/nodes", nodeBytes, nodeBytes / 16},
        // TraceGeometry: the triangles in leaf order, 3 texels each.
        {"trace/triangles", t * gpu::kTraceTexelsPerTriangle * 16, t * gpu::kTraceTexelsPerTriangle},
    };
}

std::string sceneFitProblem(const scene::Scene& scene, uint64_t frameBytes, const DeviceInfo& device) {
    return sceneFitProblem(scene, frameBytes, device, deviceMemoryBudget(device));
}

std::string sceneFitProblem(const scene::Scene& scene, uint64_t frameBytes, const DeviceInfo& device,
                            const MemoryBudget& budget) {
    const scene::GpuFootprint footprint = scene::gpuFootprint(scene);
    const uint64_t needed = footprint.totalBytes() + frameBytes;
    const std::string name = scene.sourcePath.filename().string();
    if (budget.bytes > 0 && needed > budget.bytes)
        return name + " needs about " + scene::humanBytes(needed) + " of device memory, but " + device.name +
               " has " + scene::humanBytes(budget.bytes) + " (" + budget.source + ")";
    return bufferLimitProblem(name, sceneBuffers(scene.positions.size(), scene.triangles.size()), device);
}

std::string bufferLimitProblem(const std::string& sceneName, const std::vector<SceneBuffer>& buffers,
                               const DeviceInfo& device) {
    for (const SceneBuffer& b : buffers) {
        if (device.maxMemoryAllocationSize > 0 && b.bytes > device.maxMemoryAllocationSize)
            return sceneName + " needs a " + scene::humanBytes(b.bytes) + " buffer (" + b.name + "), but " +
                   device.name + " allocates at most " + scene::humanBytes(device.maxMemoryAllocationSize) +
                   " at once";
        if (device.maxTexelBufferElements > 0 && b.texels > device.maxTexelBufferElements)
            return sceneName + " needs " + scene::withThousands(b.texels) + " texels in " + b.name + ", but " +
                   device.name + " binds at most " + scene::withThousands(device.maxTexelBufferElements) +
                   " in a texel buffer (maxTexelBufferElements)";
    }
    return {};
}

}  // namespace rt
