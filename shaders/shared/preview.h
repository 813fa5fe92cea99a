// Layouts shared by the preview renderer's passes (shaders/preview/*.comp, engine/passes/camera_rays_pass,
// engine/passes/preview_shade_pass). The preview traces primary rays through the GPU-built BVH and shades
// them with an eye light; it is the default job until the wavefront path tracer lands.
#ifndef RT_SHARED_PREVIEW_H
#define RT_SHARED_PREVIEW_H
#include "prelude.h"

RT_GPU_BEGIN

RT_GPU_CONST kPreviewWorkgroupSize = 64;

// A pinhole camera as an orthogonal basis; right and up are pre-scaled by tan(fovY / 2) (right also by
// the aspect ratio), so the ray through image coordinates (u, v) in [-1, 1]^2 is forward + u*right + v*up.
struct CameraRaysPush {
    vec4 origin;   // xyz world position
    vec4 forward;  // xyz unit
    vec4 right;
    vec4 up;
    RtDeviceAddress rays;  // width * height gpu::Ray, one per pixel, row-major, top row first
    uint width;
    uint height;
    uint sampleIndex;  // selects the sub-pixel jitter, keyed by (pixel, sample, dimension, seed)
    uint seed;
    uint pad0;
    uint pad1;
};

struct PreviewMaterial {
    vec4 baseColor;  // linear RGBA factor (textures are not sampled by the preview)
    vec4 emissive;   // rgb radiance, w unused
};

// The shade pass reads its inputs through texel views (engine/passes/preview_shade_pass.h): the scene's
// geometry texels (set 0), the rays (set 1, a RayBuffer) and set 2 = binding 0 hits (gpu::Hit as RGBA32UI),
// 1 vec4 normal per vertex (world space), 2 uint material id per triangle, 3 PreviewMaterial per material
// (two RGBA32F texels), 4 the image accumulated so far.
struct PreviewShadePush {
    RtDeviceAddress image;  // pixelCount vec4, accumulated: image += weight * radiance
    RtDeviceAddress pad0;
    vec4 environment;  // rgb radiance seen by rays that miss
    uint pixelCount;
    float sampleWeight;  // 1 / samples per pixel
    uint pad1;
    uint pad2;
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::CameraRaysPush) == 96);
static_assert(sizeof(rt::gpu::PreviewMaterial) == 32);
static_assert(sizeof(rt::gpu::PreviewShadePush) == 48);
#endif
#endif
