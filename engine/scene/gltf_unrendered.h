#pragma once

// Warnings for what a glTF file holds that the renderer loads but does not show as the file means it:
// one per object, naming it. Skins (the bind pose is shown), animations (not played), morph targets (at
// which weights they are shown), orthographic cameras (which camera is used instead) and
// KHR_materials_variants (the default materials are shown). Extensions used but not rendered are warned
// about when the extensions are checked (gltf_loader.cpp).

#include "engine/scene/diagnostics.h"
#include "engine/scene/gltf_nodes.h"
#include "engine/scene/scene.h"

namespace tinygltf {
class Model;
}

namespace rt::scene::detail {

// `camera` is the one chosen, named in the warning for each orthographic camera of the scene.
void warnUnrendered(const tinygltf::Model& model, const SceneNodes& nodes, const Camera& camera,
                    Diagnostics& diag);

}  // namespace rt::scene::detail
