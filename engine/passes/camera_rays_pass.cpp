#include "engine/passes/camera_rays_pass.h"

#include <cmath>
#include <stdexcept>

#include "engine/scene/scene.h"
#include "engine/vk/buffer.h"
#include "engine/vk/command_recorder.h"
#include "shaders/shared/ray.h"

namespace rt {

CameraRaysPass::CameraRaysPass(const Context& ctx)
    : pipeline_(ctx, PipelineDesc{"preview/camera_rays", gpu::kPreviewWorkgroupSize, sizeof(gpu::CameraRaysPush)}) {}

gpu::CameraRaysPush CameraRaysPass::makePush(const scene::Camera& camera, uint32_t width, uint32_t height) {
    glm::vec3 forward = camera.target - camera.position;
    if (!(glm::length(forward) > 0.0f)) throw std::invalid_argument("the camera looks at its own position");
    forward = glm::normalize(forward);
    glm::vec3 right = glm::cross(forward, camera.up);
    if (!(glm::length(right) > 1e-6f)) throw std::invalid_argument("the camera's up direction is parallel to its view direction");
    right = glm::normalize(right);
    glm::vec3 up = glm::cross(right, forward);
    float tanHalf = std::tan(0.5f * camera.fovYRadians);
    float aspect = static_cast<float>(width) / static_cast<float>(height);
    gpu::CameraRaysPush push{};
    push.origin = glm::vec4(camera.position, 1.0f);
    push.forward = glm::vec4(forward, 0.0f);
    push.right = glm::vec4(right * tanHalf * aspect, 0.0f);
    push.up = glm::vec4(up * tanHalf, 0.0f);
    push.width = width;
    push.height = height;
    return push;
}

void CameraRaysPass::record(CommandRecorder& rec, const scene::Camera& camera, const Buffer& rays, uint32_t width,
                            uint32_t height, uint32_t sampleIndex, uint32_t seed) const {
    uint64_t pixels = static_cast<uint64_t>(width) * height;
    if (rays.sizeBytes() < pixels * sizeof(gpu::Ray)) throw std::logic_error("camera ray buffer is too small");
    auto scope = rec.scope("camera_rays");
    gpu::CameraRaysPush push = makePush(camera, width, height);
    push.rays = rays.address();
    push.sampleIndex = sampleIndex;
    push.seed = seed;
    rec.bind(pipeline_);
    rec.push(push);
    rec.dispatchThreads(pixels);
}

}  // namespace rt
