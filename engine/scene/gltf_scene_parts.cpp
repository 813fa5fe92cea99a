#include "engine/scene/gltf_scene_parts.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/scene/camera.h"
#include "engine/scene/emitters.h"

namespace rt::scene::detail {
namespace {

constexpr float kHalfPi = 1.57079632679f;

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// -1 when the node places no light.
int nodeLight(const tinygltf::Node& node, const Loc& loc) {
    auto it = node.extensions.find("KHR_lights_punctual");
    if (it == node.extensions.end() || !it->second.IsObject()) return -1;
    const tinygltf::Value& index = it->second.Get("light");
    if (!index.IsNumber()) loc.fail("KHR_lights_punctual names no light");
    const double value = index.GetNumberAsDouble();
    if (!(value >= 0.0 && value < 1e9))
        loc.fail("KHR_lights_punctual light " + std::to_string(value) + " is invalid");
    return static_cast<int>(value);
}

glm::vec3 lightColor(const tinygltf::Light& light, const Loc& loc) {
    if (light.color.empty()) return glm::vec3(1.0f);
    if (light.color.size() != 3)
        loc.fail("color has " + std::to_string(light.color.size()) + " numbers, expected 3");
    glm::vec3 c(static_cast<float>(light.color[0]), static_cast<float>(light.color[1]),
                static_cast<float>(light.color[2]));
    if (!finite(c)) loc.fail("color is NaN or infinite");
    return glm::max(c, 0.0f);
}

void spotCone(const tinygltf::Light& light, PunctualLight& out, const Loc& loc, Diagnostics& diag) {
    float inner = static_cast<float>(light.spot.innerConeAngle);
    float outer = static_cast<float>(light.spot.outerConeAngle);
    if (!std::isfinite(inner) || !std::isfinite(outer)) loc.fail("spot cone angle is NaN or infinite");
    float fixedOuter = std::clamp(outer, 1e-4f, kHalfPi);
    float fixedInner = std::clamp(inner, 0.0f, fixedOuter * 0.9999f);
    if (fixedOuter != outer || fixedInner != inner) {
        diag.warn(loc, "spot cone angles must satisfy 0 <= inner < outer <= pi/2; clamped");
    }
    out.innerConeAngle = fixedInner;
    out.outerConeAngle = fixedOuter;
}

bool convertLight(const tinygltf::Light& light, PunctualLight& out, const Loc& loc, Diagnostics& diag) {
    if (light.type == "point") {
        out.type = LightType::Point;
    } else if (light.type == "spot") {
        out.type = LightType::Spot;
        spotCone(light, out, loc, diag);
    } else if (light.type == "directional") {
        out.type = LightType::Directional;
    } else {
        diag.warn(loc, "type \"" + light.type + "\" is unknown; light skipped");
        return false;
    }
    if (!std::isfinite(light.intensity) || !std::isfinite(light.range))
        loc.fail("intensity or range is NaN or infinite");
    out.name = light.name;
    out.intensity = lightColor(light, loc) * static_cast<float>(std::max(light.intensity, 0.0));
    out.range = static_cast<float>(std::max(light.range, 0.0));
    return true;
}

const tinygltf::Camera& checkedCamera(const tinygltf::Model& model, int index, const Loc& loc) {
    if (index < 0 || static_cast<size_t>(index) >= model.cameras.size()) {
        loc.fail("camera " + std::to_string(index) + " does not exist (the file has " +
                 std::to_string(model.cameras.size()) + ")");
    }
    return model.cameras[static_cast<size_t>(index)];
}

bool usablePerspective(const tinygltf::Camera& camera, const Loc& loc) {
    if (camera.type != "perspective") return false;
    const double yfov = camera.perspective.yfov;
    if (!(yfov > 0.0 && yfov < 3.14159)) loc.fail("yfov " + std::to_string(yfov) + " is not in (0, pi)");
    return true;
}

// The first node (in hierarchy order) that places camera `wanted`, or any perspective camera when
// wanted < 0. Returns the node, or -1.
int findCameraNode(const tinygltf::Model& model, const SceneNodes& nodes, int wanted, Diagnostics& diag) {
    for (int n : nodes.order) {
        const int cam = model.nodes[static_cast<size_t>(n)].camera;
        if (cam < 0) continue;
        Loc loc = Loc().with("node", n);
        const tinygltf::Camera& camera = checkedCamera(model, cam, loc);
        if (wanted >= 0 && cam != wanted) continue;
        if (wanted >= 0) return n;
        if (usablePerspective(camera, loc.with("camera", cam))) return n;
        // Orthographic cameras get their warning once the camera is chosen (gltf_unrendered.cpp).
        if (camera.type != "orthographic") {
            diag.warn(loc.with("camera", cam),
                      "type \"" + camera.type + "\" is not supported; camera not used");
        }
    }
    return -1;
}

Camera fileCamera(const tinygltf::Model& model, const SceneNodes& nodes, int node, const glm::vec3& focus) {
    const int index = model.nodes[static_cast<size_t>(node)].camera;
    const tinygltf::PerspectiveCamera& p = model.cameras[static_cast<size_t>(index)].perspective;
    const float aspect =
        std::isfinite(p.aspectRatio) && p.aspectRatio > 0.0 ? static_cast<float>(p.aspectRatio) : 0.0f;
    Camera camera = cameraFromNode(nodes.worldFromNode[static_cast<size_t>(node)], static_cast<float>(p.yfov),
                                   aspect, focus);
    camera.gltfCamera = index;
    camera.gltfNode = node;
    return camera;
}

}  // namespace

std::vector<PunctualLight> placeLights(const tinygltf::Model& model, const SceneNodes& nodes,
                                       Diagnostics& diag) {
    std::vector<PunctualLight> lights;
    for (int n : nodes.order) {
        Loc loc = Loc().with("node", n);
        const int index = nodeLight(model.nodes[static_cast<size_t>(n)], loc);
        if (index < 0) continue;
        if (static_cast<size_t>(index) >= model.lights.size()) {
            loc.fail("light " + std::to_string(index) + " does not exist (the file has " +
                     std::to_string(model.lights.size()) + ")");
        }
        PunctualLight light;
        if (!convertLight(model.lights[static_cast<size_t>(index)], light, Loc().with("light", index), diag))
            continue;
        const glm::dmat4& world = nodes.worldFromNode[static_cast<size_t>(n)];
        light.position = glm::vec3(world[3]);
        glm::vec3 direction = glm::vec3(glm::dmat3(world) * glm::dvec3(0, 0, -1));
        if (!(glm::length(direction) > 0.0f)) {
            diag.warn(loc, "singular transform; light skipped");
            continue;
        }
        light.direction = glm::normalize(direction);
        light.gltfLight = index;
        light.gltfNode = n;
        lights.push_back(light);
    }
    return lights;
}

Camera chooseCamera(const tinygltf::Model& model, const SceneNodes& nodes, const Scene& scene,
                    const LoadOptions& options, int sceneIndex, Diagnostics& diag) {
    const glm::vec3 centre = 0.5f * (scene.boundsMin + scene.boundsMax);
    Camera camera;
    if (options.cameraIndex) {
        const int wanted = *options.cameraIndex;
        Loc optionLoc("--camera-index " + std::to_string(wanted));
        if (wanted < 0 || static_cast<size_t>(wanted) >= model.cameras.size()) {
            optionLoc.fail("the file has " + std::to_string(model.cameras.size()) + " cameras");
        }
        if (!usablePerspective(model.cameras[static_cast<size_t>(wanted)], optionLoc)) {
            optionLoc.fail("camera " + std::to_string(wanted) +
                           " is orthographic; only perspective cameras are supported");
        }
        const int node = findCameraNode(model, nodes, wanted, diag);
        if (node < 0)
            optionLoc.fail("no node of scene " + std::to_string(sceneIndex) + " places camera " +
                           std::to_string(wanted));
        camera = fileCamera(model, nodes, node, centre);
    } else if (int node = findCameraNode(model, nodes, -1, diag); node >= 0) {
        camera = fileCamera(model, nodes, node, centre);
    } else if (options.lookFrom && options.lookAt && options.fovDegrees) {
        // Everything the default camera would choose is overridden: skip its rays through the scene.
        camera = frameBounds(scene.boundsMin, scene.boundsMax, options.aspect);
    } else {
        camera = defaultCamera(scene, options.aspect);
    }
    const std::string problem =
        applyCameraOverrides(camera, {options.lookFrom, options.lookAt, options.up, options.fovDegrees});
    if (!problem.empty()) throw InputError(problem);
    return camera;
}

namespace {

std::string formatNumber(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", value);
    return text;
}

std::string colourText(const glm::vec3& c) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.3g, %.3g, %.3g)", c.r, c.g, c.b);
    return text;
}

}  // namespace

Environment chooseEnvironment(const Scene& scene, const LoadOptions& options, Diagnostics& diag) {
    Environment env;
    if (options.envNone) {
        env.decision = "--env none: no environment, misses are black";
        return env;
    }
    if (options.envColor) {
        const glm::vec3& c = *options.envColor;
        if (!finite(c) || glm::any(glm::lessThan(c, glm::vec3(0.0f))))
            throw InputError("--env colour must be finite and not negative");
    }
    if (options.envMap) {
        const std::filesystem::path& map = *options.envMap;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(map, ec))
            throw InputError("--env " + map.string() + ": no such file");
        std::string ext = map.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(),
                       [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
        if (ext != ".exr")
            throw InputError("--env " + map.string() + ": an environment map must be an .exr file");
        env.equirectMap = map;
        env.radiance = options.envColor.value_or(glm::vec3(1.0f));
        env.decision =
            "--env " + map.string() + " x " + colourText(env.radiance) + " replaces the default rule";
        return env;
    }
    if (options.envColor) {
        env.radiance = *options.envColor;
        env.decision = "--env " + colourText(env.radiance) + " replaces the default rule";
        return env;
    }
    if (!scene.lights.empty()) {
        const size_t count = scene.lights.size();
        env.decision = std::to_string(count) +
                       (count == 1 ? " punctual light lights" : " punctual lights light") +
                       " the scene: no environment (--env adds one)";
        return env;
    }
    // The default environment is added unless the scene's own emitters light it. "Light it" is measured
    // against what that environment would do: radiance 1 from every direction gives an unoccluded surface
    // irradiance pi, so estimateEmitterLighting's mean irradiance over all surfaces, divided by pi, says
    // how bright the scene would look by its emitters alone next to the default (a ratio of powers over
    // areas, the same in any unit of length). The built-in Cornell box (a 1.3 x 1.05 light of radiance
    // (17, 12, 4) in a 5.5 box) scores 0.084: its light is what lights it. A wall whose emissive texture is
    // black but for two decal texels (DamagedHelmet's case), facing a floor, scores 0.00099
    // (tests/unit/test_gltf_loader_materials.cpp), and decals on a convex model, shining away from all of
    // it, score 0. Emissive text labels beside the objects they name (Khronos's TransmissionTest: 36
    // triangles, 0.82 W) score 0.020: a glTF viewer shows such a model under its environment, and lit by
    // the labels alone it renders nearly black. The threshold sits between them and the Cornell box, a
    // factor of 2 from each (a scene lit by a light half as bright as the Cornell box's gets the default
    // environment too: --env none takes it away). glTF caps emissiveFactor at 1, so without KHR_materials_emissive_strength an emitter
    // reaches the threshold only where it fills a sizeable part of what the surfaces see (a wall glowing
    // all over at radiance 1, facing the floor, scores 0.095, its form factor's 0.1 less the softening
    // where they meet).
    constexpr double kSelfLitRatio = 0.04;
    const EmitterLighting lighting = estimateEmitterLighting(scene);
    const bool one = scene.emitters.size() == 1;
    std::string measured = std::to_string(scene.emitters.size());
    measured += one ? " emissive triangle emits " : " emissive triangles emit ";
    measured += formatNumber(lighting.powerW) + (one ? " W and gives" : " W and give");
    measured += " the surfaces a mean irradiance " + formatNumber(lighting.ratioToEnvironment);
    measured += " times the default environment's (threshold " + formatNumber(kSelfLitRatio) + ")";
    if (!scene.emitters.empty() && lighting.ratioToEnvironment >= kSelfLitRatio) {
        env.decision = "the scene is lit by its emitters: " + measured + "; no environment (--env adds one)";
        return env;
    }
    env.radiance = glm::vec3(1.0f);
    env.isDefault = true;
    env.decision = (scene.emitters.empty() ? std::string("no emissive triangle and no punctual light")
                                           : "the emitters are too weak to light the scene: " + measured) +
                   "; a constant white environment (radiance 1) lights it (--env changes it)";
    diag.warn(Loc(), env.decision);
    return env;
}

}  // namespace rt::scene::detail
