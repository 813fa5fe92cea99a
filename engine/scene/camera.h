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
// Where frameBounds looks from by default: the +z side (glTF's front), raised and to the right.
inline const glm::vec3 kDefaultViewDirection{0.4f, 0.3f, 1.0f};
// A point is inside a room when at least this share of the rays cast from it first meet a surface that
// faces it: a closed room gives 1, a cube with one wall missing 5/6 from its centre (sampleroom, whose
// -x wall is missing, 0.92), an open object half or less, a point inside a closed object nearly 0 (its
// surfaces face away). A stage set (floor, back and side walls: khronos/EmissiveStrengthTest) reaches
// 0.9 as well, which is why the outside view is tested first (defaultCamera).
inline constexpr float kInteriorEnclosure = 0.75f;
// The camera stands at a candidate point inside only where at least this share of rays meets surfaces
// facing it, i.e. not inside a piece of furniture, whose back faces it would see.
inline constexpr float kStandingEnclosure = 0.5f;
inline constexpr uint32_t kEnclosureRays = 512;

struct CameraOverrides {
    std::optional<glm::vec3> lookFrom;
    std::optional<glm::vec3> lookAt;
    std::optional<glm::vec3> up;
    std::optional<float> fovDegrees;
};

// Looks at the centre of the bounds from `fromDirection` (default: the +z side, raised and to the
// right), far enough that the bounding sphere fits both the vertical field of view and the horizontal
// one at `aspect` (width / height).
Camera frameBounds(const glm::vec3& boundsMin, const glm::vec3& boundsMax, float aspect,
                   float fovYRadians = glm::radians(kDefaultFovDegrees),
                   const glm::vec3& fromDirection = kDefaultViewDirection);

// For scenes seen from inside (a room): stands halfway between the centre and one end of the longer
// horizontal axis, at mid height, looking at the other end, with a wider field of view.
Camera frameInterior(const glm::vec3& boundsMin, const glm::vec3& boundsMax);
// The same from `standAt`, looking along that axis at the end farther from it.
Camera frameInterior(const glm::vec3& boundsMin, const glm::vec3& boundsMax, const glm::vec3& standAt);

// The camera of a scene whose file places none: frameBounds, the way glTF viewers frame a model, unless
// the scene is a room, which rays cast on the CPU through its triangles (enclosure.h) tell:
//  - the default frameBounds view shows the backs of most surfaces it meets (the outside of a room's
//    walls), where an object, a stage set or a board of panels facing +z shows their fronts; and
//  - rays from the bounds centre, or from halfway to either end of the longer horizontal axis (the
//    centre may fall inside a table), meet surfaces facing them in kInteriorEnclosure of all directions.
// A room stands the camera inside (frameInterior) at the first of those two points and the centre with
// kStandingEnclosure. ../shared/scenes/sampleroom, a room with one wall missing, passes both tests.
Camera defaultCamera(const Scene& scene, float aspect);

// What defaultCamera() decides: true when it stands inside.
bool looksLikeInterior(const Scene& scene);

// The camera of a glTF node: at the node's origin, looking down its -Z with +Y up; the target is put at
// the distance of `focus` (the bounds centre) so tools that orbit have a sensible pivot.
Camera cameraFromNode(const glm::dmat4& worldFromCamera, float yfovRadians, float aspectRatio,
                      const glm::vec3& focus);

// Applies the overrides; returns "" or one sentence naming the bad option (degenerate view, up parallel
// to the view direction, field of view outside (0, 180) degrees, non-finite values).
std::string applyCameraOverrides(Camera& camera, const CameraOverrides& overrides);

}  // namespace rt::scene
