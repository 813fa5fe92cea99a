// Layouts shared by the traversal kernels (shaders/lib/traverse.glsl, shaders/trace/*.comp), their passes
// (engine/passes/trace_*_pass) and the geometry they read (engine/trace/trace_geometry).
//
// Geometry, both read through texel buffers (texelFetch on an R32G32B32A32_SFLOAT samplerBuffer), which
// traversal on lavapipe reads faster than storage buffers (figures in docs/trace.md):
//   binding kTraceBindingNodes      the BvhNode array of shaders/shared/bvh_node.h, 4 texels per node
//   binding kTraceBindingTriangles  the triangles in leaf order (slot s = primIndices[s]), 3 texels each:
//       texel 3s + 0: v0.xyz, w = uintBitsToFloat(scene triangle id)
//       texel 3s + 1: v1.xyz, w = uintBitsToFloat(flags, kTraceTriangle* bits)
//       texel 3s + 2: v2.xyz, w = 0
//   so a leaf's triangles are contiguous and a hit names its triangle without reading primIndices.
// The rays, a second set (engine/trace/ray_buffer.h), are read the same way:
//   set kTraceSetRays, binding kTraceBindingRays  Ray i of shaders/shared/ray.h as RGBA32UI texels 2i
//                                                  (originTMin) and 2i + 1 (directionTMax), bit for bit
#ifndef RT_SHARED_TRACE_H
#define RT_SHARED_TRACE_H
#include "prelude.h"

RT_GPU_BEGIN

RT_GPU_CONST kTraceWorkgroupSize = 64;
RT_GPU_CONST kTraceGatherWorkgroupSize = 64;
RT_GPU_CONST kTraceBindingNodes = 0u;
RT_GPU_CONST kTraceBindingTriangles = 1u;
RT_GPU_CONST kTraceTexelsPerNode = 4u;
RT_GPU_CONST kTraceTexelsPerTriangle = 3u;
RT_GPU_CONST kTraceSetRays = 1u;
RT_GPU_CONST kTraceBindingRays = 0u;
RT_GPU_CONST kTraceTexelsPerRay = 2u;

// Triangle flag bits (texel 3s + 1, w). Alpha-masked triangles are hits only where the including shader's
// alpha hook (RT_TRACE_ALPHA_HOOK, see lib/traverse.glsl) accepts them; without a hook they are opaque.
RT_GPU_CONST kTraceTriangleAlphaMasked = 1u;

// Traversal stack entries kept in registers; the rest of the stack is in shared memory (lib/traverse.glsl).
RT_GPU_CONST kTraceRegisterWindow = 8u;

// Specialization constants of the trace kernels (0 and 1 are the workgroup and subgroup sizes).
RT_GPU_CONST kTraceSpecStackSize = 2u;   // shared-memory stack entries per lane (the stack beyond the window)
RT_GPU_CONST kTraceSpecStatistics = 3u;  // 1: write TraceRayStats and TraceGroupStats
RT_GPU_CONST kTraceSpecLoop = 4u;        // kTraceLoop* below
// Loop structures (Aila and Laine 2009); docs/trace.md has the measurements behind the default.
RT_GPU_CONST kTraceLoopWhileWhile = 0u;   // node loop until this lane holds a leaf, then a triangle loop
RT_GPU_CONST kTraceLoopIfIf = 1u;         // one flat loop: each iteration one node step or one triangle
RT_GPU_CONST kTraceLoopSpeculative = 2u;  // node loop until every lane holds a leaf, then a triangle loop
RT_GPU_CONST kTraceLoopStepLeaves = 3u;   // one node step, then the triangles of the leaves it hit
RT_GPU_CONST kTraceLoopPacket = 4u;       // the subgroup traverses as one packet (one node at a time for all
                                          // its rays), for coherent or sorted rays; lib/traverse.glsl
RT_GPU_CONST kTraceSpecPacketRegisters = 5u;  // packet loop: stack registers per lane (entries / subgroup size)

// One push block for the closest-hit and the any-hit kernel.
struct TracePush {
    RtDeviceAddress hits;        // closest: Hit per ray; any: uint per ray, an occluder's triangle id or kHitMiss
    RtDeviceAddress rayCountAddress;  // 0: trace rayCount rays; else a uint on the GPU (a ray queue's size),
                                      // clamped to rayCount, the number of threads dispatched
    RtDeviceAddress rayStats;    // statistics only: TraceRayStats per ray
    RtDeviceAddress groupStats;  // statistics only: TraceGroupStats per subgroup (ray index / subgroup size)
    RtDeviceAddress truncated;   // 0 or a uint counter: rays whose traversal loop ended before the ray was
                                 // finished (lavapipe's 65535-iteration loop limiter, see lib/traverse.glsl)
    uint rayCount;
    uint rootIndex;              // kBvhRootIndex; kBvhInvalidIndex makes every ray miss without traversal
    // Work-group g traces the rays of block (g * groupStride) mod groupCount, groupCount being the
    // work-groups dispatched (engine/vk/group_order.h: lavapipe's threads each take a contiguous run of
    // work-groups, and rays in image order make some runs far busier than others).
    uint groupStride;
    uint groupCount;
    // 0, or a uvec2 (groupStride, groupCount) on the GPU that replaces the two above: an indirect dispatch
    // whose size the GPU computed (the path tracer's queues, shaders/pt/pt_queue_args.comp).
    RtDeviceAddress groupOrder;
};

struct TraceRayStats {
    uint nodesVisited;     // inner nodes fetched (each tests both child boxes)
    uint trianglesTested;  // watertight triangle tests
    uint iterations;       // loop iterations this ray was active in, summed over all traversal loops
    uint pad0;
};

// Per subgroup, counted with ballots: SIMD utilization = activeLanes / (iterations * subgroup size).
struct TraceGroupStats {
    uint nodeIterations;    // iterations of the node (outer) loop
    uint nodeActiveLanes;   // lanes active in them, summed
    uint leafIterations;    // iterations of the triangle loop
    uint leafActiveLanes;
};

// trace_gather.comp: thread i lays out triangle slot i (i < slotCount).
// The vertices and triangles come from a GpuSceneGeometry's texels (descriptor set 0).
struct TraceGatherPush {
    RtDeviceAddress primIndices;  // uint per slot: the triangle in that leaf-order slot
    RtDeviceAddress flags;        // 0, or a uint of kTraceTriangle* bits per scene triangle
    RtDeviceAddress texels;       // out: 3 vec4 per slot, the triangle texel layout above
    uint slotCount;
    uint pad0;
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::TracePush) == 64);
static_assert(sizeof(rt::gpu::TraceRayStats) == 16);
static_assert(sizeof(rt::gpu::TraceGroupStats) == 16);
static_assert(sizeof(rt::gpu::TraceGatherPush) == 32);
#else
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer TraceRayStatsArray { TraceRayStats v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer TraceGroupStatsArray { TraceGroupStats v[]; };
#endif
#endif
