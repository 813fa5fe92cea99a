// libFuzzer entry for the glTF loader: any bytes, as .glb when they start with the GLB magic and as .gltf
// text otherwise. A SceneError is the expected outcome for bad input; anything else escaping, a sanitizer
// report, a timeout or running out of the RSS limit is a bug.

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "engine/scene/gltf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    rt::scene::LoadOptions options;
    // Small limits keep each input cheap; they are checked before the allocations they bound.
    options.maxTriangles = 1u << 20;
    options.maxFileBytes = 16u << 20;
    options.maxTextureBytes = 64u << 20;
    const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    try {
        // External URIs resolve against a folder that does not exist, so inputs cannot reach real files
        // through relative paths.
        rt::scene::loadSceneFromMemory({data, size}, binary, binary ? "fuzz.glb" : "fuzz.gltf",
                                       "/nonexistent-rendertool-fuzz", options);
    } catch (const rt::scene::SceneError&) {
    }
    return 0;
}
