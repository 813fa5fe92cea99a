// What a file holds that is loaded but not rendered as the file means it: one warning per object,
// naming it (skins, animations, morph targets, orthographic cameras, material variants, and each
// extension used but ignored); and no warning for the extensions that are rendered.

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/scene/gltf_loader.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

using nlohmann::json;
using rt::test::GltfBuilder;
using rt::test::loadBuilt;

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

size_t warningsWith(const Scene& s, const std::string& text) {
    size_t count = 0;
    for (const std::string& w : s.warnings) count += w.find(text) != std::string::npos;
    return count;
}

std::string allWarnings(const Scene& s) {
    std::string text;
    for (const std::string& w : s.warnings) text += w + "\n";
    return text;
}

GltfBuilder triangleScene() {
    GltfBuilder b;
    b.addScene({b.addNode({{"mesh", b.addTriangleMesh(kTriangle)}})});
    return b;
}

TEST(GltfLoaderUnrendered, ASkinShowsItsBindPoseAndSaysSo) {
    GltfBuilder b = triangleScene();
    const int joint = b.addNode({{"translation", {0, 1, 0}}});
    b.json()["skins"] = {{{"joints", {joint}}}};
    b.json()["nodes"][0]["skin"] = 0;
    b.json()["scenes"][0]["nodes"].push_back(joint);
    const Scene scene = loadBuilt(b);
    EXPECT_EQ(warningsWith(scene, "built.gltf: node 0, skin 0: the skin is not evaluated: mesh 0 is shown in "
                                  "its bind pose, placed by the node's transform"),
              1u)
        << allWarnings(scene);
    EXPECT_EQ(scene.positions[scene.triangles[0].y], glm::vec3(1, 0, 0)) << "vertices as stored";
}

TEST(GltfLoaderUnrendered, EachAnimationIsNamedAsNotPlayed) {
    GltfBuilder b = triangleScene();
    const int times = b.addAccessor(b.addBufferView(b.addBytes(std::vector<float>{0, 1}.data(), 8), 8),
                                    rt::test::kFloat, 2, "SCALAR");
    const int moves = b.addVec3({{0, 0, 0}, {0, 0, 5}});
    const json sampler = {{"input", times}, {"output", moves}};
    const json channel = {{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}};
    b.json()["animations"] = {{{"name", "Walk"}, {"samplers", {sampler}}, {"channels", {channel}}},
                              {{"samplers", {sampler}}, {"channels", {channel}}}};
    const Scene scene = loadBuilt(b);
    EXPECT_EQ(warningsWith(scene, "animation 0: \"Walk\" is not played; nodes keep their static transforms"),
              1u)
        << allWarnings(scene);
    EXPECT_EQ(warningsWith(scene, "animation 1: is not played"), 1u) << allWarnings(scene);
    EXPECT_EQ(scene.boundsMax.z, 0.0f) << "the static pose";
}

TEST(GltfLoaderUnrendered, MorphTargetsSayWhichWeightsAreShown) {
    GltfBuilder b;
    const int pos = b.addVec3(kTriangle);
    const int delta = b.addVec3({{0, 0, 2}, {0, 0, 2}, {0, 0, 2}});
    json prim = GltfBuilder::primitive({{"POSITION", pos}});
    prim["targets"] = {{{"POSITION", delta}}, {{"POSITION", delta}}};
    const int weighted = b.addMesh({prim});
    const int unweighted = b.addMesh({prim});
    b.json()["meshes"][weighted]["weights"] = {0.5, 0.25};
    // Two nodes at the mesh's weights (one warning for the mesh), one with its own, one unweighted mesh.
    b.addScene({b.addNode({{"mesh", weighted}}), b.addNode({{"mesh", weighted}}),
                b.addNode({{"mesh", weighted}, {"weights", {1.0, 0.0}}}), b.addNode({{"mesh", unweighted}})});
    const Scene scene = loadBuilt(b);
    EXPECT_EQ(warningsWith(scene, "built.gltf: mesh 0: morph targets are shown at the mesh's default weights "
                                  "(0.5, 0.25); animated weights are not applied"),
              1u)
        << allWarnings(scene);
    EXPECT_EQ(warningsWith(scene, "node 2, mesh 0: morph targets are shown at the node's weights (1, 0)"),
              1u);
    EXPECT_EQ(warningsWith(scene, "mesh 1: morph targets are shown at weight 0 (the mesh gives no default "
                                  "weights), so the base shape"),
              1u);
    EXPECT_EQ(warningsWith(scene, "morph targets"), 3u);
}

TEST(GltfLoaderUnrendered, AnOrthographicCameraNamesTheCameraUsedInstead) {
    GltfBuilder b = triangleScene();
    b.json()["cameras"] = {
        {{"type", "orthographic"},
         {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"zfar", 10}, {"znear", 0.1}}}},
        {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}};
    b.json()["scenes"][0]["nodes"].push_back(b.addNode({{"camera", 0}}));
    const Scene framed = loadBuilt(b);
    EXPECT_EQ(warningsWith(framed, "node 1, camera 0: type \"orthographic\" is not supported; the default "
                                   "camera framing the bounds is used instead"),
              1u)
        << allWarnings(framed);
    b.json()["scenes"][0]["nodes"].push_back(b.addNode({{"camera", 1}, {"translation", {0, 0, 5}}}));
    const Scene placed = loadBuilt(b);
    EXPECT_EQ(warningsWith(placed, "node 1, camera 0: type \"orthographic\" is not supported; glTF camera 1 "
                                   "(node 2) is used instead"),
              1u)
        << allWarnings(placed);
    EXPECT_EQ(warningsWith(placed, "orthographic"), 1u) << "one warning per camera, not one per search";
}

TEST(GltfLoaderUnrendered, MaterialVariantsShowTheDefaultMaterials) {
    GltfBuilder b = triangleScene();
    b.addMaterial({{"name", "red"}});
    b.json()["extensionsUsed"] = {"KHR_materials_variants"};
    b.json()["extensions"]["KHR_materials_variants"]["variants"] = {{{"name", "Midnight"}},
                                                                    {{"name", "Beach"}}};
    b.json()["meshes"][0]["primitives"][0]["extensions"]["KHR_materials_variants"]["mappings"] = {
        {{"material", 0}, {"variants", {0}}}};
    const Scene scene = loadBuilt(b);
    EXPECT_EQ(warningsWith(scene, "built.gltf: KHR_materials_variants: 2 material variants (\"Midnight\", "
                                  "\"Beach\") cannot be chosen; every primitive shows its default material"),
              1u)
        << allWarnings(scene);
    EXPECT_EQ(warningsWith(scene, "KHR_materials_variants"), 1u) << "not also in the ignored extensions";
}

TEST(GltfLoaderUnrendered, EachIgnoredExtensionGetsItsOwnWarningAndRenderedOnesNone) {
    GltfBuilder b = triangleScene();
    b.json()["extensionsUsed"] = {"KHR_materials_clearcoat",         "KHR_materials_sheen",
                                  "KHR_lights_punctual",             "KHR_mesh_quantization",
                                  "KHR_texture_transform",           "KHR_materials_unlit",
                                  "KHR_materials_emissive_strength", "KHR_materials_specular",
                                  "KHR_materials_transmission",      "KHR_materials_ior",
                                  "KHR_materials_volume"};
    const Scene scene = loadBuilt(b);
    EXPECT_EQ(warningsWith(scene, "built.gltf: extension KHR_materials_clearcoat: used by the file but not "
                                  "rendered; ignored"),
              1u)
        << allWarnings(scene);
    EXPECT_EQ(warningsWith(scene, "extension KHR_materials_sheen: used by the file but not rendered"), 1u);
    EXPECT_EQ(warningsWith(scene, "not rendered; ignored"), 2u) << allWarnings(scene);
    EXPECT_EQ(warningsWith(scene, "extensions used but ignored"), 0u) << "the old combined line is gone";
}

TEST(GltfLoaderUnrendered, RenderedExtensionsMayBeRequired) {
    for (const std::string& ext : supportedRequiredExtensions()) {
        SCOPED_TRACE(ext);
        GltfBuilder b = triangleScene();
        b.json()["extensionsUsed"] = {ext};
        b.json()["extensionsRequired"] = {ext};
        const Scene scene = loadBuilt(b);
        EXPECT_EQ(warningsWith(scene, ext), 0u) << allWarnings(scene);
    }
    const auto& supported = supportedRequiredExtensions();
    for (const char* ext : {"KHR_texture_transform", "KHR_materials_unlit", "KHR_materials_specular",
                            "KHR_materials_transmission", "KHR_materials_ior", "KHR_materials_volume"}) {
        EXPECT_NE(std::find(supported.begin(), supported.end(), ext), supported.end()) << ext;
    }
}

}  // namespace
}  // namespace rt::scene
