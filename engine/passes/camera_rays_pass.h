#pragma once
// Primary rays, one per pixel for one sample index: shaders/preview/camera_rays.comp.
#include "engine/vk/pipeline.h"
#include "shaders/shared/preview.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;
namespace scene {
struct Camera;
}

class CameraRaysPass {
public:
    explicit CameraRaysPass(const Context& ctx);
    // rays: width * height gpu::Ray. Scope "camera_rays".
    void record(CommandRecorder& rec, const scene::Camera& camera, const Buffer& rays, uint32_t width, uint32_t height,
                uint32_t sampleIndex, uint32_t seed) const;
    // The push constants for a camera, exposed for tests.
    static gpu::CameraRaysPush makePush(const scene::Camera& camera, uint32_t width, uint32_t height);

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
