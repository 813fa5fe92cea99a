// The JSON read before tinygltf's parse (engine/scene/gltf_json_prepass.h): required extensions refused
// by name whatever else the file holds, and index accessors without a bufferView (sparse only) loaded
// as glTF 2.0 defines them, in .gltf and .glb alike.

#include <gtest/gtest.h>

#include <cstring>

#include "engine/scene/gltf_json_prepass.h"
#include "engine/scene/gltf_loader.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

using nlohmann::json;
using rt::test::GltfBuilder;
using rt::test::kFloat;
using rt::test::kUnsignedByte;
using rt::test::kUnsignedShort;
using rt::test::loadBuilt;
using rt::test::loadError;

int addRaw(GltfBuilder& b, const void* data, size_t size) {
    return b.addBufferView(b.addBytes(data, size), size);
}

// accessor.sparse from `targets` (UNSIGNED_BYTE) and the raw bytes of `values`.
json sparse(GltfBuilder& b, const std::vector<uint8_t>& targets, const void* values, size_t valueBytes) {
    return {{"count", targets.size()},
            {"indices", {{"bufferView", addRaw(b, targets.data(), targets.size())},
                         {"componentType", kUnsignedByte}}},
            {"values", {{"bufferView", addRaw(b, values, valueBytes)}}}};
}

// Two triangles facing +z whose positions and indices exist only as sparse substitutions over zeros:
// vertex 0 keeps its zero position, index 0 its zero value.
GltfBuilder sparseOnlyQuad() {
    GltfBuilder b;
    const std::vector<glm::vec3> corners = {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    const int positions = b.addAccessor(-1, kFloat, 4, "VEC3");
    b.json()["accessors"][positions]["sparse"] = sparse(b, {1, 2, 3}, corners.data(), sizeof(glm::vec3) * 3);
    b.json()["accessors"][positions]["min"] = {0, 0, 0};
    b.json()["accessors"][positions]["max"] = {1, 1, 0};
    const std::vector<uint16_t> values = {1, 2, 2, 1, 3};
    const int indices = b.addAccessor(-1, kUnsignedShort, 6, "SCALAR");
    b.json()["accessors"][indices]["sparse"] = sparse(b, {1, 2, 3, 4, 5}, values.data(), values.size() * 2);
    const int mesh = b.addMesh({GltfBuilder::primitive({{"POSITION", positions}}, indices)});
    b.addScene({b.addNode({{"mesh", mesh}})});
    return b;
}

std::vector<glm::vec3> cornersOf(const Scene& s) {
    std::vector<glm::vec3> out;
    for (const glm::uvec3& t : s.triangles) {
        out.push_back(s.positions[t.x]);
        out.push_back(s.positions[t.y]);
        out.push_back(s.positions[t.z]);
    }
    return out;
}

TEST(GltfJsonPrepass, IndicesAndPositionsFromSparseAccessorsWithoutBufferViews) {
    for (bool glb : {false, true}) {
        SCOPED_TRACE(glb ? "glb" : "gltf");
        const Scene s = loadBuilt(sparseOnlyQuad(), {}, glb);
        const std::vector<glm::vec3> want = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}};
        EXPECT_EQ(cornersOf(s), want);
        EXPECT_EQ(s.stats.droppedDegenerateTriangles, 0u);
        for (const glm::vec3& n : s.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
        for (const std::string& w : s.warnings)
            EXPECT_EQ(w.find("glTF problems ignored"), std::string::npos) << w;
    }
}

TEST(GltfJsonPrepass, AnIndexAccessorNamingAMissingViewIsNamedByTheLoader) {
    GltfBuilder b = sparseOnlyQuad();
    b.json()["accessors"][1]["bufferView"] = 99;
    for (bool glb : {false, true}) {
        const std::string message = loadError(b, {}, glb);
        EXPECT_NE(message.find("mesh 0, primitive 0, accessor 1: bufferView 99 does not exist"), std::string::npos)
            << message;
    }
}

TEST(GltfJsonPrepass, ThePlaceholderLeavesTheFilesOwnViewsAlone) {
    // Index accessor 1 has no bufferView but the positions and a second primitive's indices do: the
    // placeholder goes after them and is gone after the parse.
    GltfBuilder b;
    const int positions = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, true);
    const std::vector<uint8_t> values = {1, 2};
    const int sparseIndices = b.addAccessor(-1, kUnsignedByte, 3, "SCALAR");
    b.json()["accessors"][sparseIndices]["sparse"] = sparse(b, {1, 2}, values.data(), values.size());
    const int denseIndices = b.addIndices({2, 1, 3}, kUnsignedByte);
    const int mesh = b.addMesh({GltfBuilder::primitive({{"POSITION", positions}}, sparseIndices),
                                GltfBuilder::primitive({{"POSITION", positions}}, denseIndices)});
    b.addScene({b.addNode({{"mesh", mesh}})});
    for (bool glb : {false, true}) {
        SCOPED_TRACE(glb ? "glb" : "gltf");
        const Scene s = loadBuilt(b, {}, glb);
        const std::vector<glm::vec3> want = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}};
        EXPECT_EQ(cornersOf(s), want);
    }
}

// What files that need each extension look like: the parts tinygltf trips over when it cannot decode
// the extension (no bufferView on Draco's accessors, meshopt's fallback buffer without a uri, a texture
// whose only image is a KTX2 file that is not there).
GltfBuilder needing(const std::string& extension, bool glb) {
    GltfBuilder b;
    b.json()["extensionsUsed"] = {extension};
    b.json()["extensionsRequired"] = {extension};
    if (extension == "KHR_draco_mesh_compression") {
        const uint8_t compressed[16] = {'D', 'R', 'A', 'C', 'O'};
        const int view = addRaw(b, compressed, sizeof compressed);
        const int positions = b.addAccessor(-1, kFloat, 3, "VEC3");
        const int indices = b.addAccessor(-1, kUnsignedShort, 3, "SCALAR");
        json prim = GltfBuilder::primitive({{"POSITION", positions}}, indices);
        prim["extensions"] = {{extension, {{"bufferView", view}, {"attributes", {{"POSITION", 0}}}}}};
        b.addScene({b.addNode({{"mesh", b.addMesh({prim})}})});
        return b;
    }
    const int mesh = b.addTriangleMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2});
    b.addScene({b.addNode({{"mesh", mesh}})});
    if (extension == "KHR_texture_basisu") {
        b.json()["images"] = {{{"uri", "missing.ktx2"}, {"mimeType", "image/ktx2"}}};
        b.json()["textures"] = {{{"extensions", {{extension, {{"source", 0}}}}}}};
        b.addMaterial({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
        b.json()["meshes"][0]["primitives"][0]["material"] = 0;
    } else {
        // Buffer 1 is the fallback that the decoder would fill; it has no data of its own.
        json data = {{"byteLength", b.buffer().size()}};
        if (!glb) data["uri"] = "data:application/octet-stream;base64," + rt::test::base64(b.buffer().data(), b.buffer().size());
        b.json()["buffers"] = {data, {{"byteLength", 4096}, {"extensions", {{extension, {{"fallback", true}}}}}}};
        b.json()["bufferViews"].push_back(
            {{"buffer", 1},
             {"byteLength", 36},
             {"extensions",
              {{extension, {{"buffer", 0}, {"byteLength", 8}, {"count", 3}, {"byteStride", 12}, {"mode", "ATTRIBUTES"}}}}}});
        b.json()["accessors"][0]["bufferView"] = static_cast<int>(b.json()["bufferViews"].size()) - 1;
    }
    return b;
}

TEST(GltfJsonPrepass, RequiredExtensionsWeCannotDecodeAreNamedBeforeTinygltfTripsOverThem) {
    for (const char* extension : {"KHR_draco_mesh_compression", "EXT_meshopt_compression",
                                  "KHR_meshopt_compression", "KHR_texture_basisu"}) {
        for (bool glb : {false, true}) {
            SCOPED_TRACE(std::string(extension) + (glb ? " glb" : " gltf"));
            GltfBuilder b = needing(extension, glb);
            const std::string message = loadError(b, {}, glb);
            EXPECT_EQ(message.rfind(glb ? "built.glb: extension " : "built.gltf: extension ", 0), 0u) << message;
            EXPECT_NE(message.find(std::string(extension) + " is required but not supported"), std::string::npos)
                << message;
            EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        }
    }
}

TEST(GltfJsonPrepass, TheSameFilesOnlyUsingTheExtensionFailLaterForWhatTheyLack) {
    // Without extensionsRequired the file promises a fallback; a Draco file without one is refused for
    // the missing data, by the loader's own checks, in one line.
    GltfBuilder b = needing("KHR_draco_mesh_compression", false);
    b.json().erase("extensionsRequired");
    const std::string message = loadError(b);
    EXPECT_NE(message.find("built.gltf: "), std::string::npos) << message;
    EXPECT_EQ(message.find("is required"), std::string::npos) << message;
}

TEST(GltfJsonPrepass, TopLevelMembersSkipStringsAndNesting) {
    const std::string text =
        "\xEF\xBB\xBF {\"a\\\"}\" : \"x}\\\"]\", \"b\":[1,{\"c\":\"]\"}] ,\"n\":-1.5e3,\"t\":true,\"o\":{}}";
    std::vector<detail::JsonMember> members;
    size_t objectBegin = 0;
    ASSERT_TRUE(detail::topLevelMembers(text, members, objectBegin));
    EXPECT_EQ(text[objectBegin], '{');
    ASSERT_EQ(members.size(), 5u);
    auto value = [&](size_t i) {
        return text.substr(members[i].valueBegin, members[i].valueEnd - members[i].valueBegin);
    };
    EXPECT_EQ(members[0].key, "a\"}");
    EXPECT_EQ(value(0), "\"x}\\\"]\"");
    EXPECT_EQ(members[1].key, "b");
    EXPECT_EQ(value(1), "[1,{\"c\":\"]\"}]");
    EXPECT_EQ(value(2), "-1.5e3");
    EXPECT_EQ(value(3), "true");
    EXPECT_EQ(value(4), "{}");
    for (const char* bad : {"", "[]", "{\"a\" 1}", "{\"a\":[1,2}", "{\"a\":\"open}", "{\"a\":1,}x", "{\"a\":1"}) {
        EXPECT_FALSE(detail::topLevelMembers(bad, members, objectBegin)) << bad;
    }
}

// A patch must keep valid JSON valid; what it does to invalid JSON does not matter (tinygltf refuses it
// either way), as long as the walk stops cleanly.
void expectPatchKeepsJsonValid(const std::string& text, const std::string& what) {
    const detail::JsonPrepass p = detail::prepassJson(text);
    if (p.patchedJson.empty() || json::parse(text, nullptr, false).is_discarded()) return;
    EXPECT_FALSE(json::parse(p.patchedJson, nullptr, false).is_discarded()) << what;
}

TEST(GltfJsonPrepass, CutOrGarbledTextIsLeftToTinygltf) {
    // Every prefix of a file that needs the patch, and the file with each byte of its JSON (before the
    // data URI) turned into a quote, a backslash or a bracket.
    const std::string text = sparseOnlyQuad().gltfText();
    const size_t head = text.find("data:");
    for (size_t n = 0; n <= text.size(); n += n < head + 200 ? 1 : 97)
        expectPatchKeepsJsonValid(text.substr(0, n), "prefix " + std::to_string(n));
    for (size_t i = 0; i < head; ++i) {
        for (char c : {'"', '\\', '{', ']'}) {
            std::string garbled = text;
            garbled[i] = c;
            expectPatchKeepsJsonValid(garbled, "byte " + std::to_string(i) + " = " + c);
        }
    }
}

TEST(GltfJsonPrepass, OnlyIndexAccessorsWithoutAUsableViewArePatched) {
    const detail::JsonPrepass none = detail::prepassJson(
        R"({"extensionsRequired":["KHR_lights_punctual"],"accessors":[{"bufferView":0}],"bufferViews":[{}],)"
        R"("meshes":[{"primitives":[{"indices":0}]}]})");
    EXPECT_EQ(none.extensionsRequired, std::vector<std::string>{"KHR_lights_punctual"});
    EXPECT_TRUE(none.patchedJson.empty());
    const detail::JsonPrepass patched = detail::prepassJson(
        R"({"meshes":[{"primitives":[{"indices":1},{"indices":1},{"indices":0,"attributes":{"POSITION":0}}]}],)"
        R"("accessors":[{"count":3},{"count":3,"bufferView":5}]})");
    ASSERT_EQ(patched.placeholders.size(), 2u);
    EXPECT_EQ(patched.placeholders[0].accessor, 1);
    EXPECT_EQ(patched.placeholders[0].originalBufferView, 5);
    EXPECT_EQ(patched.placeholders[1].accessor, 0);
    EXPECT_EQ(patched.placeholders[1].originalBufferView, -1);
    EXPECT_EQ(patched.placeholderBufferView, 0);
    const json doc = json::parse(patched.patchedJson);
    EXPECT_EQ(doc["bufferViews"].size(), 1u);
    EXPECT_EQ(doc["accessors"][0]["bufferView"], 0);
    EXPECT_EQ(doc["accessors"][1]["bufferView"], 0);
    EXPECT_EQ(doc["meshes"][0]["primitives"].size(), 3u);
}

}  // namespace
}  // namespace rt::scene
