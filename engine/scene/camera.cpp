#include "engine/scene/camera.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "engine/scene/enclosure.h"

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

Camera frameBounds(const glm::vec3& boundsMin, const glm::vec3& boundsMax, float aspect, float fovYRadians,
                   const glm::vec3& fromDirection) {
    const glm::vec3 centre = 0.5f * (boundsMin + boundsMax);
    const float radius = boundingRadius(boundsMin, boundsMax);
    const float safeAspect = aspect > 0.0f && std::isfinite(aspect) ? aspect : 1.0f;
    const float fovX = 2.0f * std::atan(safeAspect * std::tan(0.5f * fovYRadians));
    const float halfFov = 0.5f * std::min(fovYRadians, fovX);
    Camera camera;
    camera.fovYRadians = fovYRadians;
    camera.target = centre;
    camera.position = centre + glm::normalize(fromDirection) * (radius / std::sin(halfFov));
    camera.up = glm::vec3(0, 1, 0);
    return camera;
}

namespace {

// The longer horizontal axis (x or z: glTF is y-up) and the half extent along it.
glm::vec3 interiorAxis(const glm::vec3& boundsMin, const glm::vec3& boundsMax, float& reach) {
    const glm::vec3 half = 0.5f * (boundsMax - boundsMin);
    const glm::vec3 axis = half.x > half.z ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
    reach = std::max(glm::dot(half, axis), 1e-3f);
    return axis;
}

}  // namespace

Camera frameInterior(const glm::vec3& boundsMin, const glm::vec3& boundsMax) {
    float reach = 0.0f;
    const glm::vec3 axis = interiorAxis(boundsMin, boundsMax, reach);
    return frameInterior(boundsMin, boundsMax, 0.5f * (boundsMin + boundsMax) + axis * (0.5f * reach));
}

Camera frameInterior(const glm::vec3& boundsMin, const glm::vec3& boundsMax, const glm::vec3& standAt) {
    const glm::vec3 centre = 0.5f * (boundsMin + boundsMax);
    float reach = 0.0f;
    const glm::vec3 axis = interiorAxis(boundsMin, boundsMax, reach);
    const float side = glm::dot(standAt - centre, axis) >= 0.0f ? 1.0f : -1.0f;
    Camera camera;
    camera.fovYRadians = glm::radians(kInteriorFovDegrees);
    camera.position = standAt;
    // The far end, at the camera's own height and across-axis place, so that the view stays level.
    camera.target = standAt + axis * (glm::dot(centre - standAt, axis) - side * reach);
    camera.up = glm::vec3(0, 1, 0);
    camera.framedInside = true;
    return camera;
}

namespace {

// The view from a camera is worth keeping when its rays meet more surfaces that face it than surfaces
// turned away (a 24 x 18 grid of rays over the image is plenty to tell the two apart).
bool showsFrontFaces(const Scene& scene, const Camera& camera, float aspect, float tMin) {
    PinholeView view;
    view.position = camera.position;
    view.forward = glm::normalize(camera.target - camera.position);
    view.right = glm::normalize(glm::cross(view.forward, camera.up));
    view.up = glm::cross(view.right, view.forward);
    view.halfHeight = std::tan(0.5f * camera.fovYRadians);
    view.halfWidth = view.halfHeight * (aspect > 0.0f && std::isfinite(aspect) ? aspect : 1.0f);
    const ViewCoverage seen = measureView(scene.positions, scene.normals, scene.triangles, view, 24, 18, tMin);
    return seen.front > seen.back;
}

struct DefaultFraming {
    Camera camera;
    bool inside = false;
};

DefaultFraming chooseDefaultFraming(const Scene& scene, float aspect) {
    const glm::vec3 lo = scene.boundsMin, hi = scene.boundsMax;
    DefaultFraming result{frameBounds(lo, hi, aspect), false};
    if (scene.triangles.empty()) return result;
    const float tMin = 1e-5f * std::max(glm::length(hi - lo), 1e-6f);
    if (showsFrontFaces(scene, result.camera, aspect, tMin)) return result;
    // About two cells per triangle, so that a cell holds a few triangles of a dense mesh (the grid
    // stops at 128 cells per axis).
    const uint64_t targetCells = std::clamp<uint64_t>(2 * uint64_t{scene.triangles.size()}, 4096, 1u << 21);
    const TriangleGrid grid(scene.positions, scene.normals, scene.triangles, targetCells);

    const glm::vec3 centre = 0.5f * (lo + hi);
    float reach = 0.0f;
    const glm::vec3 axis = interiorAxis(lo, hi, reach);
    // In the order the camera would stand at them: frameInterior's point, its mirror image, the centre.
    const glm::vec3 points[3] = {centre + axis * (0.5f * reach), centre - axis * (0.5f * reach), centre};
    static const std::vector<glm::vec3> directions = sphereDirections(kEnclosureRays);
    std::optional<Enclosure> measured[3];
    auto enclosureAt = [&](int i) -> const Enclosure& {
        if (!measured[i]) measured[i] = measureEnclosure(grid, points[i], directions, tMin);
        return *measured[i];
    };
    const bool interior = enclosureAt(2).front >= kInteriorEnclosure || enclosureAt(0).front >= kInteriorEnclosure ||
                          enclosureAt(1).front >= kInteriorEnclosure;
    if (!interior) return result;
    for (int i = 0; i < 3; ++i) {
        if (enclosureAt(i).front >= kStandingEnclosure) return {frameInterior(lo, hi, points[i]), true};
    }
    return {frameInterior(lo, hi, centre), true};  // unreachable: the enclosed point qualifies
}

}  // namespace

Camera defaultCamera(const Scene& scene, float aspect) {
    return chooseDefaultFraming(scene, aspect).camera;
}

bool looksLikeInterior(const Scene& scene) {
    return chooseDefaultFraming(scene, 1.0f).inside;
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
