// Default framing, interiors, glTF cameras and the command-line overrides.

#include <gtest/gtest.h>

#include <cmath>

#include "engine/scene/camera.h"
#include "engine/scene/gltf_loader.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

using nlohmann::json;
using rt::test::GltfBuilder;
using rt::test::loadBuilt;
using rt::test::loadError;

// The angle between the view direction and the ray to the edge of the bounding sphere.
float sphereHalfAngle(const Camera& c, const glm::vec3& centre, float radius) {
    return std::asin(radius / glm::length(centre - c.position));
}

TEST(SceneCamera, FramingFitsTheBoundingSphereInTheNarrowerFieldOfView) {
    const glm::vec3 lo(-1, 0, -3), hi(3, 2, 1);
    const glm::vec3 centre = 0.5f * (lo + hi);
    const float radius = 0.5f * glm::length(hi - lo);
    for (float aspect : {0.5f, 1.0f, 2.0f}) {
        SCOPED_TRACE(aspect);
        const Camera c = frameBounds(lo, hi, aspect);
        EXPECT_EQ(c.target, centre);
        EXPECT_FLOAT_EQ(c.fovYRadians, glm::radians(kDefaultFovDegrees));
        const float fovX = 2.0f * std::atan(aspect * std::tan(0.5f * c.fovYRadians));
        EXPECT_NEAR(sphereHalfAngle(c, centre, radius), 0.5f * std::min(c.fovYRadians, fovX), 1e-5f);
        EXPECT_GT(c.position.z, hi.z) << "looks from the +z side";
        EXPECT_FALSE(c.fromFile);
    }
}

TEST(SceneCamera, AFlatOrPointSceneStillGetsAFiniteCamera) {
    const Camera c = frameBounds(glm::vec3(2.0f), glm::vec3(2.0f), 1.0f);
    EXPECT_TRUE(std::isfinite(c.position.x));
    EXPECT_GT(glm::length(c.position - c.target), 0.0f);
}

TEST(SceneCamera, ClosedRoomsAreSeenFromInside) {
    // A cube of 12 triangles: wound and shaded inward it is a room, outward a box.
    const glm::vec3 corners[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                  {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                             {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
    for (bool inward : {false, true}) {
        Scene s;
        for (const auto& f : faces) {
            const glm::vec3 n =
                glm::normalize(glm::cross(corners[f[1]] - corners[f[0]], corners[f[2]] - corners[f[0]]));
            const uint32_t base = static_cast<uint32_t>(s.positions.size());
            for (int i = 0; i < 4; ++i) {
                s.positions.push_back(corners[f[i]]);
                s.normals.push_back(inward ? -n : n);
            }
            s.triangles.push_back({base, base + 1, base + 2});
            s.triangles.push_back({base, base + 2, base + 3});
        }
        s.boundsMin = glm::vec3(0);
        s.boundsMax = glm::vec3(1);
        EXPECT_EQ(looksLikeInterior(s), inward);
    }
    const Camera inside = frameInterior(glm::vec3(0), glm::vec3(4, 2, 8));
    EXPECT_TRUE(inside.framedInside);
    EXPECT_TRUE(glm::all(glm::lessThan(inside.position, glm::vec3(4, 2, 8))));
    EXPECT_TRUE(glm::all(glm::greaterThan(inside.position, glm::vec3(0))));
}

GltfBuilder sceneWithCameras() {
    GltfBuilder b;
    const int mesh = b.addTriangleMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    b.json()["cameras"] = {
        {{"type", "orthographic"},
         {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"zfar", 10}, {"znear", 0.1}}}},
        {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}, {"aspectRatio", 1.5}}}},
        {{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}}}}};
    const double s = std::sqrt(0.5);
    b.addScene({b.addNode({{"mesh", mesh}}), b.addNode({{"camera", 0}}),
                b.addNode({{"camera", 1}, {"translation", {0, 0, 5}}}),
                b.addNode({{"camera", 2}, {"translation", {7, 0, 0}}, {"rotation", {0, s, 0, s}}})});
    return b;
}

TEST(SceneCamera, TheFirstPerspectiveCameraOfTheSceneIsUsed) {
    const Scene scene = loadBuilt(sceneWithCameras());
    EXPECT_TRUE(scene.camera.fromFile);
    EXPECT_EQ(scene.camera.gltfCamera, 1);
    EXPECT_EQ(scene.camera.gltfNode, 2);
    EXPECT_EQ(scene.camera.position, glm::vec3(0, 0, 5));
    const glm::vec3 forward = glm::normalize(scene.camera.target - scene.camera.position);
    EXPECT_NEAR(forward.z, -1.0f, 1e-6f);
    EXPECT_FLOAT_EQ(scene.camera.fovYRadians, 0.5f);
    EXPECT_FLOAT_EQ(scene.camera.aspectRatio, 1.5f);
    bool warned = false;
    for (const std::string& w : scene.warnings)
        warned |= w.find("node 1, camera 0: type \"orthographic\" is not supported") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(SceneCamera, CameraIndexPicksAnotherCamera) {
    LoadOptions options;
    options.cameraIndex = 2;
    const Scene scene = loadBuilt(sceneWithCameras(), options);
    EXPECT_EQ(scene.camera.gltfCamera, 2);
    EXPECT_EQ(scene.camera.position, glm::vec3(7, 0, 0));
    // Turned 90 degrees about +y, the camera's -z looks along -x.
    const glm::vec3 forward = glm::normalize(scene.camera.target - scene.camera.position);
    EXPECT_NEAR(forward.x, -1.0f, 1e-6f);
    EXPECT_FLOAT_EQ(scene.camera.fovYRadians, 0.7f);
    options.cameraIndex = 0;
    EXPECT_NE(loadError(sceneWithCameras(), options).find("--camera-index 0: camera 0 is orthographic"),
              std::string::npos);
}

TEST(SceneCamera, OverridesApplyToFileAndDefaultCameras) {
    LoadOptions options;
    options.lookFrom = glm::vec3(1, 2, 3);
    options.lookAt = glm::vec3(0, 2, 0);
    options.up = glm::vec3(0, 0, 2);
    options.fovDegrees = 90.0f;
    const Scene scene = loadBuilt(sceneWithCameras(), options);
    EXPECT_TRUE(scene.camera.fromFile);
    EXPECT_TRUE(scene.camera.overridden);
    EXPECT_EQ(scene.camera.position, glm::vec3(1, 2, 3));
    EXPECT_EQ(scene.camera.target, glm::vec3(0, 2, 0));
    EXPECT_EQ(scene.camera.up, glm::vec3(0, 0, 1));
    EXPECT_FLOAT_EQ(scene.camera.fovYRadians, glm::radians(90.0f));
    Camera framed = frameBounds(glm::vec3(0), glm::vec3(1), 1.0f);
    const glm::vec3 target = framed.target;
    EXPECT_EQ(applyCameraOverrides(framed, {glm::vec3(5, 5, 5), std::nullopt, std::nullopt, std::nullopt}),
              "");
    EXPECT_EQ(framed.target, target) << "only what is given changes";
}

TEST(SceneCamera, DegenerateOverridesAreNamed) {
    Camera c = frameBounds(glm::vec3(0), glm::vec3(1), 1.0f);
    const Camera before = c;
    EXPECT_NE(applyCameraOverrides(c, {glm::vec3(1), glm::vec3(1), std::nullopt, std::nullopt})
                  .find("--look-from and --look-at give the same point"),
              std::string::npos);
    EXPECT_NE(applyCameraOverrides(c, {glm::vec3(0, 5, 0), glm::vec3(0), std::nullopt, std::nullopt})
                  .find("--up 0.000000,1.000000,0.000000 is parallel"),
              std::string::npos);
    EXPECT_NE(applyCameraOverrides(c, {std::nullopt, std::nullopt, std::nullopt, 180.0f}).find("--fov 180"),
              std::string::npos);
    EXPECT_NE(applyCameraOverrides(c, {std::nullopt, std::nullopt, glm::vec3(0), std::nullopt})
                  .find("--up must not be zero"),
              std::string::npos);
    EXPECT_EQ(c.position, before.position) << "a refused override changes nothing";
    LoadOptions options;
    options.fovDegrees = -1.0f;
    EXPECT_NE(loadError(sceneWithCameras(), options).find("built.gltf: --fov -1"), std::string::npos);
}

}  // namespace
}  // namespace rt::scene
