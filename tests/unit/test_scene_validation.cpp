// The node-forest check on its own, and the consistency check that guards the GPU upload.

#include <gtest/gtest.h>

#include "engine/scene/scene_validation.h"

namespace rt::scene {
namespace {

TEST(SceneValidation, AForestIsVisitedParentsFirst) {
    const std::vector<std::vector<int>> children = {{1, 2}, {3}, {}, {}, {}};
    const NodeForest forest = checkNodeForest(children, {0, 4});
    EXPECT_EQ(forest.error, "");
    EXPECT_EQ(forest.order, (std::vector<int>{0, 1, 3, 2, 4}));
    EXPECT_EQ(forest.parent, (std::vector<int>{-1, 0, 0, 1, -1}));
}

TEST(SceneValidation, UnreachedNodesStayOutEvenWhenTheyFormACycle) {
    const std::vector<std::vector<int>> children = {{}, {2}, {1}};
    const NodeForest forest = checkNodeForest(children, {0});
    EXPECT_EQ(forest.error, "");
    EXPECT_EQ(forest.parent[1], -2);
}

TEST(SceneValidation, EveryViolationIsOneSentenceNamingTheNodes) {
    EXPECT_EQ(checkNodeForest({{1}, {0}}, {0}).error,
              "node 1: child 0 is also its ancestor (cycle in the node graph)");
    EXPECT_EQ(checkNodeForest({{1}, {}, {1}}, {0, 2}).error,
              "node 1 is listed twice: a child of node 0 and a child of node 2");
    EXPECT_EQ(checkNodeForest({{1}, {}}, {0, 1}).error,
              "node 1 is listed twice: a child of node 0 and a root of the scene");
    EXPECT_EQ(checkNodeForest({{}, {0}}, {0, 1}).error,
              "node 0 is listed twice: a root of the scene and a child of node 1");
    EXPECT_EQ(checkNodeForest({{5}}, {0}).error, "node 0: child 5 does not exist (the file has 1 nodes)");
    EXPECT_EQ(checkNodeForest({{}}, {-3}).error, "node -3 does not exist (the file has 1 nodes)");
}

TEST(SceneValidation, ADeepChainDoesNotOverflowTheStack) {
    std::vector<std::vector<int>> children(200000);
    for (int i = 0; i + 1 < 200000; ++i) children[static_cast<size_t>(i)] = {i + 1};
    const NodeForest forest = checkNodeForest(children, {0});
    EXPECT_EQ(forest.error, "");
    EXPECT_EQ(forest.order.size(), 200000u);
}

Scene tinyScene() {
    Scene s;
    s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    s.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    s.texcoords = {{0, 0}, {1, 0}, {0, 1}};
    s.triangles = {{0, 1, 2}};
    s.triangleMaterials = {0};
    s.materials = {Material{}};
    s.boundsMin = glm::vec3(0);
    s.boundsMax = glm::vec3(1, 1, 0);
    return s;
}

TEST(SceneValidation, AConsistentSceneHasNoProblems) {
    EXPECT_TRUE(findSceneProblems(tinyScene()).empty());
}

TEST(SceneValidation, BrokenInvariantsAreFound) {
    auto problemWith = [](auto mutate) {
        Scene s = tinyScene();
        mutate(s);
        std::vector<std::string> problems = findSceneProblems(s);
        return problems.empty() ? std::string() : problems.front();
    };
    EXPECT_NE(problemWith([](Scene& s) { s.triangles[0].z = 3; }), "");
    EXPECT_NE(problemWith([](Scene& s) { s.triangleMaterials[0] = 1; }), "");
    EXPECT_NE(problemWith([](Scene& s) { s.normals.pop_back(); }), "");
    EXPECT_NE(problemWith([](Scene& s) { s.positions[1].x = std::nanf(""); }), "");
    EXPECT_NE(problemWith([](Scene& s) { s.boundsMax.x = 0.5f; }), "");
    EXPECT_NE(problemWith([](Scene& s) { s.materials[0].baseColorTexture = 0; }), "");
    EXPECT_NE(problemWith([](Scene& s) {
                  s.textures.push_back(Texture{});
                  s.textures[0].width = 2;
                  s.textures[0].height = 2;
              }),
              "");
    EXPECT_NE(problemWith([](Scene& s) {
                  s.textures.push_back(Texture{"n", 1, 1, {0, 0, 0, 0}});
                  s.materials[0].normalTexture = 0;
              }),
              "")
        << "a normal map needs tangents";
    EXPECT_NE(problemWith([](Scene& s) { s.materials.clear(); }), "");
    EXPECT_NE(problemWith([](Scene& s) { s.colors.resize(2); }), "") << "colours: none or one per vertex";
    EXPECT_NE(problemWith([](Scene& s) { s.texcoords1.resize(4); }), "");
    EXPECT_NE(problemWith([](Scene& s) { s.materials[0].transmissionTexture = 2; }), "");
    EXPECT_NE(problemWith([](Scene& s) { s.materials[0].specularColorTexture = 0; }), "");
}

TEST(SceneValidation, OptionalVertexArraysMayBeEmptyOrFull) {
    Scene s = tinyScene();
    s.colors.assign(3, glm::vec4(1.0f));
    s.texcoords1.assign(3, glm::vec2(0.0f));
    EXPECT_TRUE(findSceneProblems(s).empty());
}

// The light table uploaded for the path tracer trusts these.
TEST(SceneValidation, EmittersMustNameEmissiveTrianglesInOrderWithPower) {
    auto emitting = [] {
        Scene s = tinyScene();
        s.positions.push_back({1, 1, 0});
        s.normals.push_back({0, 0, 1});
        s.texcoords.push_back({1, 1});
        s.triangles.push_back({1, 3, 2});
        s.triangleMaterials.push_back(0);
        s.materials[0].emissive = glm::vec3(1.0f);
        s.emitters = {{0, 1.5f}, {1, 1.5f}};
        return s;
    };
    EXPECT_TRUE(findSceneProblems(emitting()).empty());
    auto problemWith = [&](auto mutate) {
        Scene s = emitting();
        mutate(s);
        std::vector<std::string> problems = findSceneProblems(s);
        return problems.empty() ? std::string() : problems.front();
    };
    EXPECT_EQ(problemWith([](Scene& s) { s.emitters[1].triangle = 5; }), "emitter 1 names triangle 5 of 2");
    EXPECT_EQ(problemWith([](Scene& s) { std::swap(s.emitters[0], s.emitters[1]); }),
              "emitter 1 is out of triangle order");
    EXPECT_EQ(problemWith([](Scene& s) { s.emitters[0].power = 0.0f; }), "emitter 0 has power 0.000000");
    EXPECT_EQ(problemWith([](Scene& s) { s.emitters[0].power = std::nanf(""); }), "emitter 0 has power nan");
    EXPECT_EQ(problemWith([](Scene& s) { s.materials[0].emissive = glm::vec3(0.0f); }),
              "emitter 0: the material of triangle 0 does not emit");
}

}  // namespace
}  // namespace rt::scene
