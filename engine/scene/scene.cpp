#include "engine/scene/scene.h"

namespace rt::scene {

SceneError::SceneError(const std::filesystem::path& file, const std::string& detail)
    : std::runtime_error(file.string() + ": " + detail), file_(file), detail_(detail) {}

bool isEmissive(const Material& material) {
    return material.emissive.r > 0.0f || material.emissive.g > 0.0f || material.emissive.b > 0.0f;
}

std::vector<uint32_t> emissiveTriangles(const Scene& scene) {
    std::vector<bool> emits(scene.materials.size());
    for (size_t m = 0; m < scene.materials.size(); ++m) emits[m] = isEmissive(scene.materials[m]);
    std::vector<uint32_t> result;
    for (size_t t = 0; t < scene.triangleMaterials.size(); ++t) {
        uint32_t material = scene.triangleMaterials[t];
        if (material < emits.size() && emits[material]) result.push_back(static_cast<uint32_t>(t));
    }
    return result;
}

}  // namespace rt::scene
