// Malformed and hostile files: each must give one SceneError line that names the file and the glTF
// object, never a crash, a hang or an unbounded allocation.

#include <gtest/gtest.h>

#include <cmath>

#include "engine/scene/gltf_loader.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

using nlohmann::json;
using rt::test::errorOf;
using rt::test::GltfBuilder;
using rt::test::loadError;

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// One line, starting with the file name, containing every expected part.
void expectError(const std::string& message, const std::string& file,
                 std::initializer_list<const char*> parts) {
    ASSERT_FALSE(message.empty()) << "the load succeeded";
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << message;
    for (const char* part : parts)
        EXPECT_NE(message.find(part), std::string::npos) << "missing \"" << part << "\" in: " << message;
}

void expectBuiltError(const GltfBuilder& b, std::initializer_list<const char*> parts,
                      const LoadOptions& options = {}) {
    expectError(loadError(b, options), "built.gltf", parts);
}

GltfBuilder triangleScene() {
    GltfBuilder b;
    b.addScene({b.addNode({{"mesh", b.addTriangleMesh(kTriangle, {0, 1, 2})}})});
    return b;
}

TEST(GltfLoaderHostile, MissingExternalBufferNamesTheBuffer) {
    GltfBuilder b = triangleScene();
    rt::test::TempDir dir;
    b.writeGltfWithBin(dir / "scene.gltf");
    std::filesystem::remove(dir / "scene.bin");
    const std::string file = (dir / "scene.gltf").string();
    expectError(errorOf([&] { loadScene(dir / "scene.gltf"); }), file, {"buffer 0", "scene.bin"});
}

TEST(GltfLoaderHostile, TruncatedExternalBufferIsRefused) {
    GltfBuilder b = triangleScene();
    rt::test::TempDir dir;
    b.writeGltfWithBin(dir / "scene.gltf");
    std::filesystem::resize_file(dir / "scene.bin", 10);
    expectError(errorOf([&] { loadScene(dir / "scene.gltf"); }), (dir / "scene.gltf").string(),
                {"buffer 0", "truncated"});
}

TEST(GltfLoaderHostile, ABufferUriNamingADeviceDoesNotHang) {
    GltfBuilder b = triangleScene();
    json doc = json::parse(b.gltfText());
    doc["buffers"][0]["uri"] = "/dev/zero";
    rt::test::TempDir dir;
    rt::test::writeFile(dir / "zero.gltf", doc.dump());
    expectError(errorOf([&] { loadScene(dir / "zero.gltf"); }), (dir / "zero.gltf").string(),
                {"buffer 0", "/dev/zero"});
}

TEST(GltfLoaderHostile, OneFileListedUnderManyBuffersIsBoundedByTheReadLimit) {
    GltfBuilder b = triangleScene();
    b.buffer().resize(1000);
    rt::test::TempDir dir;
    b.writeGltfWithBin(dir / "many.gltf");
    json doc = json::parse(b.gltfText());
    doc["buffers"] = json::array();
    for (int i = 0; i < 10; ++i) doc["buffers"].push_back({{"uri", "many.bin"}, {"byteLength", 1000}});
    rt::test::writeFile(dir / "many.gltf", doc.dump());
    LoadOptions options;
    options.maxFileBytes = 6000;
    expectError(errorOf([&] { loadScene(dir / "many.gltf", options); }), (dir / "many.gltf").string(),
                {"buffer 5", "exceed what is left of the limit on bytes read"});
}

TEST(GltfLoaderHostile, ShortDataUriIsRefusedWithoutQuotingIt) {
    GltfBuilder b = triangleScene();
    json doc = json::parse(b.gltfText());
    doc["buffers"][0]["byteLength"] = 100000;
    rt::test::TempDir dir;
    rt::test::writeFile(dir / "short.gltf", doc.dump());
    const std::string message = errorOf([&] { loadScene(dir / "short.gltf"); });
    expectError(message, (dir / "short.gltf").string(), {"buffer 0", "data URI"});
    EXPECT_LT(message.size(), 400u);
}

TEST(GltfLoaderHostile, TruncatedGlbSaysSo) {
    GltfBuilder b = triangleScene();
    std::vector<uint8_t> glb = b.glbBytes();
    glb.resize(glb.size() - 16);
    rt::test::TempDir dir;
    rt::test::writeFile(dir / "cut.glb", glb);
    expectError(errorOf([&] { loadScene(dir / "cut.glb"); }), (dir / "cut.glb").string(), {"truncated"});
    rt::test::writeFile(dir / "magic.glb", std::vector<uint8_t>(64, 'x'));
    expectError(errorOf([&] { loadScene(dir / "magic.glb"); }), (dir / "magic.glb").string(),
                {"no glTF magic"});
}

TEST(GltfLoaderHostile, AccessorPastItsBufferView) {
    GltfBuilder b = triangleScene();
    b.json()["accessors"][0]["count"] = 100;  // POSITION: 100 x 12 bytes in a 36-byte view
    expectBuiltError(b, {"mesh 0, primitive 0, accessor 0, bufferView 0", "count 100 x stride 12", "has 36"});
}

TEST(GltfLoaderHostile, AccessorOffsetPastItsBufferView) {
    GltfBuilder b = triangleScene();
    b.json()["accessors"][0]["byteOffset"] = 1u << 30;
    expectBuiltError(b, {"accessor 0, bufferView 0", "from offset 1073741824"});
}

TEST(GltfLoaderHostile, BufferViewPastItsBuffer) {
    GltfBuilder b = triangleScene();
    b.json()["bufferViews"][0]["byteLength"] = 4096;
    expectBuiltError(b, {"accessor 0, bufferView 0", "outside buffer 0"});
}

TEST(GltfLoaderHostile, CountTimesStrideOverflows) {
    GltfBuilder b = triangleScene();
    b.json()["accessors"][0]["count"] = uint64_t{1} << 62;
    expectBuiltError(b, {"accessor 0", "count 4611686018427387904 x stride overflows"});
}

TEST(GltfLoaderHostile, AHugeCountWithoutDataIsRefusedBeforeAllocating) {
    GltfBuilder b = triangleScene();
    b.json()["accessors"][0].erase("bufferView");
    b.json()["accessors"][0]["count"] = uint64_t{1} << 31;
    expectBuiltError(b, {"accessor 0", "without a bufferView exceeds the file's data"});
}

// A primitive whose POSITION accessor holds no elements has no triangles; the rest of the file loads.
// Reading it once passed an empty vector's null data() to memcpy (UBSan, found by tools/fuzz.sh).
TEST(GltfLoaderHostile, AnAccessorWithoutElementsAddsNothing) {
    GltfBuilder b;
    const int view = b.addBufferView(b.addBytes(kTriangle.data(), 36), 36);
    const int empty = b.addAccessor(view, rt::test::kFloat, 0, "VEC3");
    const int mesh = b.addTriangleMesh(kTriangle, {0, 1, 2});
    b.json()["meshes"][mesh]["primitives"].push_back(GltfBuilder::primitive({{"POSITION", empty}}));
    b.addScene({b.addNode({{"mesh", mesh}})});
    Scene scene = rt::test::loadBuilt(b);
    EXPECT_EQ(scene.triangles.size(), 1u);
}

TEST(GltfLoaderHostile, IndexOutOfRange) {
    GltfBuilder b;
    b.addScene({b.addNode({{"mesh", b.addTriangleMesh(kTriangle, {0, 1, 90000})}})});
    expectBuiltError(b, {"mesh 0, primitive 0, accessor 1: index 90000 out of range for 3 vertices"});
}

TEST(GltfLoaderHostile, SparseIndexOutOfRange) {
    GltfBuilder b = triangleScene();
    const uint32_t index = 7;
    const glm::vec3 value(1.0f);
    const int iv = b.addBufferView(b.addBytes(&index, 4), 4);
    const int vv = b.addBufferView(b.addBytes(&value, 12), 12);
    b.json()["accessors"][0]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", iv}, {"componentType", rt::test::kUnsignedInt}}},
        {"values", {{"bufferView", vv}}}};
    expectBuiltError(b, {"accessor 0, sparse, indices: index 7 out of range for 3 elements"});
}

TEST(GltfLoaderHostile, WrongAccessorTypesAreNamed) {
    GltfBuilder b = triangleScene();
    b.json()["accessors"][0]["type"] = "VEC2";
    expectBuiltError(b, {"accessor 0", "POSITION must be VEC3, got VEC2"});
    GltfBuilder f = triangleScene();
    f.json()["accessors"][1]["componentType"] = rt::test::kFloat;
    expectBuiltError(
        f, {"accessor 1", "indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, got FLOAT"});
}

TEST(GltfLoaderHostile, ByteStrideSmallerThanTheElement) {
    GltfBuilder b = triangleScene();
    b.json()["bufferViews"][0]["byteStride"] = 4;
    expectBuiltError(b, {"accessor 0, bufferView 0", "byteStride 4 is smaller than the 12-byte element"});
}

TEST(GltfLoaderHostile, MissingObjectsAreNamed) {
    GltfBuilder a = triangleScene();
    a.json()["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 99;
    expectBuiltError(a, {"mesh 0, primitive 0", "accessor 99 does not exist"});
    GltfBuilder m = triangleScene();
    m.json()["meshes"][0]["primitives"][0]["material"] = 3;
    expectBuiltError(m, {"mesh 0, primitive 0", "material 3 does not exist"});
    GltfBuilder n = triangleScene();
    n.json()["nodes"][0]["mesh"] = 5;
    expectBuiltError(n, {"node 0", "mesh 5 does not exist"});
    GltfBuilder c = triangleScene();
    c.json()["nodes"][0]["children"] = {42};
    expectBuiltError(c, {"scene 0: node 0: child 42 does not exist"});
}

TEST(GltfLoaderHostile, CyclesInTheNodeGraph) {
    GltfBuilder b;
    const int mesh = b.addTriangleMesh(kTriangle);
    b.addNode({{"mesh", mesh}, {"children", {1}}});
    b.addNode({{"children", {2}}});
    b.addNode({{"children", {0}}});
    b.addScene({0});
    expectBuiltError(b, {"scene 0: node 2: child 0 is also its ancestor (cycle in the node graph)"});
    GltfBuilder self;
    self.addNode({{"mesh", self.addTriangleMesh(kTriangle)}, {"children", {0}}});
    self.addScene({0});
    expectBuiltError(self, {"node 0: child 0 is also its ancestor"});
}

TEST(GltfLoaderHostile, NodesListedTwice) {
    GltfBuilder b;
    const int leaf = b.addNode({{"mesh", b.addTriangleMesh(kTriangle)}});
    const int p1 = b.addNode({{"children", {leaf}}});
    const int p2 = b.addNode({{"children", {leaf}}});
    b.addScene({p1, p2});
    expectBuiltError(b, {"scene 0: node 0 is listed twice: a child of node 1 and a child of node 2"});
    GltfBuilder roots = triangleScene();
    roots.json()["scenes"][0]["nodes"] = {0, 0};
    expectBuiltError(roots, {"node 0 is listed twice: a root of the scene and a root of the scene"});
}

TEST(GltfLoaderHostile, ExponentialSharingIsRefusedNotExpanded) {
    // Each level lists the next twice: 2^40 paths if it were expanded.
    GltfBuilder b;
    const int mesh = b.addTriangleMesh(kTriangle);
    for (int i = 0; i < 40; ++i) b.addNode({{"children", {i + 1, i + 1}}});
    b.addNode({{"mesh", mesh}});
    b.addScene({0});
    expectBuiltError(b, {"node 40 is listed twice among the children of node 39"});
}

TEST(GltfLoaderHostile, EmptyScenes) {
    GltfBuilder none = triangleScene();
    none.json()["scenes"][0]["nodes"] = json::array();
    expectBuiltError(none, {"scene 0: the scene has no nodes"});
    GltfBuilder bare;
    bare.addScene({bare.addNode({{"name", "lonely"}})});
    expectBuiltError(bare, {"scene 0: nothing to render"});
    GltfBuilder nothing;
    expectBuiltError(nothing, {"the file has no scenes and no nodes"});
}

TEST(GltfLoaderHostile, NothingLeftAfterDroppingIsAnError) {
    const float nan = std::nanf("");
    GltfBuilder b;
    b.addScene({b.addNode(
        {{"mesh", b.addTriangleMesh({{nan, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}}, {0, 1, 2, 1, 2, 2})}})});
    expectBuiltError(
        b, {"scene 0: no triangles left: 1 dropped for NaN or infinite positions, 1 for zero area"});
}

TEST(GltfLoaderHostile, NonFiniteOrMalformedTransforms) {
    // JSON has no NaN; a number too large for a double is the way to smuggle in an infinity.
    GltfBuilder inf = triangleScene();
    inf.json()["nodes"][0]["translation"] = {0, 12345, 0};
    std::string text = inf.gltfText();
    text.replace(text.find("12345"), 5, "1e999");
    expectError(errorOf([&] {
                    loadSceneFromMemory({reinterpret_cast<const uint8_t*>(text.data()), text.size()}, false,
                                        "inf.gltf", "");
                }),
                "inf.gltf", {"number overflow parsing '1e999'"});
    // Finite numbers whose product is not: the composed transform overflows.
    GltfBuilder huge;
    const int child =
        huge.addNode({{"mesh", huge.addTriangleMesh(kTriangle)}, {"scale", {1e300, 1e300, 1e300}}});
    huge.addScene({huge.addNode({{"children", {child}}, {"scale", {1e300, 1, 1}}})});
    expectBuiltError(huge, {"node 1", "world transform is not finite in single precision"});
    // Finite transform, finite positions, but their product leaves float range.
    GltfBuilder far;
    far.addScene({far.addNode(
        {{"mesh", far.addTriangleMesh({{3e38f, 0, 0}, {1, 0, 0}, {0, 1, 0}})}, {"scale", {10, 1, 1}}})});
    expectBuiltError(far, {"node 0", "mesh 0 placed here leaves the float range"});
    GltfBuilder shortMatrix = triangleScene();
    shortMatrix.json()["nodes"][0]["matrix"] = {1, 0, 0};
    expectBuiltError(shortMatrix, {"node 0", "matrix has 3 numbers, expected 16"});
    GltfBuilder zeroQuat = triangleScene();
    zeroQuat.json()["nodes"][0]["rotation"] = {0, 0, 0, 0};
    expectBuiltError(zeroQuat, {"node 0", "rotation quaternion has zero length"});
}

TEST(GltfLoaderHostile, UnsupportedRequiredExtensionsAreNamed) {
    for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_made_up"}) {
        GltfBuilder b = triangleScene();
        b.json()["extensionsUsed"] = {ext};
        b.json()["extensionsRequired"] = {ext};
        expectBuiltError(b, {"extension", ext, "is required but not supported"});
    }
}

TEST(GltfLoaderHostile, TooManyTrianglesIsRefusedUpFront) {
    GltfBuilder b;
    const int mesh = b.addTriangleMesh(kTriangle);
    std::vector<int> roots;
    for (int i = 0; i < 5; ++i) roots.push_back(b.addNode({{"mesh", mesh}}));
    b.addScene(roots);
    LoadOptions options;
    options.maxTriangles = 4;
    expectBuiltError(b, {"node 4", "more than 4 triangles"}, options);
}

TEST(GltfLoaderHostile, GarbageAndDeepNesting) {
    expectError(errorOf([] { loadSceneFromMemory(std::span<const uint8_t>(), false, "empty.gltf", ""); }),
                "empty.gltf", {"not a valid glTF file"});
    const std::string garbage = "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ {\"mesh\": ";
    expectError(errorOf([&] {
                    loadSceneFromMemory({reinterpret_cast<const uint8_t*>(garbage.data()), garbage.size()},
                                        false, "cut.gltf", "");
                }),
                "cut.gltf", {"not a valid glTF file"});
    std::string deep = "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(100000, '[') +
                       std::string(100000, ']') + "}";
    expectError(errorOf([&] {
                    loadSceneFromMemory({reinterpret_cast<const uint8_t*>(deep.data()), deep.size()}, false,
                                        "deep.gltf", "");
                }),
                "deep.gltf", {"JSON nested deeper than 256 levels"});
}

TEST(GltfLoaderHostile, WrongJsonTypesDoNotCrash) {
    for (const char* patch :
         {R"({"nodes": 5})", R"({"nodes": [{"children": "x"}]})", R"({"meshes": [{"primitives": 3}]})",
          R"({"accessors": [{"count": -1}]})", R"({"scenes": [{"nodes": [-1]}]})",
          R"({"nodes": [{"mesh": -7}], "scenes": [{"nodes": [0]}]})"}) {
        SCOPED_TRACE(patch);
        GltfBuilder b = triangleScene();
        b.json().merge_patch(json::parse(patch));
        const std::string message = loadError(b);
        if (!message.empty()) expectError(message, "built.gltf", {});
    }
}

TEST(GltfLoaderHostile, FilesTheLoaderCannotTake) {
    expectError(errorOf([] { loadScene("scene.obj"); }), "scene.obj", {"unsupported file type \".obj\""});
    expectError(errorOf([] { loadScene("/nonexistent/scene.gltf"); }), "/nonexistent/scene.gltf",
                {"cannot read: no such file"});
    rt::test::TempDir dir;
    std::filesystem::create_directory(dir / "folder.glb");
    expectError(errorOf([&] { loadScene(dir / "folder.glb"); }), (dir / "folder.glb").string(),
                {"not a regular file"});
}

TEST(GltfLoaderHostile, BadOptionsAreNamed) {
    GltfBuilder b = triangleScene();
    LoadOptions scene;
    scene.sceneIndex = 3;
    expectBuiltError(b, {"--scene-index 3: the file has 1 scenes"}, scene);
    LoadOptions camera;
    camera.cameraIndex = 0;
    expectBuiltError(b, {"--camera-index 0: the file has 0 cameras"}, camera);
    LoadOptions env;
    env.envMap = "/nonexistent/sky.exr";
    expectBuiltError(b, {"--env /nonexistent/sky.exr: no such file"}, env);
}

}  // namespace
}  // namespace rt::scene
