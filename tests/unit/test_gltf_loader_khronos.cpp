// The Khronos sample models in ../shared/scenes/khronos (each folder's README says what a correct
// rendering shows): each loads with exactly the warnings listed here, each for the reason given, and
// the default camera, whether or not the file brings its own, sees each model from outside.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/scene/camera.h"
#include "engine/scene/gltf_loader.h"
#include "engine/scene/scene_validation.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

using rt::test::sharedScene;

struct ExpectedWarning {
    const char* part;  // a substring that names it
    const char* why;
    int count = 1;     // how many warnings contain `part`
};

struct KhronosModel {
    const char* path;
    bool fileCamera;  // the file places a perspective camera
    std::vector<ExpectedWarning> warnings;
};

// Lit only by the default environment: the file has neither an emissive material nor a punctual light.
constexpr const char* kDefaultEnvironment =
    "no emissive triangle and no punctual light; a constant white environment (radiance 1) lights it";
constexpr const char* kUnlit = "neither emitters nor punctual lights: the README's views assume an IBL";

const std::vector<KhronosModel>& khronosModels() {
    static const std::vector<KhronosModel> models = {
        {"khronos/AlphaBlendModeTest/AlphaBlendModeTest.gltf", false, {{kDefaultEnvironment, kUnlit}}},
        // The cubes glow (KHR_materials_emissive_strength) and light the backdrop: no default light.
        {"khronos/EmissiveStrengthTest/EmissiveStrengthTest.gltf", false, {}},
        // A spot and a point light (KHR_lights_punctual) inside the lamp.
        {"khronos/LightsPunctualLamp/LightsPunctualLamp.gltf", false, {}},
        {"khronos/MetalRoughSpheresNoTextures/MetalRoughSpheresNoTextures.gltf",
         false,
         {// Each of the 98 UV spheres has two zero-area triangles where its rows meet at a pole: the
          // first four primitives are named, the rest summed up in one line.
          {"zero-area triangles dropped", "degenerate triangles at the spheres' poles", 4},
          {"94 more primitives with zero-area triangles (not listed)", "the summary of the other 94"},
          {kDefaultEnvironment, kUnlit}}},
        {"khronos/MultiUVTest/MultiUVTest.gltf",
         true,
         // Its one cube is emissive (through TEXCOORD_1), but a convex emitter lights none of its own
         // surfaces, so the default environment is added all the same.
         {{"the emitters are too weak to light the scene", "a convex emissive cube is its only light"}}},
        {"khronos/SpecularTest/SpecularTest.gltf", false, {{kDefaultEnvironment, kUnlit}}},
        {"khronos/TextureTransformTest/TextureTransformTest.gltf", false, {{kDefaultEnvironment, kUnlit}}},
        {"khronos/TransmissionTest/TransmissionTest.gltf",
         true,
         // Its labels are emissive but too weak to light the spheres (0.020 of the default environment's
         // irradiance, threshold 0.04), so the default environment is added, as a glTF viewer shows it;
         // KHR_xmp is metadata (authoring information), nothing to render.
         {{"the emitters are too weak to light the scene", "emissive labels, not lights"},
          {"extension KHR_xmp: used by the file but not rendered; ignored", "metadata only"}}},
        {"khronos/VertexColorTest/VertexColorTest.gltf", false, {{kDefaultEnvironment, kUnlit}}},
    };
    return models;
}

// Loaded once for both tests: two of the models decode several megabytes of JPEG and PNG.
const std::vector<Scene>& loadedModels() {
    static const std::vector<Scene> scenes = [] {
        std::vector<Scene> out;
        for (const KhronosModel& model : khronosModels()) out.push_back(loadScene(sharedScene(model.path)));
        return out;
    }();
    return scenes;
}

int countContaining(const std::vector<std::string>& warnings, const std::string& part) {
    int n = 0;
    for (const std::string& w : warnings) n += w.find(part) != std::string::npos;
    return n;
}

TEST(GltfLoaderKhronos, EachLoadsWithExactlyTheExpectedWarnings) {
    for (size_t i = 0; i < khronosModels().size(); ++i) {
        const KhronosModel& model = khronosModels()[i];
        const Scene& scene = loadedModels()[i];
        SCOPED_TRACE(model.path);
        EXPECT_TRUE(findSceneProblems(scene).empty());
        size_t expected = 0;
        for (const ExpectedWarning& w : model.warnings) {
            EXPECT_EQ(countContaining(scene.warnings, w.part), w.count) << w.part << " (" << w.why << ")";
            expected += static_cast<size_t>(w.count);
        }
        EXPECT_EQ(scene.warnings.size(), expected);
        for (const std::string& w : scene.warnings) {
            bool listed = false;
            for (const ExpectedWarning& e : model.warnings) listed |= w.find(e.part) != std::string::npos;
            EXPECT_TRUE(listed) << "unexpected: " << w;
        }
    }
}

TEST(GltfLoaderKhronos, TheDefaultCameraSeesEachModelFromOutside) {
    for (size_t i = 0; i < khronosModels().size(); ++i) {
        const KhronosModel& model = khronosModels()[i];
        const Scene& scene = loadedModels()[i];
        SCOPED_TRACE(model.path);
        EXPECT_EQ(scene.camera.fromFile, model.fileCamera);
        // The file's camera set aside: what a file without one would get (the boards, stage sets and
        // rows of spheres here are all objects to be seen from the front, none a room).
        const Camera c = defaultCamera(scene, 16.0f / 9.0f);
        const glm::vec3 centre = 0.5f * (scene.boundsMin + scene.boundsMax);
        EXPECT_FALSE(c.framedInside);
        EXPECT_EQ(c.target, centre);
        const bool inside = glm::all(glm::greaterThanEqual(c.position, scene.boundsMin)) &&
                            glm::all(glm::lessThanEqual(c.position, scene.boundsMax));
        EXPECT_FALSE(inside) << "at " << c.position.x << ", " << c.position.y << ", " << c.position.z;
        EXPECT_GT(c.position.z, scene.boundsMax.z) << "from the front (+z), as glTF viewers do";
        if (!model.fileCamera) {
            EXPECT_EQ(scene.camera.position, defaultCamera(scene, 1.0f).position)
                << "the loader's camera is the default one (LoadOptions::aspect 1)";
        }
    }
}

}  // namespace
}  // namespace rt::scene
