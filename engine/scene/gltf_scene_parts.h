#pragma once

// The parts of a Scene that come after the geometry: punctual lights placed by nodes, the camera (from
// the file or framed) with the command-line overrides, and the environment.

#include "engine/scene/diagnostics.h"
#include "engine/scene/gltf_loader.h"
#include "engine/scene/gltf_nodes.h"
#include "engine/scene/scene.h"

namespace tinygltf {
class Model;
}

namespace rt::scene::detail {

std::vector<PunctualLight> placeLights(const tinygltf::Model& model, const SceneNodes& nodes,
                                       Diagnostics& diag);

// Needs the scene's bounds and geometry (for the default framing). Fails on bad --camera-index or
// overrides.
Camera chooseCamera(const tinygltf::Model& model, const SceneNodes& nodes, const Scene& scene,
                    const LoadOptions& options, int sceneIndex, Diagnostics& diag);

// Needs the lights and materials. Fails on a bad --env.
Environment chooseEnvironment(const Scene& scene, const LoadOptions& options, Diagnostics& diag);

}  // namespace rt::scene::detail
