#pragma once
// The wavefront path tracer (Laine, Karras and Aila 2013): the scene uploaded, its BVH built on the GPU
// (bvh/*) and gathered for traversal (trace/gather) in one submit, then the frame in batches of paths in
// flight, one submit per batch:
//   pt/generate                camera rays and path state for the batch's (pixel, sample) pairs
//   pt/bounceN/queue           the extension queue's length to indirect dispatches (GPU counters)
//   pt/bounceN/extend          closest hits of the extension queue
//   pt/bounceN/shade           emission, next-event estimation, BSDF sampling; appends the next extension
//                              rays and the shadow rays to their queues
//   pt/bounceN/shadow          any hits of the shadow queue, adding the unoccluded contributions
//   pt/accumulate              the batch's paths into the per-pixel film (no float atomics)
// and finally pt/resolve (film to image and AOVs). Between shade and extend, and before shadow, a
// RayReorder (engine/render/ray_reorder.h) may permute a queue; the image never depends on whether it does.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/bvh/build_options.h"
#include "engine/io/exr_image.h"

namespace rt {

class Context;
class GpuProfiler;
class StageTimes;
class RayReorder;
namespace scene {
struct Scene;
}

struct PathTracerSettings {
    uint32_t width = 512;
    uint32_t height = 384;
    uint32_t samplesPerPixel = 4;
    uint32_t seed = 1;
    uint32_t maxDepth = 8;            // bounces: a path has at most maxDepth + 1 segments (gpu::kPtMaxDepth)
    uint32_t rouletteFromBounce = 3;  // Russian roulette from this bounce on
    bool nextEventEstimation = true;  // off: BSDF sampling only (--no-nee)
    bool aovs = false;                // first-hit albedo, normal and depth
    uint64_t batchPaths = 0;          // paths in flight per batch; 0 = as many as the device allows
};

struct PathTracerStats {
    uint32_t bvhNodes = 0;
    uint64_t bvhBytes = 0;
    uint64_t buildBytes = 0;
    uint32_t bvhHeight = 0;
    uint32_t traversalStack = 0;
    uint64_t batchPaths = 0;  // the batch size used
    uint32_t batches = 0;
    std::vector<uint64_t> extensionRays;  // per bounce, summed over batches
    std::vector<uint64_t> shadowRays;
    uint64_t nonFiniteSamples = 0;  // dropped from the image
    uint64_t truncatedRays = 0;     // traversal ended unfinished (lavapipe's loop limit; should be 0)
    uint64_t frameBytes = 0;        // device memory of the batch and film buffers
    uint32_t lightCount = 0;
    double renderMs = 0;            // wall clock of the batches (after the BVH build)
    uint64_t raysTraced() const;
};

struct PathTracerOutput {
    RgbaImage beauty;                // RGBA, alpha 1
    std::vector<float> albedo;       // with aovs: rgb per pixel
    std::vector<float> normal;       // xyz per pixel (world space, 0 where no sample hit)
    std::vector<float> depth;        // camera-space depth of the nearest first hit, +inf where none
};

// Called after each batch with the paths finished so far, the frame's total and the rays traced so far.
using BatchProgress = std::function<void(uint64_t pathsDone, uint64_t pathsTotal, uint64_t raysTraced)>;

class WavefrontRenderer {
public:
    WavefrontRenderer(const Context& ctx, const BuildOptions& bvhOptions);
    ~WavefrontRenderer();
    WavefrontRenderer(const WavefrontRenderer&) = delete;
    WavefrontRenderer& operator=(const WavefrontRenderer&) = delete;

    // `environmentMap`: the decoded --env map or empty. `profiler` may be null (the warm-up run); host
    // stages go to `times` if given. Checks interruptFlag() between batches and throws Interrupted.
    PathTracerOutput render(const scene::Scene& scene, const RgbaImage& environmentMap,
                            const PathTracerSettings& settings, GpuProfiler* profiler, StageTimes* times,
                            PathTracerStats* stats = nullptr, const BatchProgress& progress = {});

    // A pass that reorders the extension and shadow queues (ray sorting), or null for none.
    void setRayReorder(RayReorder* reorder) { reorder_ = reorder; }

    // The batch size for `settings` on this device: the paths of the frame, bounded by the memory
    // budget, the texel-view limit of the ray queues, and the accumulate pass's loop bound.
    static uint64_t batchPathsFor(const Context& ctx, const PathTracerSettings& settings);
    // Device bytes per path in flight (the batch's buffers).
    static uint64_t bytesPerPath();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    RayReorder* reorder_ = nullptr;
};

}  // namespace rt
