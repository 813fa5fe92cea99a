// Layouts shared by the wavefront path tracer's passes (shaders/pt/*.comp, engine/passes/pt_*_pass,
// engine/render/wavefront_renderer) and its scene data (engine/shading/pt_scene_data).
//
// The wavefront form of Laine, Karras and Aila, "Megakernels Considered Harmful" (HPG 2013): a batch of
// paths in flight lives in structure-of-arrays buffers indexed by the path's *slot* (0 .. batch size);
// each stage is one compute pass over a queue of work, and queue lengths live in GPU counters from which
// the next stage's indirect dispatch is computed on the GPU, so a bounce never waits for the host.
//
// A path's identity is its index in the frame, path = sample * pixelCount + pixel; the batch holds paths
// [firstPath, firstPath + pathCount), slot = path - firstPath. Every random number is keyed by (pixel,
// sample, dimension, seed) (lib/rng.glsl, ptRandom below), never by slot, queue position or thread, so
// reordering a queue (ray sorting) or batching a frame differently cannot change a path.
//
// Descriptor sets of the pt passes:
//   set 0  the trace geometry (trace kernels only: lib/traverse.glsl)
//   set 1  the rays of the queue being traced or shaded (a RayBuffer: engine/trace/ray_buffer.h)
//   set 2  the scene's shading data, all texel buffers (kPtBinding* below; lib/pt_scene.glsl)
//   set 3  the frame: its constants (PtFrame) and the counters as uniform buffers, and texel views of the
//          path state and queues (kPtFrameBinding* below) for the reads: on lavapipe a texel fetch is a gather
//          where a buffer-reference load is a loop over the lanes per 64-bit word (a profile of pt_shade
//          put a quarter of its samples in the loads' lane loops); writes stay buffer-reference stores
//          (docs/bvh.md measured image stores dearer)
#ifndef RT_SHARED_PT_H
#define RT_SHARED_PT_H
#include "prelude.h"

RT_GPU_BEGIN

RT_GPU_CONST kPtWorkgroupSize = 64;
RT_GPU_CONST kPtSetRays = 1u;
RT_GPU_CONST kPtSetScene = 2u;
RT_GPU_CONST kPtSetFrame = 3u;

// Set 2 bindings. Every one holds at least one texel (a placeholder when the scene has no such data).
RT_GPU_CONST kPtBindingPositions = 0u;        // RGBA32F per vertex: world position (GpuSceneGeometry)
RT_GPU_CONST kPtBindingTriangles = 1u;        // RGBA32UI per triangle: vertex indices (GpuSceneGeometry)
RT_GPU_CONST kPtBindingNormals = 2u;          // RGBA32F per vertex: xyz shading normal, w = 0
RT_GPU_CONST kPtBindingTexcoords = 3u;        // RGBA32F per vertex: TEXCOORD_0.xy, TEXCOORD_1.zw
RT_GPU_CONST kPtBindingTangents = 4u;         // RGBA32F per vertex: xyz tangent, w = bitangent sign
RT_GPU_CONST kPtBindingColors = 5u;           // RGBA32F per vertex: COLOR_0 (linear), white if none
RT_GPU_CONST kPtBindingTriangleMaterials = 6u;  // R32UI per triangle
RT_GPU_CONST kPtBindingMaterials = 7u;        // RGBA32F, kPtMaterialTexels per material (layout below)
RT_GPU_CONST kPtBindingTextureTable = 8u;     // RGBA32UI per texture: (first texel, width, height, flags)
RT_GPU_CONST kPtBindingTextureTexels = 9u;    // RGBA8 UNORM: every texture's texels, one after another
RT_GPU_CONST kPtBindingLights = 10u;          // RGBA32F, kPtLightTexels per light (layout below)
RT_GPU_CONST kPtBindingTriangleLightPmf = 11u;  // R32F per triangle: its probability in the light choice
RT_GPU_CONST kPtBindingEnvTexels = 12u;       // RGBA32F, the equirectangular map, row-major, top row first
RT_GPU_CONST kPtBindingEnvMarginal = 13u;     // R32F, height + 1 entries: CDF over rows
RT_GPU_CONST kPtBindingEnvConditional = 14u;  // R32F, height * (width + 1): each row's CDF over columns
RT_GPU_CONST kPtSceneBindingCount = 15u;

// Set 3 bindings.
RT_GPU_CONST kPtFrameBindingConstants = 0u;    // uniform buffer: PtFrame
RT_GPU_CONST kPtFrameBindingCounters = 1u;     // uniform buffer: the kPtCounter* words
RT_GPU_CONST kPtFrameBindingQueueSlots0 = 2u;  // R32UI
RT_GPU_CONST kPtFrameBindingQueueSlots1 = 3u;  // R32UI
RT_GPU_CONST kPtFrameBindingHits = 4u;         // RGBA32UI, gpu::Hit
RT_GPU_CONST kPtFrameBindingThroughput = 5u;   // RGBA32F
RT_GPU_CONST kPtFrameBindingRadiance = 6u;     // RGBA32F
RT_GPU_CONST kPtFrameBindingShadowSlots = 7u;  // R32UI
RT_GPU_CONST kPtFrameBindingShadowContribution = 8u;  // RGBA32F
RT_GPU_CONST kPtFrameBindingAovAlbedo = 9u;    // RGBA32F
RT_GPU_CONST kPtFrameBindingAovNormalDepth = 10u;  // RGBA32F
RT_GPU_CONST kPtFrameBindingCount = 11u;

// Material, kPtMaterialTexels RGBA32F texels (engine/render/pt_scene_data.cpp writes them):
//   0  baseColorFactor (linear RGBA)
//   1  emissive rgb (factor x strength), w = alphaCutoff
//   2  metallic, roughness, normalScale, ior
//   3  specularColorFactor rgb, specularFactor
//   4  transmission, uintBitsToFloat(flags: kPtMaterial* bits), 0, 0
//   5 + 2k, 6 + 2k  texture slot k (kPtSlot*): (row0 of the UV transform, uintBitsToFloat(texture index
//                   or kPtNoTexture)), (row1, uintBitsToFloat(TEXCOORD set))
RT_GPU_CONST kPtMaterialTexels = 19u;
RT_GPU_CONST kPtSlotBaseColor = 0u;
RT_GPU_CONST kPtSlotMetallicRoughness = 1u;
RT_GPU_CONST kPtSlotEmissive = 2u;
RT_GPU_CONST kPtSlotNormal = 3u;
RT_GPU_CONST kPtSlotSpecular = 4u;
RT_GPU_CONST kPtSlotSpecularColor = 5u;
RT_GPU_CONST kPtSlotTransmission = 6u;
RT_GPU_CONST kPtSlotCount = 7u;
RT_GPU_CONST kPtNoTexture = 0xFFFFFFFFu;

RT_GPU_CONST kPtMaterialAlphaMask = 1u;    // alphaMode MASK: a hit counts where alpha >= alphaCutoff
RT_GPU_CONST kPtMaterialAlphaBlend = 2u;   // alphaMode BLEND: a hit counts with probability alpha
RT_GPU_CONST kPtMaterialDoubleSided = 4u;
RT_GPU_CONST kPtMaterialUnlit = 8u;        // KHR_materials_unlit
RT_GPU_CONST kPtMaterialThinWalled = 16u;  // transmission without refraction (no KHR_materials_volume)
RT_GPU_CONST kPtMaterialEmissive = 32u;    // emissive factor > 0 (its texture may still be black)

// Texture table flags (texel .w): wrap S in bits 0-1 and wrap T in bits 2-3 (0 repeat, 1 clamp to edge,
// 2 mirrored repeat, as scene::WrapMode), bit 4 nearest magnification, bit 5 sRGB-encoded colour.
RT_GPU_CONST kPtTextureNearest = 16u;
RT_GPU_CONST kPtTextureSrgb = 32u;

// Light, kPtLightTexels RGBA32F texels. The lights form one list, chosen in proportion to their power
// through Walker's alias table (t0.xy): [emissive triangles..., punctual lights..., environment].
//   0  alias probability, uintBitsToFloat(alias index), pmf (this light's probability), uintBitsToFloat(type)
//   1  triangle: uintBitsToFloat(triangle id); point/spot: position xyz, w = range (0 = unlimited)
//   2  spot/directional: direction the light travels xyz, w = cos(outer cone angle)
//   3  intensity rgb (W/sr for point and spot, W/m^2 for directional), w = cos(inner cone angle)
RT_GPU_CONST kPtLightTexels = 4u;
RT_GPU_CONST kPtLightTriangle = 0u;
RT_GPU_CONST kPtLightPoint = 1u;
RT_GPU_CONST kPtLightSpot = 2u;
RT_GPU_CONST kPtLightDirectional = 3u;
RT_GPU_CONST kPtLightEnvironment = 4u;

// Random-number dimensions: 0-1 the pixel jitter, then kPtDimsPerBounce per bounce (ptDimension).
RT_GPU_CONST kPtDimsPerBounce = 8u;
RT_GPU_CONST kPtDimLightChoice = 0u;
RT_GPU_CONST kPtDimLightPoint = 1u;  // and 2
RT_GPU_CONST kPtDimBsdf = 3u;        // 3, 4, 5
RT_GPU_CONST kPtDimRoulette = 6u;

// Counters (uint words of PtFrame::counters). The queue counts are reset by the pass before the one that
// appends (fill), the per-bounce figures are read back after each batch.
RT_GPU_CONST kPtCounterQueue0 = 0u;  // extension queue 0's length (queues alternate by bounce parity)
RT_GPU_CONST kPtCounterQueue1 = 1u;
RT_GPU_CONST kPtCounterShadow = 2u;
RT_GPU_CONST kPtCounterNonFinite = 3u;  // samples dropped for a NaN or infinite radiance
RT_GPU_CONST kPtCounterTruncated = 4u;  // rays whose traversal ended unfinished (lib/traverse.glsl)
RT_GPU_CONST kPtCounterBounceStats = 8u;  // then per bounce b: [8 + 2b] extension rays, [9 + 2b] shadow rays
RT_GPU_CONST kPtMaxDepth = 64u;
RT_GPU_CONST kPtCounterWords = 8u + 2u * (kPtMaxDepth + 1u);

// Indirect-dispatch arguments (uint words of the args buffer), written by pt_queue_args.comp.
RT_GPU_CONST kPtArgsExtend = 0u;       // VkDispatchIndirectCommand of the extension trace
RT_GPU_CONST kPtArgsShade = 3u;        // ... of the shade pass (same queue, its own workgroup size)
RT_GPU_CONST kPtArgsShadow = 6u;       // ... of the shadow trace
RT_GPU_CONST kPtArgsExtendOrder = 9u;  // (groupStride, groupCount) of the extension trace
RT_GPU_CONST kPtArgsShadowOrder = 11u; // ... of the shadow trace
RT_GPU_CONST kPtArgsWords = 16u;

// Scene and frame features, one specialization constant of every pt kernel (PtKernel: id 2; trace kernels:
// id kPtSpecFeaturesTrace, after lib/traverse.glsl's). A feature that is off compiles its code away: on
// lavapipe, code that no lane runs still costs its masked instructions (the alpha hook's mere presence in
// the traversal loop made extension rays 4.8x slower on the Cornell box), so each scene gets the pipelines
// of what it uses (WavefrontRenderer keeps one set per feature mask).
RT_GPU_CONST kPtFeatureTextures = 1u;       // some material samples a texture
RT_GPU_CONST kPtFeatureNormalMaps = 2u;     // some material has a normal texture
RT_GPU_CONST kPtFeatureEnvMap = 4u;         // the environment is an equirectangular map
RT_GPU_CONST kPtFeaturePunctual = 8u;       // KHR_lights_punctual lights
RT_GPU_CONST kPtFeatureEmitters = 16u;      // emissive triangles in the light list
RT_GPU_CONST kPtFeatureTransmission = 32u;  // some material transmits (KHR_materials_transmission)
RT_GPU_CONST kPtFeatureAlpha = 64u;         // some material is MASK or BLEND
RT_GPU_CONST kPtFeatureVertexColors = 128u; // COLOR_0 (else every vertex is white)
RT_GPU_CONST kPtFeatureMicrofacet = 256u;   // some material has a GGX lobe (metal, or specular > 0)
RT_GPU_CONST kPtFeatureNee = 512u;          // next-event estimation with MIS; off: BSDF sampling only
RT_GPU_CONST kPtFeatureAovs = 1024u;        // write the first-hit albedo, normal and depth
RT_GPU_CONST kPtFeatureUnlit = 2048u;       // some material is KHR_materials_unlit
RT_GPU_CONST kPtFeatureEnvLight = 4096u;    // the environment is a light (not black)
RT_GPU_CONST kPtFeatureAll = 8191u;
RT_GPU_CONST kPtSpecFeaturesTrace = 6u;

// The frame's constants (set 3, a uniform buffer; scalar layout). Buffers are device addresses.
struct PtFrame {
    // Path state, one entry per slot.
    RtDeviceAddress throughput;      // vec4: rgb path throughput, w = solid-angle pdf of the last BSDF
                                     // sample (< 0: none to weigh against, camera ray or delta lobe)
    RtDeviceAddress radiance;        // vec4: rgb radiance gathered so far, w unused
    RtDeviceAddress aovAlbedo;       // vec4: first-hit albedo rgb
    RtDeviceAddress aovNormalDepth;  // vec4: first-hit shading normal xyz (world), w = camera-space depth
    // Queues: extension queue q's rays (gpu::Ray) and slots (uint); the shadow queue's rays, slots and
    // unoccluded contributions (vec4, rgb).
    RtDeviceAddress queueRays0;
    RtDeviceAddress queueRays1;
    RtDeviceAddress queueSlots0;
    RtDeviceAddress queueSlots1;
    RtDeviceAddress hits;            // gpu::Hit per entry of the queue being shaded
    RtDeviceAddress shadowRays;
    RtDeviceAddress shadowSlots;
    RtDeviceAddress shadowContribution;
    RtDeviceAddress counters;        // kPtCounter* words
    // Film, one entry per pixel, summed over batches by pt_accumulate in slot order.
    RtDeviceAddress film;            // vec4: rgb radiance sum, w = samples summed (non-finite ones dropped)
    RtDeviceAddress filmAlbedo;      // vec4: rgb sum, w unused
    RtDeviceAddress filmNormalDepth; // vec4: xyz normal sum, w = the smallest depth seen (+inf: none)
    // Camera: a pinhole as an orthogonal basis, right and up pre-scaled by tan(fovY / 2) (right also by the
    // aspect ratio): the ray through image coordinates (u, v) in [-1, 1]^2 is forward + u*right + v*up.
    vec4 cameraOrigin;
    vec4 cameraForward;
    vec4 cameraRight;
    vec4 cameraUp;
    // Environment: rgb radiance (or the map's scale), w = 1 when the map is sampled.
    vec4 environment;
    uvec4 envMapSize;       // width, height, light index of the environment (or kPtNoTexture), 0
    vec4 envMapStats;       // x = integral of the map's luminance over (u, v) in [0,1]^2, yzw unused
    vec4 sceneSphere;       // xyz centre, w = radius of the scene's bounding sphere
    uint width;
    uint height;
    uint pixelCount;
    uint samplesPerPixel;
    uint seed;
    uint maxDepth;           // bounces: a path has at most maxDepth + 1 segments
    uint features;           // kPtFeature*, the same as the kernels' specialization constant
    uint lightCount;
    uint batchCapacity;      // slots
    uint rouletteFromBounce; // Russian roulette from this bounce on
    uint pad0;
    uint pad1;
};

// Per dispatch. bounce = the path segment being traced or shaded (0 = camera rays).
struct PtPush {
    uint firstPathLo;  // the batch's first path, a 64-bit index (lo, hi)
    uint firstPathHi;
    uint pathCount;    // paths in this batch (<= batchCapacity)
    uint bounce;
};

// pt_resolve.comp: where the resolved images go (vec4 per pixel each).
struct PtResolvePush {
    RtDeviceAddress resolved;
    RtDeviceAddress resolvedAlbedo;
    RtDeviceAddress resolvedNormalDepth;
    RtDeviceAddress pad0;
};

// pt_queue_args.comp: one thread turns a queue's length into the indirect dispatches that consume it.
struct PtQueueArgsPush {
    uint countWord;        // kPtCounter* word of the queue's length
    uint statWord;         // counter word that records it for the host (per-bounce statistics)
    uint traceArgsWord;    // kPtArgs* word of the trace dispatch
    uint traceOrderWord;   // kPtArgs* word of its (groupStride, groupCount)
    uint traceWorkgroup;
    uint otherArgsWord;    // kPtArgs* word of a second dispatch over the queue, or kPtNoTexture for none
    uint otherWorkgroup;
    uint maxGroupsX;       // maxComputeWorkGroupCount[0]: larger counts fold into x * y
    RtDeviceAddress counters;
    RtDeviceAddress args;
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::PtFrame) % 16 == 0);
static_assert(sizeof(rt::gpu::PtPush) == 16);
static_assert(sizeof(rt::gpu::PtResolvePush) == 32);
static_assert(sizeof(rt::gpu::PtQueueArgsPush) == 48);
#endif
#endif
