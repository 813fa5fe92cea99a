#pragma once

// The scene's area lights: which triangles emit and how much power each one emits, integrated over the
// emissive texture; and how strongly they light the scene compared with the default environment, which
// is what decides whether that environment is added (gltf_scene_parts.cpp, chooseEnvironment).

#include <cstdint>
#include <vector>

#include "engine/scene/scene.h"

namespace rt::scene {

// Per-triangle integration of the emissive texture: exact over the texels (box-filtered, each texel
// weighed by the area of the triangle it covers), on the finest mip level where the triangle's UV
// bounding box spans at most this many texels. No triangle costs more, none misses a texel it covers,
// and a large triangle still counts a one-texel decal, through the coarser level's mean. Bilinear
// filtering, as the renderer samples, would add light within half a texel of a decal's edge; the power
// leaves that out.
inline constexpr uint32_t kEmissionTexelsPerTriangle = 16;

// Scene::emitters: every triangle whose material emits, with power = area x pi x the mean over the
// triangle of emissive (factor x strength) x emissive texture (sRGB decoded, through the slot's texture
// transform and texCoord set), averaged over R, G and B. Triangles whose emission integrates to zero are
// left out. Reads positions, triangles, triangleMaterials, materials, textures, texcoords and
// texcoords1; visits the triangles of emissive materials only (one pass over triangleMaterials finds
// them), and reads only the textures they use.
std::vector<Emitter> findEmitters(const Scene& scene);

// How strongly the emitters light the scene's surfaces, against what the default environment (constant
// radiance 1, so irradiance pi on an unoccluded surface) would give them.
struct EmitterLighting {
    double powerW = 0.0;               // the sum of Emitter::power
    double meanIrradiance = 0.0;       // W/m^2, averaged over the area of all triangles
    double ratioToEnvironment = 0.0;   // meanIrradiance / pi
    uint32_t receiverSamples = 0;      // points the mean was taken over
    uint32_t emitterSamples = 0;       // points on the emitters each receiver sums
};

// Estimates EmitterLighting from kReceiverSamples points spread over the scene's surfaces by area and
// kEmitterSamples points spread over the emitters by power. Each emitter point is a Lambertian patch of
// the triangle's mean radiance (irradiance (power / pi) cos cos / (d^2 + patch area / pi), the on-axis
// disk formula, so a receiver next to a light sees at most pi x its radiance); occlusion is ignored. A
// closed room gets roughly its light's power over its area; light from the outside of a convex model
// reaches none of its surfaces. Zero when the scene has no emitters.
inline constexpr uint32_t kReceiverSamples = 1024;
inline constexpr uint32_t kEmitterSamples = 256;
EmitterLighting estimateEmitterLighting(const Scene& scene);

}  // namespace rt::scene
