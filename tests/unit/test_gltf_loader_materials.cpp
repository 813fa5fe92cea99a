// Materials, textures (decoded RGBA8 with sampler state), punctual lights, emissive triangles and the
// environment that lights a scene without lights.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "engine/scene/gltf_loader.h"
#include "tests/support/gltf_builder.h"

namespace rt::scene {
namespace {

using nlohmann::json;
using rt::test::GltfBuilder;
using rt::test::loadBuilt;
using rt::test::loadError;

const std::vector<glm::vec3> kQuad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
const std::vector<uint32_t> kQuadIndices = {0, 1, 2, 0, 2, 3};

std::vector<uint8_t> readBytes(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::vector<uint8_t>& logoPng() {  // 211 x 211, from BoxTextured
    static const std::vector<uint8_t> bytes =
        readBytes(rt::test::sharedScene("BoxTextured/CesiumLogoFlat.png"));
    return bytes;
}

bool hasWarning(const Scene& s, const std::string& text) {
    for (const std::string& w : s.warnings) {
        if (w.find(text) != std::string::npos) return true;
    }
    return false;
}

// A textured quad (POSITION, NORMAL, TEXCOORD_0) using material 0.
GltfBuilder quadWith(const json& material) {
    GltfBuilder b;
    const int pos = b.addVec3(kQuad);
    const int nrm = b.addVec3(std::vector<glm::vec3>(4, {0, 0, 1}));
    const int uv = b.addVec2({{0, 1}, {1, 1}, {1, 0}, {0, 0}});
    b.addMaterial(material.is_null() ? json::object() : material);
    const int mesh = b.addMesh({GltfBuilder::primitive(
        {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}, b.addIndices(kQuadIndices), 0)});
    b.addScene({b.addNode({{"mesh", mesh}})});
    return b;
}

int addImage(GltfBuilder& b, const std::vector<uint8_t>& bytes, const json& sampler = nullptr) {
    const int view = b.addBufferView(b.addBytes(bytes.data(), bytes.size()), bytes.size());
    b.json()["images"].push_back({{"bufferView", view}, {"mimeType", "image/png"}});
    json texture = {{"source", b.json()["images"].size() - 1}};
    if (!sampler.is_null()) {
        b.json()["samplers"].push_back(sampler);
        texture["sampler"] = b.json()["samplers"].size() - 1;
    }
    b.json()["textures"].push_back(texture);
    return static_cast<int>(b.json()["textures"].size()) - 1;
}

TEST(GltfLoaderMaterials, FactorsAlphaAndEmissiveStrengthConvert) {
    GltfBuilder b = quadWith(
        {{"pbrMetallicRoughness",
          {{"baseColorFactor", {0.5, 0.25, 1.0, 0.8}}, {"metallicFactor", 0.3}, {"roughnessFactor", 0.6}}},
         {"emissiveFactor", {1.0, 0.5, 0.0}},
         {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}}}},
         {"alphaMode", "MASK"},
         {"alphaCutoff", 0.3},
         {"doubleSided", true},
         {"name", "lamp"}});
    b.json()["extensionsUsed"] = {"KHR_materials_emissive_strength"};
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.materials.size(), 2u);
    const Material& m = scene.materials[0];
    EXPECT_EQ(m.name, "lamp");
    EXPECT_EQ(m.baseColorFactor, glm::vec4(0.5f, 0.25f, 1.0f, 0.8f));
    EXPECT_FLOAT_EQ(m.metallic, 0.3f);
    EXPECT_FLOAT_EQ(m.roughness, 0.6f);
    EXPECT_EQ(m.emissive, glm::vec3(4.0f, 2.0f, 0.0f));
    EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.alphaCutoff, 0.3f);
    EXPECT_TRUE(m.doubleSided);
    EXPECT_TRUE(scene.materials[1].isDefault);
    EXPECT_EQ(emissiveTriangles(scene), (std::vector<uint32_t>{0, 1}));
    EXPECT_EQ(scene.stats.emissiveTriangleCount, 2u);
    EXPECT_FALSE(scene.environment.isDefault) << "emissive triangles light the scene";
    EXPECT_EQ(scene.environment.radiance, glm::vec3(0.0f));
}

TEST(GltfLoaderMaterials, BlendIsKeptAndUnknownModesWarn) {
    EXPECT_EQ(loadBuilt(quadWith({{"alphaMode", "BLEND"}})).materials[0].alphaMode, AlphaMode::Blend);
    const Scene odd = loadBuilt(quadWith({{"alphaMode", "DITHER"}}));
    EXPECT_EQ(odd.materials[0].alphaMode, AlphaMode::Opaque);
    EXPECT_TRUE(hasWarning(odd, "material 0: alphaMode \"DITHER\" is unknown"));
}

TEST(GltfLoaderMaterials, EmbeddedPngIsDecodedWithItsSamplerAndColourSpacePerUse) {
    GltfBuilder b = quadWith({});
    const int tex = addImage(b, logoPng(),
                             {{"magFilter", 9728}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33648}});
    b.json()["materials"][0] = {
        {"pbrMetallicRoughness",
         {{"baseColorTexture", {{"index", tex}}}, {"metallicRoughnessTexture", {{"index", tex}}}}},
        {"emissiveTexture", {{"index", tex}}}};
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.textures.size(),
              2u);  // one sRGB (base colour, emissive), one linear (metallic-roughness)
    const Material& m = scene.materials[0];
    EXPECT_EQ(m.baseColorTexture, m.emissiveTexture);
    EXPECT_NE(m.baseColorTexture, m.metallicRoughnessTexture);
    const Texture& srgb = scene.textures[static_cast<size_t>(m.baseColorTexture)];
    const Texture& linear = scene.textures[static_cast<size_t>(m.metallicRoughnessTexture)];
    EXPECT_EQ(srgb.colorSpace, ColorSpace::Srgb);
    EXPECT_EQ(linear.colorSpace, ColorSpace::Linear);
    EXPECT_EQ(srgb.width, 211u);
    EXPECT_EQ(srgb.rgba8, linear.rgba8);
    EXPECT_EQ(srgb.magFilter, FilterMode::Nearest);
    EXPECT_EQ(srgb.minFilter, FilterMode::Linear);
    EXPECT_TRUE(srgb.wantsMipmaps);
    EXPECT_EQ(srgb.wrapS, WrapMode::ClampToEdge);
    EXPECT_EQ(srgb.wrapT, WrapMode::MirroredRepeat);
    EXPECT_TRUE(scene.tangents.empty()) << "no normal map, no tangents";
}

TEST(GltfLoaderMaterials, DataUriImagesDecode) {
    GltfBuilder b = quadWith({});
    b.json()["images"] = {
        {{"uri", "data:image/png;base64," + rt::test::base64(logoPng().data(), logoPng().size())}}};
    b.json()["textures"] = {{{"source", 0}}};
    b.json()["materials"][0] = {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}};
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.textures.size(), 1u);
    EXPECT_EQ(scene.textures[0].height, 211u);
}

TEST(GltfLoaderMaterials, AMissingTextureFileWarnsAndKeepsTheFactor) {
    GltfBuilder b =
        quadWith({{"pbrMetallicRoughness",
                   {{"baseColorFactor", {0.2, 0.4, 0.6, 1.0}}, {"baseColorTexture", {{"index", 0}}}}}});
    b.json()["images"] = {{{"uri", "no_such_texture.png"}}};
    b.json()["textures"] = {{{"source", 0}}};
    rt::test::TempDir dir;
    b.writeGltf(dir / "scene.gltf");
    const Scene scene = loadScene(dir / "scene.gltf");
    EXPECT_EQ(scene.materials[0].baseColorTexture, kNoTexture);
    EXPECT_EQ(scene.materials[0].baseColorFactor, glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
    EXPECT_TRUE(hasWarning(
        scene, "material 0, baseColorTexture, texture 0, image 0: cannot read \"no_such_texture.png\""));
    EXPECT_TRUE(hasWarning(scene, "the material's factor is used instead"));
}

TEST(GltfLoaderMaterials, CorruptAndOversizedImagesWarn) {
    std::vector<uint8_t> corrupt = logoPng();
    corrupt.resize(1200);  // header and palette intact, pixel data cut
    std::vector<uint8_t> garbage(64, 0xAB);
    // A valid PNG signature and IHDR claiming 10000 x 10000 RGBA: 400 MB if it were decoded.
    std::vector<uint8_t> huge = {0x89, 'P',  'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 0,    0, 0,
                                 13,   'I',  'H', 'D', 'R',  0,    0,    0x27, 0x10, 0, 0,
                                 0x27, 0x10, 8,   6,   0,    0,    0,    0,    0,    0, 0};
    for (const auto& [bytes, why] :
         {std::pair{corrupt, "corrupt image"}, std::pair{garbage, "not a readable PNG or JPEG"},
          std::pair{huge, "would exceed the texture memory budget"}}) {
        SCOPED_TRACE(why);
        GltfBuilder b = quadWith({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
        addImage(b, bytes);
        LoadOptions options;
        options.maxTextureBytes = 64u << 20;
        const Scene scene = loadBuilt(b, options);
        EXPECT_EQ(scene.materials[0].baseColorTexture, kNoTexture);
        EXPECT_TRUE(hasWarning(scene, "image 0: ")) << scene.warnings.front();
        EXPECT_TRUE(hasWarning(scene, why)) << scene.warnings.front();
    }
}

TEST(GltfLoaderMaterials, ANormalMapBringsTangentsThatFollowMirroring) {
    for (double sx : {1.0, -1.0}) {
        SCOPED_TRACE(sx);
        GltfBuilder b = quadWith({});
        const int tex = addImage(b, logoPng());
        b.json()["materials"][0] = {{"normalTexture", {{"index", tex}, {"scale", 0.5}}}};
        b.json()["nodes"][0]["scale"] = {sx, 1, 1};
        const Scene scene = loadBuilt(b);
        EXPECT_FLOAT_EQ(scene.materials[0].normalScale, 0.5f);
        EXPECT_EQ(scene.textures[0].colorSpace, ColorSpace::Linear);
        ASSERT_EQ(scene.tangents.size(), scene.positions.size());
        for (size_t v = 0; v < scene.tangents.size(); ++v) {
            // u grows along +x in the file, so the tangent is +x (then mirrored with the node).
            EXPECT_NEAR(scene.tangents[v].x, sx, 1e-5);
            EXPECT_NEAR(glm::dot(glm::vec3(scene.tangents[v]), scene.normals[v]), 0.0f, 1e-5f);
        }
        // The bitangent cross(n, t) * w must keep pointing along the direction v grows, -y here.
        const glm::vec3 bitangent =
            glm::cross(scene.normals[0], glm::vec3(scene.tangents[0])) * scene.tangents[0].w;
        EXPECT_NEAR(bitangent.y, -1.0f, 1e-5f);
    }
}

TEST(GltfLoaderMaterials, OtherTexCoordSetsWarn) {
    GltfBuilder b = quadWith({});
    const int tex = addImage(b, logoPng());
    b.json()["materials"][0] = {
        {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex}, {"texCoord", 1}}}}}};
    EXPECT_TRUE(hasWarning(loadBuilt(b), "baseColorTexture: texCoord 1 is not supported; TEXCOORD_0 used"));
}

TEST(GltfLoaderMaterials, BadMaterialReferencesAreErrors) {
    GltfBuilder tex = quadWith({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 4}}}}}});
    EXPECT_NE(loadError(tex).find("built.gltf: material 0, baseColorTexture: texture 4 does not exist"),
              std::string::npos);
    GltfBuilder sampler = quadWith({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
    addImage(sampler, logoPng());
    sampler.json()["textures"][0]["sampler"] = 9;
    EXPECT_NE(loadError(sampler).find("texture 0: sampler 9 does not exist"), std::string::npos)
        << loadError(sampler);
    GltfBuilder factor = quadWith({{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1}}}}});
    // tinygltf keeps the default factor and says so; that becomes a warning.
    const Scene recovered = loadBuilt(factor);
    EXPECT_TRUE(hasWarning(recovered, "glTF problems ignored: Array length of `baseColorFactor`"));
    EXPECT_EQ(recovered.materials[0].baseColorFactor, glm::vec4(1.0f));
}

TEST(GltfLoaderLights, PunctualLightsArePlacedByTheirNodes) {
    GltfBuilder b = quadWith({});
    const double s = std::sqrt(0.5);
    b.json()["extensionsUsed"] = {"KHR_lights_punctual"};
    b.json()["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "point"}, {"color", {1.0, 0.5, 0.25}}, {"intensity", 10.0}, {"range", 5.0}},
        {{"type", "spot"}, {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.4}}}},
        {{"type", "directional"}, {"intensity", 3.0}}};
    auto lightNode = [&](int light, const json& transform) {
        json node = transform;
        node["extensions"]["KHR_lights_punctual"]["light"] = light;
        return b.addNode(node);
    };
    // The spot is a child of a translated parent and turned 90 degrees about +x: it shines down -y... no: +y.
    const int spot = lightNode(1, {{"rotation", {s, 0, 0, s}}});
    const int parent = b.addNode({{"translation", {0, 10, 0}}, {"children", {spot}}});
    b.json()["scenes"][0]["nodes"] = {0, lightNode(0, {{"translation", {1, 2, 3}}}), parent,
                                      lightNode(2, json::object())};
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.lights.size(), 3u);
    const PunctualLight& point = scene.lights[0];
    EXPECT_EQ(point.type, LightType::Point);
    EXPECT_EQ(point.position, glm::vec3(1, 2, 3));
    EXPECT_EQ(point.intensity, glm::vec3(10.0f, 5.0f, 2.5f));
    EXPECT_EQ(point.range, 5.0f);
    const PunctualLight& spotLight = scene.lights[1];
    EXPECT_EQ(spotLight.type, LightType::Spot);
    EXPECT_NEAR(spotLight.position.y, 10.0f, 1e-6f);
    EXPECT_NEAR(spotLight.direction.y, 1.0f, 1e-6f);  // -z turned 90 degrees about +x
    EXPECT_FLOAT_EQ(spotLight.innerConeAngle, 0.2f);
    EXPECT_FLOAT_EQ(spotLight.outerConeAngle, 0.4f);
    EXPECT_EQ(scene.lights[2].type, LightType::Directional);
    EXPECT_EQ(scene.lights[2].direction, glm::vec3(0, 0, -1));
    EXPECT_EQ(scene.lights[2].intensity, glm::vec3(3.0f));
    EXPECT_FALSE(scene.environment.isDefault);
}

TEST(GltfLoaderLights, BadLightReferencesAndConesAreHandled) {
    GltfBuilder b = quadWith({});
    b.json()["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 2;
    EXPECT_NE(loadError(b).find("node 0: light 2 does not exist (the file has 0)"), std::string::npos)
        << loadError(b);
    GltfBuilder cone = quadWith({});
    cone.json()["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "spot"}, {"spot", {{"innerConeAngle", 1.0}, {"outerConeAngle", 0.5}}}}};
    cone.json()["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 0;
    const Scene scene = loadBuilt(cone);
    EXPECT_TRUE(hasWarning(scene, "light 0: spot cone angles must satisfy"));
    EXPECT_LT(scene.lights[0].innerConeAngle, scene.lights[0].outerConeAngle);
}

TEST(GltfLoaderLights, EnvironmentOptionsReplaceTheDefault) {
    GltfBuilder b = quadWith({});
    const Scene unlit = loadBuilt(b);
    EXPECT_TRUE(unlit.environment.isDefault);
    EXPECT_EQ(unlit.environment.radiance, glm::vec3(1.0f));
    LoadOptions colour;
    colour.envColor = glm::vec3(0.1f, 0.2f, 0.3f);
    const Scene tinted = loadBuilt(b, colour);
    EXPECT_FALSE(tinted.environment.isDefault);
    EXPECT_EQ(tinted.environment.radiance, glm::vec3(0.1f, 0.2f, 0.3f));
    rt::test::TempDir dir;
    rt::test::writeFile(dir / "sky.EXR", std::string("not read by the loader"));
    LoadOptions map;
    map.envMap = dir / "sky.EXR";
    const Scene mapped = loadBuilt(b, map);
    ASSERT_TRUE(mapped.environment.equirectMap.has_value());
    EXPECT_EQ(*mapped.environment.equirectMap, dir / "sky.EXR");
    EXPECT_EQ(mapped.environment.radiance, glm::vec3(1.0f));
    rt::test::writeFile(dir / "sky.png", std::string("x"));
    map.envMap = dir / "sky.png";
    EXPECT_NE(loadError(b, map).find("an environment map must be an .exr file"), std::string::npos);
}

}  // namespace
}  // namespace rt::scene
