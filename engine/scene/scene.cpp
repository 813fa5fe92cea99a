#include "engine/scene/scene.h"

#include <cmath>

namespace rt::scene {

SceneError::SceneError(const std::filesystem::path& file, const std::string& detail)
    : std::runtime_error(file.string() + ": " + detail), file_(file), detail_(detail) {}

// KHR_texture_transform: translation * rotation * scale, with rotation = [cos sin; -sin cos] (rows). That
// is the transpose of the GLSL in the extension's README, and what its sample model TextureTransformTest
// calls correct (its green marker) and implementations do (KhronosGroup/glTF issue 1563).
glm::vec3 TextureTransform::row0() const {
    return {std::cos(rotation) * scale.x, std::sin(rotation) * scale.y, offset.x};
}

glm::vec3 TextureTransform::row1() const {
    return {-std::sin(rotation) * scale.x, std::cos(rotation) * scale.y, offset.y};
}

glm::vec2 TextureTransform::apply(glm::vec2 uv) const {
    const glm::vec3 p(uv, 1.0f);
    return {glm::dot(row0(), p), glm::dot(row1(), p)};
}

bool TextureTransform::isIdentity() const {
    return offset == glm::vec2(0.0f) && rotation == 0.0f && scale == glm::vec2(1.0f);
}

bool isEmissive(const Material& material) {
    return material.emissive.r > 0.0f || material.emissive.g > 0.0f || material.emissive.b > 0.0f;
}

std::vector<uint32_t> emissiveTriangles(const Scene& scene) {
    std::vector<uint32_t> result;
    result.reserve(scene.emitters.size());
    for (const Emitter& e : scene.emitters) result.push_back(e.triangle);
    return result;
}

}  // namespace rt::scene
