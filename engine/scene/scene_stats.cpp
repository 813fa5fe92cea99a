#include "engine/scene/scene_stats.h"

#include <algorithm>
#include <cstdio>

namespace rt::scene {
namespace {

std::string vec(const glm::vec3& v) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.4g, %.4g, %.4g)", v.x, v.y, v.z);
    return text;
}

std::string ms(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", value);
    return text;
}

std::string environmentText(const Environment& env) {
    std::string text = env.isDefault ? "default " : "";
    if (env.equirectMap) return text + "map " + env.equirectMap->string() + " x " + vec(env.radiance);
    return text + "constant " + vec(env.radiance);
}

std::string cameraText(const Camera& camera) {
    char fov[32];
    std::snprintf(fov, sizeof fov, "%.1f", glm::degrees(camera.fovYRadians));
    std::string source = camera.fromFile ? "glTF camera " + std::to_string(camera.gltfCamera) + " (node " +
                                               std::to_string(camera.gltfNode) + ")"
                         : camera.framedInside ? std::string("default, inside the scene")
                                               : std::string("default, framing the bounds");
    if (camera.overridden) source += ", overridden";
    return source + ", from " + vec(camera.position) + " at " + vec(camera.target) + ", fov " + fov + " deg";
}

}  // namespace

std::string withThousands(uint64_t value) {
    const std::string digits = std::to_string(value);
    std::string out;
    for (size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

std::string humanBytes(uint64_t bytes) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
    double value = static_cast<double>(bytes);
    int unit = 0;
    while (value >= 1024.0 && unit < 4) {
        value /= 1024.0;
        ++unit;
    }
    char text[32];
    std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.2f %s", value, units[unit]);
    return text;
}

GpuFootprint gpuFootprint(const Scene& scene) {
    const uint64_t v = scene.positions.size();
    const uint64_t t = scene.triangles.size();
    GpuFootprint f;
    const uint64_t vertexBuffers[] = {v * 16,
                                      v * 16,
                                      v * 8,
                                      scene.tangents.empty() ? 0 : v * 16,
                                      scene.colors.empty() ? 0 : v * 16,
                                      scene.texcoords1.empty() ? 0 : v * 8};
    const uint64_t triangleBuffers[] = {t * 16, t * 4, t * 48};
    const uint64_t nodes = t > 0 ? 2 * t - 1 : 0;
    const uint64_t bvhBuffers[] = {nodes * 64, t * 32, t * 12 * 2};
    for (uint64_t b : vertexBuffers) f.vertexBytes += b;
    for (uint64_t b : triangleBuffers) f.triangleBytes += b;
    for (uint64_t b : bvhBuffers) f.bvhBytes += b;
    uint64_t largest = std::max({*std::max_element(std::begin(vertexBuffers), std::end(vertexBuffers)),
                                 *std::max_element(std::begin(triangleBuffers), std::end(triangleBuffers)),
                                 *std::max_element(std::begin(bvhBuffers), std::end(bvhBuffers))});
    for (const Texture& tex : scene.textures) {
        const uint64_t texels = uint64_t{tex.width} * tex.height * 4;
        f.textureBytes += tex.wantsMipmaps ? texels + texels / 3 : texels;
    }
    f.otherBytes =
        scene.materials.size() * 96 + scene.lights.size() * 64 + emissiveTriangles(scene).size() * 8;
    f.largestBufferBytes = largest;
    return f;
}

uint64_t sceneGpuBytes(const Scene& scene) {
    return gpuFootprint(scene).totalBytes();
}

std::string formatLoadStats(const Scene& scene) {
    const LoadStats& s = scene.stats;
    const LoadPhaseTimes& t = s.times;
    std::string out;
    out += "scene      " + scene.sourcePath.filename().string() +
           (scene.gltfScene >= 0 ? " (glTF scene " + std::to_string(scene.gltfScene) + ")" : "") + "\n";
    out += "triangles  " + withThousands(s.triangleCount) + " of " + withThousands(s.sourceTriangleCount) +
           " in the file (dropped " + withThousands(s.droppedNonFiniteTriangles) + " non-finite, " +
           withThousands(s.droppedDegenerateTriangles) + " zero-area), vertices " +
           withThousands(s.vertexCount) + "\n";
    out += "meshes     " + std::to_string(s.meshCount) + " (" + std::to_string(s.meshInstanceCount) +
           " instances), nodes " + std::to_string(s.nodeCount) + ", materials " +
           std::to_string(s.materialCount) + ", textures " + std::to_string(s.textureCount) + "\n";
    out += "lights     " + std::to_string(s.punctualLightCount) + " punctual, " +
           withThousands(s.emissiveTriangleCount) + " emissive triangles; environment " +
           environmentText(scene.environment) + "\n";
    if (!scene.environment.decision.empty()) out += "           " + scene.environment.decision + "\n";
    out += "bounds     " + vec(scene.boundsMin) + " .. " + vec(scene.boundsMax) + "\n";
    out += "camera     " + cameraText(scene.camera) + "\n";
    out += "gpu size   " + humanBytes(sceneGpuBytes(scene)) + " estimated\n";
    out += "load time  " + ms(t.totalMs) + " ms: read " + ms(t.readMs) + ", parse " + ms(t.parseMs) +
           ", textures " + ms(t.texturesMs) + ", geometry " + ms(t.geometryMs) + ", finish " +
           ms(t.finishMs) + " (" + humanBytes(s.fileBytes) + " read)";
    return out;
}

}  // namespace rt::scene
