#pragma once
// The preview job: the scene uploaded, its BVH built on the GPU (bvh/*), gathered for traversal
// (trace/gather), then per sample primary rays (frame/camera_rays), closest hits through the BVH
// (frame/trace/closest) and eye-light shading (frame/shade), all in one submit. It exercises every stage
// the wavefront path tracer will use for its first bounce, and is rendertool's job until that lands.
#include <cstdint>
#include <memory>

#include "engine/bvh/build_options.h"
#include "engine/io/exr_image.h"

namespace rt {

class Context;
class GpuProfiler;
class StageTimes;
namespace scene {
struct Scene;
}

struct PreviewSettings {
    uint32_t width = 512;
    uint32_t height = 384;
    uint32_t samplesPerPixel = 4;
    uint32_t seed = 1;
};

struct PreviewStats {
    uint32_t bvhNodes = 0;
    uint64_t bvhBytes = 0;     // nodes + leaf order, as traversal keeps them
    uint64_t buildBytes = 0;   // every buffer of the build (its peak)
    uint32_t traversalStack = 0;
    uint32_t bvhHeight = 0;    // inner nodes on the tree's longest root-to-leaf path, as the build measured it
};

class PreviewRenderer {
public:
    PreviewRenderer(const Context& ctx, const BuildOptions& bvhOptions);
    ~PreviewRenderer();
    PreviewRenderer(const PreviewRenderer&) = delete;
    PreviewRenderer& operator=(const PreviewRenderer&) = delete;

    // `profiler` may be null (no GPU timings, e.g. the warm-up run); host stages go to `times` if given.
    RgbaImage render(const scene::Scene& scene, const PreviewSettings& settings, GpuProfiler* profiler,
                     StageTimes* times, PreviewStats* stats = nullptr);

    // The largest frame render() takes: its primary rays are one RayBuffer (two texels each) and the
    // shade pass views the image as texels, both within the device's maxTexelBufferElements.
    static uint64_t maxPixels(const Context& ctx);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace rt
