// Default framing, interiors, glTF cameras and the command-line overrides.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

// Scenes made of quads, for the default camera's choice between framing from outside and standing
// inside. Each quad is two triangles wound counter-clockwise seen from the side `normal` points to.
struct QuadScene {
    Scene scene;
    void quad(const glm::vec3& corner, const glm::vec3& u, const glm::vec3& v, bool flip = false) {
        glm::vec3 n = glm::normalize(glm::cross(u, v));
        const auto base = static_cast<uint32_t>(scene.positions.size());
        scene.positions.insert(scene.positions.end(), {corner, corner + u, corner + u + v, corner + v});
        if (flip) n = -n;
        scene.normals.insert(scene.normals.end(), 4, n);
        scene.texcoords.insert(scene.texcoords.end(), 4, glm::vec2(0.0f));
        if (flip) {
            scene.triangles.push_back({base, base + 2, base + 1});
            scene.triangles.push_back({base, base + 3, base + 2});
        } else {
            scene.triangles.push_back({base, base + 1, base + 2});
            scene.triangles.push_back({base, base + 2, base + 3});
        }
        scene.triangleMaterials.insert(scene.triangleMaterials.end(), 2, 0);
    }
    // The six faces of [lo, hi], facing in (a room) or out (a box); `skip` names faces to leave out:
    // "-x", "+x", "-y", "+y", "-z", "+z".
    void box(const glm::vec3& lo, const glm::vec3& hi, bool inward, const std::string& skip = "") {
        const glm::vec3 e = hi - lo;
        const glm::vec3 x(e.x, 0, 0), y(0, e.y, 0), z(0, 0, e.z);
        auto face = [&](const char* name, const glm::vec3& corner, const glm::vec3& u, const glm::vec3& v) {
            if (skip.find(name) == std::string::npos) quad(corner, u, v, inward);  // u x v points out
        };
        face("-x", lo, z, y);
        face("+x", lo + x, y, z);
        face("-y", lo, x, z);
        face("+y", lo + y, z, x);
        face("-z", lo, y, x);
        face("+z", lo + z, x, y);
    }
    Scene& finish() {
        scene.boundsMin = glm::vec3(std::numeric_limits<float>::max());
        scene.boundsMax = glm::vec3(std::numeric_limits<float>::lowest());
        for (const glm::vec3& p : scene.positions) {
            scene.boundsMin = glm::min(scene.boundsMin, p);
            scene.boundsMax = glm::max(scene.boundsMax, p);
        }
        scene.materials.emplace_back();
        return scene;
    }
};

bool strictlyInside(const glm::vec3& p, const glm::vec3& lo, const glm::vec3& hi) {
    return glm::all(glm::greaterThan(p, lo)) && glm::all(glm::lessThan(p, hi));
}

void expectFramedFromOutside(const Scene& s) {
    const Camera c = defaultCamera(s, 4.0f / 3.0f);
    EXPECT_FALSE(c.framedInside);
    EXPECT_FALSE(strictlyInside(c.position, s.boundsMin, s.boundsMax));
    EXPECT_EQ(c.target, 0.5f * (s.boundsMin + s.boundsMax));
    EXPECT_FALSE(looksLikeInterior(s));
}

TEST(SceneCamera, ARoomWithATableAtItsCentreIsSeenFromBesideTheTable) {
    QuadScene q;
    q.box(glm::vec3(0), glm::vec3(10, 3, 6), /* inward = */ true);
    const glm::vec3 tableLo(3, 1, 2), tableHi(7, 2, 4);  // around the centre (5, 1.5, 3)
    q.box(tableLo, tableHi, /* inward = */ false);
    const Scene& s = q.finish();
    const Camera c = defaultCamera(s, 1.0f);
    EXPECT_TRUE(c.framedInside);
    EXPECT_TRUE(strictlyInside(c.position, s.boundsMin, s.boundsMax));
    EXPECT_FALSE(strictlyInside(c.position, tableLo, tableHi));
    EXPECT_FLOAT_EQ(c.position.x, 7.5f) << "halfway to the +x end of the long axis";
    EXPECT_LT(c.target.x, 1.0f) << "looking at the far end";
    EXPECT_FLOAT_EQ(c.target.y, c.position.y);
}

TEST(SceneCamera, AnOpenBoardOfPanelsFacingForwardIsFramedFromOutside) {
    // Nine panels at z = 0 facing +z and a shelf under them reaching to z = 1: the centre of the box
    // lies in front of the panels, which face it (what the old inward-normal test took for a room).
    QuadScene q;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) q.quad(glm::vec3(1.1f * i, 1.1f * j, 0), {1, 0, 0}, {0, 1, 0});
    q.quad(glm::vec3(0, -0.1f, 0), {0, 0, 1}, {3.2f, 0, 0});  // the shelf, facing +y
    expectFramedFromOutside(q.finish());
}

TEST(SceneCamera, AStageSetIsFramedFromOutsideAndARoomWithAWallMissingFromInside) {
    // Floor, back and side walls, open at the front and the top: rays from its centre meet surfaces
    // facing it in most directions (khronos/EmissiveStrengthTest's backdrop), but the front view shows
    // the inside, as a viewer would.
    QuadScene stage;
    stage.box(glm::vec3(-8, -2, -2), glm::vec3(8, 4, 2), /* inward = */ true, "+y +z");
    expectFramedFromOutside(stage.finish());
    // A room without its -x wall (as ../shared/scenes/sampleroom): from the front one sees the backs of
    // its walls, so the camera stands inside.
    QuadScene room;
    room.box(glm::vec3(-7.5f, 0, -7.5f), glm::vec3(7.5f, 7.5f, 7.5f), /* inward = */ true, "-x");
    const Scene& s = room.finish();
    const Camera c = defaultCamera(s, 1.0f);
    EXPECT_TRUE(c.framedInside);
    EXPECT_TRUE(strictlyInside(c.position, s.boundsMin, s.boundsMax));
}

TEST(SceneCamera, ARoomOpenTowardsTheDefaultViewIsFramedThroughItsOpening) {
    QuadScene room;
    room.box(glm::vec3(0), glm::vec3(4, 3, 4), /* inward = */ true, "+z");
    expectFramedFromOutside(room.finish());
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
