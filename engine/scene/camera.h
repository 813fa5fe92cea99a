#pragma once

// The camera when a file brings none (frame the bounds, or stand inside an interior), the conversion of
// a placed glTF perspective camera, and the command-line overrides that apply to either.

#include <glm/glm.hpp>
#include <optional>
#include <string>

#include "engine/scene/scene.h"

namespace rt::scene {

inline constexpr float kDefaultFovDegrees = 45.0f;
inline constexpr float kInteriorFovDegrees = 65.0f;

struct CameraOverrides {
    std::optional<glm::vec3> lookFrom;
    std::optional<glm::vec3> lookAt;
    std::optional<glm::vec3> up;
    std::optional<float> fovDegrees;
};

// Looks at the centre of the bounds from the +z side, raised and to the right (direction (0.4, 0.3, 1)),
// far enough that the bounding sphere fits both the vertical field of view and the horizontal one at
// `aspect` (width / height).
Camera frameBounds(const glm::vec3& boundsMin, const glm::vec3& boundsMax, float aspect,
                   float fovYRadians = glm::radians(kDefaultFovDegrees));

// For scenes seen from inside (a room): stands halfway between the centre and one end of the longer
// horizontal axis, at mid height, looking at the other end, with a wider field of view.
Camera frameInterior(const glm::vec3& boundsMin, const glm::vec3& boundsMax);

// True when most of the surface area faces the centre of the bounds, as the walls of a closed room do:
// the area-weighted share of triangles whose shading normal points inward exceeds `threshold`.
bool looksLikeInterior(const Scene& scene, float threshold = 0.6f);

// The camera of a glTF node: at the node's origin, looking down its -Z with +Y up; the target is put at
// the distance of `focus` (the bounds centre) so tools that orbit have a sensible pivot.
Camera cameraFromNode(const glm::dmat4& worldFromCamera, float yfovRadians, float aspectRatio,
                      const glm::vec3& focus);

// Applies the overrides; returns "" or one sentence naming the bad option (degenerate view, up parallel
// to the view direction, field of view outside (0, 180) degrees, non-finite values).
std::string applyCameraOverrides(Camera& camera, const CameraOverrides& overrides);

}  // namespace rt::scene
