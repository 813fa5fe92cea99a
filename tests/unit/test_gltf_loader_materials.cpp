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
    // Area 0.5 each, mean radiance (4 + 2 + 0) / 3.
    EXPECT_NEAR(scene.emitters[0].power, 0.5f * 3.14159265f * 2.0f, 1e-5f);
    EXPECT_TRUE(scene.environment.isDefault) << "a lone lamp lights nothing but itself";
    EXPECT_NE(scene.environment.decision.find("the emitters are too weak to light the scene: 2 emissive "
                                              "triangles emit 6.28 W"),
              std::string::npos)
        << scene.environment.decision;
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

TEST(GltfLoaderMaterials, EachSlotKeepsItsTexCoordAndTextureTransform) {
    GltfBuilder b = quadWith({});
    const int tex = addImage(b, logoPng());
    const json transform = {{"offset", {0.5, -0.25}}, {"rotation", 1.5707963}, {"scale", {2, 3}}};
    b.json()["materials"][0] = {
        {"pbrMetallicRoughness",
         {{"baseColorTexture", {{"index", tex}, {"extensions", {{"KHR_texture_transform", transform}}}}},
          {"metallicRoughnessTexture", {{"index", tex}, {"texCoord", 1}}}}},
        {"emissiveFactor", {1, 1, 1}},
        {"emissiveTexture",
         {{"index", tex},
          {"texCoord", 1},
          {"extensions", {{"KHR_texture_transform", {{"texCoord", 0}}}}}}}};  // the extension's wins
    b.json()["extensionsUsed"] = {"KHR_texture_transform"};
    b.json()["extensionsRequired"] = {"KHR_texture_transform"};
    b.json()["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] =
        b.addVec2(std::vector<glm::vec2>(4, glm::vec2(0.5f)));
    const Scene scene = loadBuilt(b);
    EXPECT_FALSE(hasWarning(scene, "KHR_texture_transform")) << "required and rendered: no warning";
    const Material& m = scene.materials[0];
    EXPECT_EQ(m.baseColorUv.offset, glm::vec2(0.5f, -0.25f));
    EXPECT_FLOAT_EQ(m.baseColorUv.rotation, 1.5707963f);
    EXPECT_EQ(m.baseColorUv.scale, glm::vec2(2.0f, 3.0f));
    EXPECT_EQ(m.baseColorUv.texCoord, 0u);
    // T * R * S: (1, 0) scaled to (2, 0), turned a quarter (rotation = [cos sin; -sin cos]) to (0, -2),
    // then offset.
    const glm::vec2 moved = m.baseColorUv.apply({1.0f, 0.0f});
    EXPECT_NEAR(moved.x, 0.5f, 1e-6f);
    EXPECT_NEAR(moved.y, -2.25f, 1e-6f);
    EXPECT_EQ(m.metallicRoughnessUv.texCoord, 1u);
    EXPECT_TRUE(m.metallicRoughnessUv.isIdentity());
    EXPECT_EQ(m.emissiveUv.texCoord, 0u);
    EXPECT_TRUE(m.normalUv.isIdentity());
    ASSERT_EQ(scene.texcoords1.size(), scene.positions.size());
}

TEST(GltfLoaderMaterials, ASetThePrimitiveLacksWarnsAndReadsSetZero) {
    GltfBuilder b = quadWith({});
    const int tex = addImage(b, logoPng());
    b.json()["materials"][0] = {
        {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex}, {"texCoord", 1}}}}},
        {"emissiveTexture", {{"index", tex}, {"texCoord", 2}}}};
    const Scene scene = loadBuilt(b);
    EXPECT_TRUE(hasWarning(scene, "mesh 0, primitive 0: the material's baseColorTexture reads TEXCOORD_1, "
                                  "which the primitive lacks; TEXCOORD_0 used"));
    EXPECT_TRUE(hasWarning(scene, "material 0, emissiveTexture: texCoord 2 is not supported (only sets 0 and "
                                  "1 are read); TEXCOORD_0 used"));
    EXPECT_EQ(scene.materials[0].baseColorUv.texCoord, 1u);
    EXPECT_EQ(scene.materials[0].emissiveUv.texCoord, 0u);
    EXPECT_EQ(scene.texcoords1, scene.texcoords) << "set 0 stands in for the missing set";
    EXPECT_FALSE(hasWarning(scene, "is not supported; TEXCOORD_0 used")) << "the old refusal is gone";
}

TEST(GltfLoaderMaterials, SpecularTransmissionIorVolumeAndUnlitAreRead) {
    GltfBuilder b = quadWith({});
    const int tex = addImage(b, logoPng());
    b.json()["materials"][0] = {
        {"extensions",
         {{"KHR_materials_specular",
           {{"specularFactor", 0.25},
            {"specularColorFactor", {1.5, 0.5, 0.25}},
            {"specularTexture", {{"index", tex}}},
            {"specularColorTexture",
             {{"index", tex}, {"extensions", {{"KHR_texture_transform", {{"scale", {4, 4}}}}}}}}}},
          {"KHR_materials_transmission",
           {{"transmissionFactor", 0.75}, {"transmissionTexture", {{"index", tex}}}}},
          {"KHR_materials_ior", {{"ior", 1.33}}},
          {"KHR_materials_volume", {{"thicknessFactor", 0.1}}},
          {"KHR_materials_unlit", json::object()}}}};
    b.addMaterial(
        {{"extensions", {{"KHR_materials_volume", json::object()}, {"KHR_materials_ior", {{"ior", 0}}}}}});
    b.json()["meshes"][0]["primitives"].push_back(b.json()["meshes"][0]["primitives"][0]);
    b.json()["meshes"][0]["primitives"][1]["material"] = 1;
    b.json()["extensionsUsed"] = {"KHR_materials_specular", "KHR_materials_transmission", "KHR_materials_ior",
                                  "KHR_materials_volume", "KHR_materials_unlit"};
    const Scene scene = loadBuilt(b);
    EXPECT_FALSE(hasWarning(scene, "extension")) << "all five are rendered";
    const Material& m = scene.materials[0];
    EXPECT_FLOAT_EQ(m.specularFactor, 0.25f);
    EXPECT_EQ(m.specularColorFactor, glm::vec3(1.5f, 0.5f, 0.25f)) << "the colour factor may exceed 1";
    ASSERT_NE(m.specularTexture, kNoTexture);
    ASSERT_NE(m.specularColorTexture, kNoTexture);
    EXPECT_EQ(scene.textures[static_cast<size_t>(m.specularTexture)].colorSpace, ColorSpace::Linear);
    EXPECT_EQ(scene.textures[static_cast<size_t>(m.specularColorTexture)].colorSpace, ColorSpace::Srgb);
    EXPECT_EQ(m.specularColorUv.scale, glm::vec2(4.0f));
    EXPECT_FLOAT_EQ(m.transmission, 0.75f);
    ASSERT_NE(m.transmissionTexture, kNoTexture);
    EXPECT_EQ(scene.textures[static_cast<size_t>(m.transmissionTexture)].colorSpace, ColorSpace::Linear);
    EXPECT_FLOAT_EQ(m.ior, 1.33f);
    EXPECT_FALSE(m.thinWalled) << "thicknessFactor 0.1";
    EXPECT_TRUE(m.unlit);
    const Material& thin = scene.materials[1];
    EXPECT_TRUE(thin.thinWalled) << "KHR_materials_volume without a thickness";
    EXPECT_EQ(thin.ior, 0.0f) << "the schema's one value below 1";
    EXPECT_FALSE(thin.unlit);
    const Material& plain = scene.materials[2];  // the glTF default: the extensions' defaults
    EXPECT_EQ(plain.specularFactor, 1.0f);
    EXPECT_EQ(plain.specularColorFactor, glm::vec3(1.0f));
    EXPECT_EQ(plain.transmission, 0.0f);
    EXPECT_EQ(plain.ior, 1.5f);
    EXPECT_TRUE(plain.thinWalled);
}

TEST(GltfLoaderMaterials, MalformedExtensionValuesAreErrorsNamingTheirPlace) {
    struct Case {
        json extensions;
        const char* error;
    };
    const Case cases[] = {
        {{{"KHR_materials_specular", {{"specularFactor", "high"}}}},
         "material 0, KHR_materials_specular: specularFactor is not a number"},
        {{{"KHR_materials_specular", {{"specularColorFactor", {1, 1}}}}},
         "KHR_materials_specular: specularColorFactor has 2 numbers, expected 3"},
        {{{"KHR_materials_transmission", {{"transmissionTexture", {{"index", -1}}}}}},
         "KHR_materials_transmission, transmissionTexture: index -1 is not a valid index"},
        {{{"KHR_materials_ior", {{"ior", "dense"}}}}, "material 0, KHR_materials_ior: ior is not a number"},
        {{{"KHR_materials_specular", {{"specularTexture", {{"index", 7}}}}}},
         "material 0, specularTexture: texture 7 does not exist"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.error);
        GltfBuilder b = quadWith({{"extensions", c.extensions}});
        EXPECT_NE(loadError(b).find(c.error), std::string::npos) << loadError(b);
    }
    GltfBuilder transform = quadWith({});
    const int tex = addImage(transform, logoPng());
    transform.json()["materials"][0] = {
        {"normalTexture", {{"index", tex}, {"extensions", {{"KHR_texture_transform", {{"offset", {1}}}}}}}}};
    EXPECT_NE(loadError(transform).find("material 0, normalTexture, KHR_texture_transform: offset must be an "
                                        "array of 2 numbers"),
              std::string::npos)
        << loadError(transform);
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
    EXPECT_EQ(scene.environment.decision,
              "3 punctual lights light the scene: no environment (--env adds one)");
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

// A floor and a wall meeting at a right angle, 2 m each way, the wall facing the floor: what a model's
// emissive parts light is mostly the rest of the model. The wall has material 0, the floor material 1
// (grey).
GltfBuilder wallOverFloor(const json& wallMaterial) {
    GltfBuilder b;
    const int wallPos = b.addVec3({{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}}, true);
    const int wallUv = b.addVec2({{0, 1}, {1, 1}, {1, 0}, {0, 0}});  // v = 0 at the top
    const int floorPos = b.addVec3({{0, 0, 0}, {0, 0, 2}, {2, 0, 2}, {2, 0, 0}}, true);
    b.addMaterial(wallMaterial);
    b.addMaterial(
        {{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1}}, {"metallicFactor", 0}}}});
    const int indices = b.addIndices(kQuadIndices);
    const int mesh =
        b.addMesh({GltfBuilder::primitive({{"POSITION", wallPos}, {"TEXCOORD_0", wallUv}}, indices, 0),
                   GltfBuilder::primitive({{"POSITION", floorPos}}, indices, 1)});
    b.addScene({b.addNode({{"mesh", mesh}})});
    return b;
}

// DamagedHelmet's case, which used to turn the default environment off: emissiveFactor 1 and an emissive
// texture black but for two texels (decals 0.44 m above the floor, facing it).
TEST(GltfLoaderLights, DecalsOnAnEmissiveTextureLeaveTheDefaultEnvironmentOn) {
    GltfBuilder b = wallOverFloor(json::object());
    std::vector<uint8_t> texels(16 * 16 * 4, 0);
    for (int x : {7, 8}) {
        uint8_t* p = &texels[static_cast<size_t>((12 * 16 + x) * 4)];
        p[0] = p[1] = p[2] = p[3] = 255;
    }
    const int tex = b.addTexture(rt::test::encodePng(16, 16, texels));
    b.json()["materials"][0] = {{"emissiveFactor", {1, 1, 1}}, {"emissiveTexture", {{"index", tex}}}};
    const Scene scene = loadBuilt(b);
    ASSERT_EQ(scene.emitters.size(), 1u) << "the triangle under the decals; the other one is black";
    EXPECT_NEAR(scene.emitters[0].power, 4.0f * 3.14159265f * 2.0f / 256.0f, 1e-5f) << "2 texels of 256";
    EXPECT_TRUE(scene.environment.isDefault);
    EXPECT_EQ(scene.environment.radiance, glm::vec3(1.0f));
    const std::string& why = scene.environment.decision;
    EXPECT_NE(why.find("the emitters are too weak to light the scene: 1 emissive triangle emits 0.0982 W and "
                       "gives the surfaces a mean irradiance 0.00099 times the default environment's"),
              std::string::npos)
        << why;
    EXPECT_NE(why.find("(threshold 0.04); a constant white environment (radiance 1) lights it"),
              std::string::npos)
        << why;
    EXPECT_TRUE(hasWarning(scene, why)) << "the default environment is announced";
}

TEST(GltfLoaderLights, AWallThatGlowsAllOverLightsTheFloorItFaces) {
    const Scene scene = loadBuilt(wallOverFloor({{"emissiveFactor", {1, 1, 1}}}));
    EXPECT_EQ(scene.emitters.size(), 2u);
    EXPECT_FALSE(scene.environment.isDefault);
    EXPECT_EQ(scene.environment.radiance, glm::vec3(0.0f));
    EXPECT_NE(
        scene.environment.decision.find("the scene is lit by its emitters: 2 emissive triangles emit 12.6 W "
                                        "and give the surfaces a mean irradiance 0.0952 times"),
        std::string::npos)
        << scene.environment.decision;
}

TEST(GltfLoaderLights, EnvNoneIsBlackAndEveryOverrideSaysWhy) {
    const GltfBuilder b = quadWith({});
    LoadOptions none;
    none.envNone = true;
    none.envColor = glm::vec3(2.0f);  // none wins
    const Scene black = loadBuilt(b, none);
    EXPECT_FALSE(black.environment.isDefault);
    EXPECT_EQ(black.environment.radiance, glm::vec3(0.0f));
    EXPECT_FALSE(black.environment.equirectMap.has_value());
    EXPECT_EQ(black.environment.decision, "--env none: no environment, misses are black");
    EXPECT_FALSE(hasWarning(black, "environment"));
    LoadOptions colour;
    colour.envColor = glm::vec3(0.5f, 0.25f, 0.125f);
    EXPECT_EQ(loadBuilt(b, colour).environment.decision,
              "--env (0.5, 0.25, 0.125) replaces the default rule");
    const Scene lamp = loadBuilt(wallOverFloor({{"emissiveFactor", {1, 1, 1}}}), colour);
    EXPECT_EQ(lamp.environment.radiance, colour.envColor) << "--env also wins over a scene's own light";
    EXPECT_TRUE(loadBuilt(b).environment.decision.starts_with("no emissive triangle and no punctual light"));
}

}  // namespace
}  // namespace rt::scene
