// Geometry from fixtures built in code: transforms, winding, instancing, primitive modes, index and
// attribute encodings, sparse accessors, morph targets, and the dropping policies.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "engine/scene/gltf_loader.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

using nlohmann::json;
using rt::test::GltfBuilder;
using rt::test::loadBuilt;
using rt::test::loadError;

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

void expectNear(const glm::vec3& got, const glm::vec3& want, float tolerance = 1e-5f) {
    EXPECT_NEAR(got.x, want.x, tolerance);
    EXPECT_NEAR(got.y, want.y, tolerance);
    EXPECT_NEAR(got.z, want.z, tolerance);
}

glm::vec3 corner(const Scene& s, size_t triangle, int c) {
    return s.positions[s.triangles[triangle][c]];
}

glm::vec3 geometricNormal(const Scene& s, size_t t) {
    return glm::normalize(glm::cross(corner(s, t, 1) - corner(s, t, 0), corner(s, t, 2) - corner(s, t, 0)));
}

bool hasWarning(const Scene& s, const std::string& text) {
    for (const std::string& w : s.warnings) {
        if (w.find(text) != std::string::npos) return true;
    }
    return false;
}

GltfBuilder oneTriangleUnder(const json& node) {
    GltfBuilder b;
    json n = node;
    n["mesh"] = b.addTriangleMesh(kTriangle);
    b.addScene({b.addNode(n)});
    return b;
}

TEST(GltfLoaderGeometry, TrsParentAndMatrixChildCompose) {
    GltfBuilder b;
    const int mesh = b.addTriangleMesh(kTriangle);
    const double s = std::sqrt(0.5);
    // Child: matrix translating +x (column-major, translation in elements 12..14).
    const int child =
        b.addNode({{"mesh", mesh}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1}}});
    // Parent: T(1,2,3) * R(90 deg about z) * S(2).
    const int parent = b.addNode({{"children", {child}},
                                  {"translation", {1, 2, 3}},
                                  {"rotation", {0, 0, s, s}},
                                  {"scale", {2, 2, 2}}});
    b.addScene({parent});
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.triangles.size(), 1u);
    expectNear(corner(scene, 0, 0), {1, 4, 3});
    expectNear(corner(scene, 0, 1), {1, 6, 3});
    expectNear(corner(scene, 0, 2), {-1, 4, 3});
    expectNear(scene.normals[scene.triangles[0].x], {0, 0, 1});
    expectNear(scene.boundsMin, {-1, 4, 3});
    expectNear(scene.boundsMax, {1, 6, 3});
}

TEST(GltfLoaderGeometry, NegativeDeterminantFlipsTheWinding) {
    for (const json& scale : {json{-1, 1, 1}, json{1, 1, -1}, json{-1, -1, -1}}) {
        SCOPED_TRACE(scale.dump());
        const Scene scene = loadBuilt(oneTriangleUnder({{"scale", scale}}));
        ASSERT_EQ(scene.triangles.size(), 1u);
        const glm::vec3 shading = scene.normals[scene.triangles[0].x];
        EXPECT_GT(glm::dot(geometricNormal(scene, 0), shading), 0.999f);
        // The shading normal follows the mirror: z flips only when z is scaled by -1.
        EXPECT_NEAR(shading.z, scale[2].get<double>(), 1e-6);
    }
}

TEST(GltfLoaderGeometry, AMeshUsedByThreeNodesIsInstancedThreeTimes) {
    GltfBuilder b;
    const int mesh = b.addTriangleMesh(kTriangle);
    std::vector<int> roots;
    for (int i = 0; i < 3; ++i)
        roots.push_back(b.addNode({{"mesh", mesh}, {"translation", {10.0 * i, 0, 0}}}));
    b.addScene(roots);
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.triangles.size(), 3u);
    EXPECT_EQ(scene.stats.meshCount, 1u);
    EXPECT_EQ(scene.stats.meshInstanceCount, 3u);
    for (size_t i = 0; i < 3; ++i) expectNear(corner(scene, i, 1), {10.0f * i + 1, 0, 0});
}

TEST(GltfLoaderGeometry, StripsAndFansBecomeConsistentlyWoundTriangles) {
    // Five vertices of a zig-zag in the z = 0 plane.
    const std::vector<glm::vec3> zigzag = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {2, 0, 0}};
    const std::vector<glm::vec3> fanRing = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 1, 0}};
    for (int mode : {5, 6}) {
        SCOPED_TRACE(mode);
        GltfBuilder b;
        const int pos = b.addVec3(mode == 5 ? zigzag : fanRing);
        b.addScene(
            {b.addNode({{"mesh", b.addMesh({GltfBuilder::primitive({{"POSITION", pos}}, -1, -1, mode)})}})});
        const Scene scene = loadBuilt(b);
        ASSERT_EQ(scene.triangles.size(), 3u);
        const float side = geometricNormal(scene, 0).z;
        for (size_t t = 0; t < 3; ++t) EXPECT_NEAR(geometricNormal(scene, t).z, side, 1e-6f);
        if (mode == 6) {
            for (size_t t = 0; t < 3; ++t)
                expectNear(corner(scene, t, 2), {0, 0, 0});  // every fan triangle has v0
        }
    }
}

TEST(GltfLoaderGeometry, PointsAndLinesAreSkippedWithAWarning) {
    GltfBuilder b;
    const int pos = b.addVec3(kTriangle);
    const int mesh = b.addMesh({GltfBuilder::primitive({{"POSITION", pos}}, -1, -1, 0),
                                GltfBuilder::primitive({{"POSITION", pos}}, -1, -1, 1),
                                GltfBuilder::primitive({{"POSITION", pos}})});
    b.addScene({b.addNode({{"mesh", mesh}})});
    const Scene scene = loadBuilt(b);
    EXPECT_EQ(scene.triangles.size(), 1u);
    EXPECT_TRUE(hasWarning(scene, "mesh 0, primitive 0: mode POINTS is not rendered"));
    EXPECT_TRUE(hasWarning(scene, "mesh 0, primitive 1: mode LINES is not rendered"));
}

TEST(GltfLoaderGeometry, EveryIndexTypeAndNonIndexedGiveTheSameQuad) {
    const std::vector<glm::vec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const std::vector<uint32_t> indices = {0, 1, 2, 0, 2, 3};
    std::vector<std::vector<glm::vec3>> results;
    for (int type : {rt::test::kUnsignedByte, rt::test::kUnsignedShort, rt::test::kUnsignedInt, 0}) {
        SCOPED_TRACE(type);
        GltfBuilder b;
        int mesh;
        if (type == 0) {
            mesh = b.addTriangleMesh({quad[0], quad[1], quad[2], quad[0], quad[2], quad[3]});
        } else {
            const int pos = b.addVec3(quad);
            mesh = b.addMesh({GltfBuilder::primitive({{"POSITION", pos}}, b.addIndices(indices, type))});
        }
        b.addScene({b.addNode({{"mesh", mesh}})});
        const Scene scene = loadBuilt(b);
        ASSERT_EQ(scene.triangles.size(), 2u);
        std::vector<glm::vec3> corners;
        for (size_t t = 0; t < 2; ++t) {
            for (int c = 0; c < 3; ++c) corners.push_back(corner(scene, t, c));
        }
        results.push_back(corners);
    }
    for (const auto& r : results) EXPECT_EQ(r, results.front());
}

TEST(GltfLoaderGeometry, SparseAccessorsPatchDenseDataAndZeros) {
    GltfBuilder b;
    const int base = b.addVec3({{0, 0, 0}, {1, 0, 0}, {9, 9, 9}});
    const uint16_t sparseIndex = 2;
    const glm::vec3 value(0, 1, 0);
    const int indexView = b.addBufferView(b.addBytes(&sparseIndex, 2), 2);
    const int valueView = b.addBufferView(b.addBytes(&value, 12), 12);
    const json sparse = {
        {"count", 1},
        {"indices", {{"bufferView", indexView}, {"componentType", rt::test::kUnsignedShort}}},
        {"values", {{"bufferView", valueView}}}};
    b.json()["accessors"][base]["sparse"] = sparse;
    // A second accessor with no bufferView at all: zeros with one patched vertex, as a morph target would be.
    const int zeros = b.addAccessor(-1, rt::test::kFloat, 3, "VEC3");
    b.json()["accessors"][zeros]["sparse"] = sparse;
    const int meshA = b.addMesh({GltfBuilder::primitive({{"POSITION", base}})});
    const int pos2 = b.addVec3({{0, 0, 5}, {1, 0, 5}, {0, 0, 5}});
    json target = {{"POSITION", zeros}};
    json prim = GltfBuilder::primitive({{"POSITION", pos2}});
    prim["targets"] = {target};
    const int meshB = b.addMesh({prim});
    b.json()["meshes"][meshB]["weights"] = {1.0};
    b.addScene({b.addNode({{"mesh", meshA}}), b.addNode({{"mesh", meshB}})});
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.triangles.size(), 2u);
    expectNear(corner(scene, 0, 2), {0, 1, 0});
    expectNear(corner(scene, 1, 2), {0, 1, 5});
}

TEST(GltfLoaderGeometry, NormalizedIntegerAttributesAreScaled) {
    GltfBuilder b;
    const int pos = b.addVec3(kTriangle);
    const uint8_t uv[] = {0, 0, 255, 0, 0, 255};
    const int uvAccessor =
        b.addAccessor(b.addBufferView(b.addBytes(uv, 6), 6), rt::test::kUnsignedByte, 3, "VEC2", 0, true);
    const int8_t normals[] = {0, 0, 127, 0, 0, 0, 127, 0, 0, 0, -128, 0};  // 4-byte aligned elements
    const int nAccessor =
        b.addAccessor(b.addBufferView(b.addBytes(normals, 12), 12, 4), rt::test::kByte, 3, "VEC3", 0, true);
    const int16_t shortPos[] = {0, 0, 0, 0, 32767, 0, 0, 0, 0, 32767, 0, 0};
    const int qAccessor =
        b.addAccessor(b.addBufferView(b.addBytes(shortPos, 24), 24, 8), rt::test::kShort, 3, "VEC3", 0, true);
    const int mesh = b.addMesh(
        {GltfBuilder::primitive({{"POSITION", pos}, {"TEXCOORD_0", uvAccessor}, {"NORMAL", nAccessor}}),
         GltfBuilder::primitive({{"POSITION", qAccessor}, {"NORMAL", nAccessor}})});
    b.json()["extensionsUsed"] = {"KHR_mesh_quantization"};
    b.json()["extensionsRequired"] = {"KHR_mesh_quantization"};
    b.addScene({b.addNode({{"mesh", mesh}})});
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.triangles.size(), 2u);
    const glm::uvec3 t = scene.triangles[0];
    EXPECT_EQ(scene.texcoords[t.y], glm::vec2(1, 0));
    EXPECT_EQ(scene.texcoords[t.z], glm::vec2(0, 1));
    EXPECT_EQ(scene.normals[t.x], glm::vec3(0, 0, 1));
    EXPECT_EQ(scene.normals[t.z], glm::vec3(0, 0, -1));  // -128 / 127 clamps to -1
    expectNear(corner(scene, 1, 1), {1, 0, 0});
    expectNear(corner(scene, 1, 2), {0, 1, 0});
}

TEST(GltfLoaderGeometry, InterleavedAttributesHonourByteStride) {
    struct Vertex {
        glm::vec3 position;
        glm::vec3 normal;
        glm::vec2 uv;
    };
    const Vertex vertices[] = {{{0, 0, 0}, {0, 0, 1}, {0.25f, 0.5f}},
                               {{2, 0, 0}, {0, 0, 1}, {0.75f, 0.5f}},
                               {{0, 2, 0}, {0, 0, 1}, {0.25f, 1.0f}}};
    GltfBuilder b;
    const int view = b.addBufferView(b.addBytes(vertices, sizeof vertices), sizeof vertices, sizeof(Vertex));
    const int pos = b.addAccessor(view, rt::test::kFloat, 3, "VEC3", 0);
    const int nrm = b.addAccessor(view, rt::test::kFloat, 3, "VEC3", 12);
    const int uv = b.addAccessor(view, rt::test::kFloat, 3, "VEC2", 24);
    b.addScene({b.addNode({{"mesh", b.addMesh({GltfBuilder::primitive(
                                        {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}})})}})});
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.triangles.size(), 1u);
    const glm::uvec3 t = scene.triangles[0];
    expectNear(scene.positions[t.y], {2, 0, 0});
    expectNear(scene.positions[t.z], {0, 2, 0});
    EXPECT_EQ(scene.texcoords[t.y], glm::vec2(0.75f, 0.5f));
    EXPECT_EQ(scene.texcoords[t.z], glm::vec2(0.25f, 1.0f));
    EXPECT_EQ(scene.normals[t.x], glm::vec3(0, 0, 1));
}

TEST(GltfLoaderGeometry, MissingNormalsBecomeFlatFaceNormals) {
    GltfBuilder b;
    // A folded quad sharing an edge: flat shading must not average across the fold.
    const int mesh = b.addTriangleMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 1, 2, 0, 3, 1});
    b.addScene({b.addNode({{"mesh", mesh}})});
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.triangles.size(), 2u);
    EXPECT_EQ(scene.positions.size(), 6u);
    for (size_t t = 0; t < 2; ++t) {
        for (int c = 0; c < 3; ++c)
            expectNear(scene.normals[scene.triangles[t][c]], geometricNormal(scene, t));
    }
}

TEST(GltfLoaderGeometry, GivenNormalsFollowTheNodeRotation) {
    GltfBuilder b;
    const int pos = b.addVec3(kTriangle);
    const int nrm = b.addVec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
    const double s = std::sqrt(0.5);
    const int mesh = b.addMesh({GltfBuilder::primitive({{"POSITION", pos}, {"NORMAL", nrm}})});
    // 90 degrees about +x takes +z to -y; non-uniform scale must not tilt the normal of a z = 0 plane.
    b.addScene({b.addNode({{"mesh", mesh}, {"rotation", {s, 0, 0, s}}, {"scale", {3, 1, 1}}})});
    const Scene scene = loadBuilt(b);
    for (const glm::vec3& n : scene.normals) expectNear(n, {0, -1, 0});
}

TEST(GltfLoaderGeometry, MorphTargetsApplyTheNodeWeightsElseTheMeshWeights) {
    GltfBuilder b;
    const int pos = b.addVec3(kTriangle);
    const int delta = b.addVec3({{0, 0, 2}, {0, 0, 2}, {0, 0, 2}});
    json prim = GltfBuilder::primitive({{"POSITION", pos}});
    prim["targets"] = {{{"POSITION", delta}}};
    const int mesh = b.addMesh({prim});
    b.json()["meshes"][mesh]["weights"] = {0.5};
    b.addScene({b.addNode({{"mesh", mesh}}), b.addNode({{"mesh", mesh}, {"weights", {1.0}}})});
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.triangles.size(), 2u);
    EXPECT_NEAR(corner(scene, 0, 0).z, 1.0f, 1e-6f);
    EXPECT_NEAR(corner(scene, 1, 0).z, 2.0f, 1e-6f);
}

TEST(GltfLoaderGeometry, VertexColoursAreReadInEveryAllowedEncoding) {
    GltfBuilder b;
    const int pos = b.addVec3(kTriangle);
    const int rgb = b.addVec3({{1, 0, 0}, {0, 1, 0}, {0, 0, 2}});  // 2 is beyond glTF's range: 1
    const uint8_t bytes[] = {255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0};
    const int rgba8 = b.addAccessor(b.addBufferView(b.addBytes(bytes, sizeof bytes), sizeof bytes),
                                    rt::test::kUnsignedByte, 3, "VEC4", 0, /* normalized = */ true);
    const uint16_t shorts[] = {65535, 0, 0, 65535, 0, 32768, 0, 65535, 0, 0, 65535, 0};
    const int rgba16 = b.addAccessor(b.addBufferView(b.addBytes(shorts, sizeof shorts), sizeof shorts),
                                     rt::test::kUnsignedShort, 3, "VEC4", 0, /* normalized = */ true);
    const int uv1 = b.addVec2({{0.25f, 0.5f}, {1, 0}, {0, 1}});
    // Primitive 0 has neither COLOR_0 nor TEXCOORD_1: white and (0, 0) stand in once others have them.
    const int mesh =
        b.addMesh({GltfBuilder::primitive({{"POSITION", pos}}),
                   GltfBuilder::primitive({{"POSITION", pos}, {"COLOR_0", rgb}, {"TEXCOORD_1", uv1}}),
                   GltfBuilder::primitive({{"POSITION", pos}, {"COLOR_0", rgba8}}),
                   GltfBuilder::primitive({{"POSITION", pos}, {"COLOR_0", rgba16}})});
    b.addScene({b.addNode({{"mesh", mesh}})});
    const Scene scene = loadBuilt(b);
    EXPECT_TRUE(scene.warnings.size() == 1) << "only the default-environment note";
    ASSERT_EQ(scene.triangles.size(), 4u);
    ASSERT_EQ(scene.colors.size(), scene.positions.size());
    ASSERT_EQ(scene.texcoords1.size(), scene.positions.size());
    auto colour = [&](size_t t, int c) { return scene.colors[scene.triangles[t][c]]; };
    for (int c = 0; c < 3; ++c) EXPECT_EQ(colour(0, c), glm::vec4(1.0f));
    EXPECT_EQ(colour(1, 0), glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(colour(1, 2), glm::vec4(0, 0, 1, 1));
    EXPECT_EQ(colour(2, 1), glm::vec4(0, 1, 0, 128 / 255.0f));
    EXPECT_EQ(colour(2, 2), glm::vec4(0, 0, 1, 0));
    EXPECT_EQ(colour(3, 1), glm::vec4(0, 32768 / 65535.0f, 0, 1));
    EXPECT_EQ(scene.texcoords1[scene.triangles[0].x], glm::vec2(0.0f));
    EXPECT_EQ(scene.texcoords1[scene.triangles[1].x], glm::vec2(0.25f, 0.5f));
    EXPECT_EQ(scene.texcoords1[scene.triangles[3].y], glm::vec2(0.0f));
}

TEST(GltfLoaderGeometry, ColoursInOtherEncodingsWarn) {
    GltfBuilder b;
    const int pos = b.addVec3(kTriangle);
    const uint8_t bytes[] = {255, 0, 0, 0, 0, 255, 0, 0, 0, 0, 51, 0};
    const int raw = b.addAccessor(b.addBufferView(b.addBytes(bytes, sizeof bytes), sizeof bytes, 4),
                                  rt::test::kUnsignedByte, 3, "VEC3");  // forgot "normalized"
    const int twoComponents = b.addVec2({{1, 1}, {1, 1}, {1, 1}});
    const int mesh = b.addMesh({GltfBuilder::primitive({{"POSITION", pos}, {"COLOR_0", raw}}),
                                GltfBuilder::primitive({{"POSITION", pos}, {"COLOR_0", twoComponents}})});
    b.addScene({b.addNode({{"mesh", mesh}})});
    const Scene scene = loadBuilt(b);
    EXPECT_TRUE(hasWarning(scene, "mesh 0, primitive 0, accessor 1: COLOR_0 of unsigned integers is not "
                                  "marked normalized; read as normalized"));
    EXPECT_TRUE(hasWarning(scene, "mesh 0, primitive 1, accessor 2: COLOR_0 must be VEC3 or VEC4"));
    ASSERT_EQ(scene.colors.size(), 6u);
    EXPECT_NEAR(scene.colors[scene.triangles[0].z].b, 0.2f, 1e-6f);
    EXPECT_EQ(scene.colors[scene.triangles[0].y], glm::vec4(0, 1, 0, 1));
    EXPECT_EQ(scene.colors[scene.triangles[1].x], glm::vec4(1.0f)) << "ignored: white";
    EXPECT_TRUE(loadBuilt(oneTriangleUnder(json::object())).colors.empty()) << "no colours, no array";
}

TEST(GltfLoaderGeometry, NanPositionsDropTheirTrianglesWithOneWarning) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    GltfBuilder b;
    const int mesh =
        b.addTriangleMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {nan, 0, 0}}, {0, 1, 2, 0, 3, 1, 3, 2, 1});
    b.addScene({b.addNode({{"mesh", mesh}})});
    const Scene scene = loadBuilt(b);
    EXPECT_EQ(scene.triangles.size(), 1u);
    EXPECT_EQ(scene.stats.droppedNonFiniteTriangles, 2u);
    EXPECT_EQ(scene.positions.size(), 3u) << "the NaN vertex must not reach the GPU";
    EXPECT_TRUE(hasWarning(
        scene,
        "built.gltf: mesh 0, primitive 0, accessor 0: 2 triangles dropped: a corner's POSITION is NaN"));
}

TEST(GltfLoaderGeometry, ZeroAreaTrianglesAreDroppedWithOneWarning) {
    GltfBuilder b;
    // A good triangle, a collinear one and one with a repeated index.
    const int mesh =
        b.addTriangleMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}}, {0, 1, 2, 0, 1, 3, 2, 2, 1});
    b.addScene({b.addNode({{"mesh", mesh}})});
    const Scene scene = loadBuilt(b);
    EXPECT_EQ(scene.triangles.size(), 1u);
    EXPECT_EQ(scene.stats.droppedDegenerateTriangles, 2u);
    EXPECT_EQ(scene.stats.sourceTriangleCount, 3u);
    EXPECT_TRUE(hasWarning(scene, "mesh 0, primitive 0, accessor 0: 2 zero-area triangles dropped"));
}

TEST(GltfLoaderGeometry, GltfGlbAndExternalBinLoadTheSameScene) {
    GltfBuilder b;
    const int mesh = b.addTriangleMesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {0, 1, 2, 0, 2, 3});
    b.addScene({b.addNode({{"mesh", mesh}, {"translation", {0, 0, -4}}})});
    rt::test::TempDir dir;
    b.writeGltf(dir / "embedded.gltf");
    b.writeGltfWithBin(dir / "external.gltf");
    b.writeGlb(dir / "binary.GLB");
    const Scene embedded = loadScene(dir / "embedded.gltf");
    for (const char* name : {"external.gltf", "binary.GLB"}) {
        SCOPED_TRACE(name);
        const Scene other = loadScene(dir / name);
        EXPECT_EQ(other.positions, embedded.positions);
        EXPECT_EQ(other.triangles, embedded.triangles);
        EXPECT_EQ(other.normals, embedded.normals);
    }
}

TEST(GltfLoaderGeometry, TheDefaultSceneOrSceneIndexChoosesWhatIsFlattened) {
    GltfBuilder b;
    const int one = b.addNode({{"mesh", b.addTriangleMesh(kTriangle)}});
    const int two = b.addNode(
        {{"mesh", b.addTriangleMesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {0, 1, 2, 0, 2, 3})}});
    b.addScene({one}, false);
    b.addScene({two}, true);
    EXPECT_EQ(loadBuilt(b).triangles.size(), 2u);
    LoadOptions options;
    options.sceneIndex = 0;
    const Scene first = loadBuilt(b, options);
    EXPECT_EQ(first.triangles.size(), 1u);
    EXPECT_EQ(first.gltfScene, 0);
}

TEST(GltfLoaderGeometry, AFileWithoutScenesShowsItsRootNodes) {
    GltfBuilder b;
    const int mesh = b.addTriangleMesh(kTriangle);
    const int child = b.addNode({{"mesh", mesh}});
    b.addNode({{"children", {child}}, {"translation", {0, 0, 1}}});
    b.addNode({{"mesh", mesh}});
    const Scene scene = loadBuilt(b);
    EXPECT_EQ(scene.triangles.size(), 2u);  // the child is reached once, through its parent
    EXPECT_TRUE(hasWarning(scene, "no scenes"));
}

TEST(GltfLoaderGeometry, APrimitiveSharingABigVertexAccessorCopiesOnlyWhatItUses) {
    GltfBuilder b;
    std::vector<glm::vec3> many(1000, glm::vec3(5.0f));
    many[10] = {0, 0, 0};
    many[11] = {1, 0, 0};
    many[12] = {0, 1, 0};
    const int pos = b.addVec3(many);
    const int mesh =
        b.addMesh({GltfBuilder::primitive({{"POSITION", pos}, {"NORMAL", pos}}, b.addIndices({10, 11, 12}))});
    b.addScene({b.addNode({{"mesh", mesh}})});
    const Scene scene = loadBuilt(b);
    EXPECT_EQ(scene.positions.size(), 3u);
    expectNear(scene.boundsMax, {1, 1, 0});
}

}  // namespace
}  // namespace rt::scene
