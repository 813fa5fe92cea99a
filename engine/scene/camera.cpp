#include "engine/scene/camera.h"

#include <algorithm>
#include <cmath>

namespace rt::scene {
namespace {

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string show(const glm::vec3& v) {
    return std::to_string(v.x) + "," + std::to_string(v.y) + "," + std::to_string(v.z);
}

// A flat or empty scene still needs a camera at a finite distance.
float boundingRadius(const glm::vec3& lo, const glm::vec3& hi) {
    float r = 0.5f * glm::length(hi - lo);
    return r > 1e-6f && std::isfinite(r) ? r : 1.0f;
}

}  // namespace

Camera frameBounds(const glm::vec3& boundsMin, const glm::vec3& boundsMax, float aspect, float fovYRadians) {
    const glm::vec3 centre = 0.5f * (boundsMin + boundsMax);
    const float radius = boundingRadius(boundsMin, boundsMax);
    const float safeAspect = aspect > 0.0f && std::isfinite(aspect) ? aspect : 1.0f;
    const float fovX = 2.0f * std::atan(safeAspect * std::tan(0.5f * fovYRadians));
    const float halfFov = 0.5f * std::min(fovYRadians, fovX);
    Camera camera;
    camera.fovYRadians = fovYRadians;
    camera.target = centre;
    camera.position = centre + glm::normalize(glm::vec3(0.4f, 0.3f, 1.0f)) * (radius / std::sin(halfFov));
    camera.up = glm::vec3(0, 1, 0);
    return camera;
}

Camera frameInterior(const glm::vec3& boundsMin, const glm::vec3& boundsMax) {
    const glm::vec3 centre = 0.5f * (boundsMin + boundsMax);
    const glm::vec3 half = 0.5f * (boundsMax - boundsMin);
    const glm::vec3 axis = half.x > half.z ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
    const float reach = std::max(glm::dot(half, axis), 1e-3f);
    Camera camera;
    camera.fovYRadians = glm::radians(kInteriorFovDegrees);
    camera.position = centre + axis * (0.5f * reach);
    camera.target = centre - axis * reach;
    camera.up = glm::vec3(0, 1, 0);
    camera.framedInside = true;
    return camera;
}

bool looksLikeInterior(const Scene& scene, float threshold) {
    const glm::vec3 centre = 0.5f * (scene.boundsMin + scene.boundsMax);
    double inward = 0.0, total = 0.0;
    for (const glm::uvec3& t : scene.triangles) {
        const glm::vec3& a = scene.positions[t.x];
        const glm::vec3& b = scene.positions[t.y];
        const glm::vec3& c = scene.positions[t.z];
        const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
        const glm::vec3 normal = scene.normals[t.x] + scene.normals[t.y] + scene.normals[t.z];
        const glm::vec3 toCentre = centre - (a + b + c) / 3.0f;
        if (!std::isfinite(area)) continue;
        total += area;
        if (glm::dot(normal, toCentre) > 0.0f) inward += area;
    }
    return total > 0.0 && inward / total > threshold;
}

Camera cameraFromNode(const glm::dmat4& worldFromCamera, float yfovRadians, float aspectRatio,
                      const glm::vec3& focus) {
    const glm::mat4 m(worldFromCamera);
    Camera camera;
    camera.position = glm::vec3(m[3]);
    const glm::vec3 forward = glm::normalize(glm::vec3(m * glm::vec4(0, 0, -1, 0)));
    glm::vec3 up = glm::vec3(m * glm::vec4(0, 1, 0, 0));
    up = glm::normalize(up - forward * glm::dot(up, forward));  // non-uniform scale can shear the axes
    camera.up = up;
    const float toFocus = glm::length(focus - camera.position);
    const float distance =
        toFocus > 1e-4f && std::isfinite(toFocus) ? toFocus : 1.0f;  // e.g. standing at the centre
    camera.target = camera.position + forward * distance;
    camera.fovYRadians = yfovRadians;
    camera.aspectRatio = aspectRatio;
    camera.fromFile = true;
    return camera;
}

std::string applyCameraOverrides(Camera& camera, const CameraOverrides& overrides) {
    if (overrides.lookFrom && !finite(*overrides.lookFrom)) return "--look-from must be finite";
    if (overrides.lookAt && !finite(*overrides.lookAt)) return "--look-at must be finite";
    if (overrides.up && !finite(*overrides.up)) return "--up must be finite";
    if (overrides.fovDegrees && !(*overrides.fovDegrees > 0.0f && *overrides.fovDegrees < 180.0f)) {
        return "--fov " + std::to_string(*overrides.fovDegrees) +
               " must lie strictly between 0 and 180 degrees";
    }
    Camera result = camera;
    if (overrides.lookFrom) result.position = *overrides.lookFrom;
    if (overrides.lookAt) result.target = *overrides.lookAt;
    if (overrides.up) result.up = *overrides.up;
    if (overrides.fovDegrees) result.fovYRadians = glm::radians(*overrides.fovDegrees);
    const glm::vec3 view = result.target - result.position;
    if (!(glm::length(view) > 0.0f)) {
        return "--look-from and --look-at give the same point (" + show(result.position) + ")";
    }
    if (!(glm::length(result.up) > 0.0f)) return "--up must not be zero";
    const glm::vec3 side = glm::cross(glm::normalize(view), glm::normalize(result.up));
    if (!(glm::length(side) > 1e-4f)) {
        return "--up " + show(result.up) + " is parallel to the view direction " + show(view);
    }
    result.up = glm::normalize(result.up);
    result.overridden = overrides.lookFrom || overrides.lookAt || overrides.up || overrides.fovDegrees;
    camera = result;
    return "";
}

}  // namespace rt::scene
