// Layouts shared by the ray sorter (engine/raysort/ray_sorter, engine/passes/ray_*_pass,
// shaders/raysort/*.comp) and the trace stages that consume its order (shaders/pt/pt_extend.comp,
// pt_shadow.comp through shaders/lib/raysort_order.glsl).
//
// The method is Garanzha and Loop, "Fast Ray Sorting and Breadth-First Packet Traversal for GPU Ray
// Tracing" (Eurographics 2010), sec. 3, as the seed's second half describes it:
//   hash        a key per ray: the origin's cell on a grid over the scene box, then the direction's cell
//               on a direction cube (below)
//   compress    runs of equal keys in queue order become chunks (head flags, their scan, ChunkBase,
//               ChunkHash, ChunkSize)
//   sort        the chunks by key (stable radix sort over the key's bits only)
//   decompress  ScanChunkSize = exclusive scan of the sorted sizes; S[ScanChunkSize[k]] = ChunkBase, 1
//               elsewhere; an inclusive segmented scan of S bounded by the chunk starts gives, for every
//               sorted position, the queue entry that goes there (the permutation)
//   packets     ranges of the sorted order with one key and at most the packet size: one work-group each
// Every count is the uint32 at a GPU address (the queue's counter, then the chunk, run and packet counts
// the passes produce), and every pass is sized by an indirect dispatch that ray_sort_args.comp computes
// from it, so a batch never waits for the host.
//
// Keys (RaySortHashPush; engine/raysort/ray_sort_key.h is the host copy, bit for bit):
//   origin     cell q = floor((o - sceneMin) / extent * 2^originBits) per axis, clamped to the grid (a ray
//              that starts outside the box takes the nearest cell; a flat axis has one cell)
//   direction  the direction cube: the major axis a (x before y before z on ties) and its sign give the
//              face f = 2a + (d_a < 0), the two other components over |d_a| (in [-1, 1]) give cells u, v of
//              2^dirBits each: dirCode = f << 2 dirBits | u << dirBits | v (3 + 2 dirBits bits)
//   gl         (originMorton << (3 + 2 dirBits)) | dirCode: origin-major, the grid's cells in Z-order
//              (the seed's Morton bit order, z above y above x), the direction within the cell
//   morton     face in the top 3 bits, then the bits of (qz, qy, qx, u, v) interleaved from the most
//              significant down, level by level (a level without bits of one part skips it)
// Both use 3 originBits + 3 + 2 dirBits bits: 32-bit keys up to 32, else 64-bit ones.
#ifndef RT_SHARED_RAYSORT_H
#define RT_SHARED_RAYSORT_H
#include "prelude.h"

RT_GPU_BEGIN

RT_GPU_CONST kRaySortWorkgroupSize = 64;
RT_GPU_CONST kRaySortMaxOriginBits = 10;  // per axis: a 1024^3 grid
RT_GPU_CONST kRaySortMaxDirBits = 8;      // per cube-face coordinate
RT_GPU_CONST kRaySortKeyGl = 0u;
RT_GPU_CONST kRaySortKeyMorton = 1u;

// Specialization constant of pt_extend / pt_shadow (after kPtSpecFeaturesTrace = 6): 1 = the work-group
// order comes from a RaySortTraceOrder at TracePush::groupOrder (lib/raysort_order.glsl), 0 = queue order.
RT_GPU_CONST kRaySortSpecTraceOrder = 7u;

// Words of the sorter's count buffer (uint32), each written on the GPU by the pass that produces it.
RT_GPU_CONST kRaySortWordChunks = 0u;   // chunks after compression (StreamCompaction's kept count)
RT_GPU_CONST kRaySortWordRuns = 1u;     // runs of equal keys in the sorted order
RT_GPU_CONST kRaySortWordPackets = 2u;  // packets (the packet scan's total)
RT_GPU_CONST kRaySortCountWords = 4u;
// Indirect dispatches after the counts, one uvec4 (x, y, 1, 0) each (byte offset kRaySortArgsOffset + 16 k).
RT_GPU_CONST kRaySortArgsOffset = 16u;
RT_GPU_CONST kRaySortArgsRays = 0u;     // one invocation per ray, kRaySortWorkgroupSize
RT_GPU_CONST kRaySortArgsChunks = 1u;   // per chunk
RT_GPU_CONST kRaySortArgsRuns = 2u;     // per run
RT_GPU_CONST kRaySortArgsPackets = 3u;  // per packet
RT_GPU_CONST kRaySortArgsTrace = 4u;    // the trace stage: one work-group per packet or per block of rays
RT_GPU_CONST kRaySortArgsCount = 5u;
RT_GPU_CONST kRaySortStateBytes = kRaySortArgsOffset + 16u * kRaySortArgsCount;
// The trace orders, in a buffer of their own beside the arrays they name: k = 2 * (permutation read) +
// (packets read). The host writes their addresses once, ray_sort_args.comp their first two words per sort.
RT_GPU_CONST kRaySortOrderCount = 4u;

// What the trace stage reads at TracePush::groupOrder when built with kRaySortSpecTraceOrder = 1. The
// first two words are the (groupStride, groupCount) every trace kernel reads there (engine/vk/group_order.h:
// work-group g takes block (g * groupStride) mod groupCount); ray_sort_args.comp writes them.
struct RaySortTraceOrder {
    uint groupStride;
    uint groupCount;
    uint pad0;
    uint pad1;
    RtDeviceAddress permutation;  // uint per sorted position: the queue entry traced there; 0: the position
    RtDeviceAddress packets;      // uvec2 (first sorted position, rays) per block; 0: blocks of the workgroup
};

// raysort/ray_hash: keys of rays [0, count). Specialization constants: 2 key words (1 or 2), 3 key kind
// (kRaySortKey*), 4 write head flags (gl), 5 write values = ray index (direct sort).
struct RaySortHashPush {
    vec4 sceneMin;                 // xyz, w unused
    vec4 sceneExtent;              // xyz = max - min, 0 on a flat axis
    RtDeviceAddress countAddress;  // uint: the queue's length (clamped to maxCount)
    RtDeviceAddress keys;          // out: one key per ray
    RtDeviceAddress heads;         // out, gl: 1 where the key differs from the previous ray's (and at 0)
    RtDeviceAddress values;        // out, direct: the ray's index
    uint maxCount;
    uint originBits;
    uint dirBits;
    uint pad0;
};

// raysort/ray_sort_args: one invocation turns the count at countAddress (clamped to maxCount) into
// ceil(count / groupSizeA) work-groups at argsA and, if argsB != 0, ceil(count / groupSizeB) at argsB,
// whose interleaved order (stride, groupCount) goes to `order` when that is not 0.
struct RaySortArgsPush {
    RtDeviceAddress countAddress;
    RtDeviceAddress argsA;  // uvec4 (x, y, 1, 0)
    RtDeviceAddress argsB;
    RtDeviceAddress order;  // a RaySortTraceOrder
    uint maxCount;
    uint groupSizeA;
    uint groupSizeB;
    uint maxGroupsX;  // larger counts fold into x * y (linearGroupIndex)
};

// raysort/ray_chunks: chunk j < chunkCount of the compressed queue: ChunkHash[j] = keys[ChunkBase[j]],
// ChunkSize[j] = ChunkBase[j + 1] (or the ray count) - ChunkBase[j], chunkIds[j] = j; and clears the head
// flag at ChunkBase[j], so the flags are all 0 again for the decompression (which sets its own).
struct RaySortChunksPush {
    RtDeviceAddress chunkBase;
    RtDeviceAddress keys;        // per ray
    RtDeviceAddress chunkKeys;   // out
    RtDeviceAddress chunkSizes;  // out
    RtDeviceAddress chunkIds;    // out: the radix sort's values
    RtDeviceAddress heads;       // cleared at every chunk base
    RtDeviceAddress chunkCountAddress;
    RtDeviceAddress rayCountAddress;
    uint maxCount;
    uint pad0;
};

// raysort/ray_chunk_order: sorted chunk k < count: its size and base (through its id), and whether it
// starts a run of equal keys (k == 0 or its key differs from chunk k - 1's). With specialization constant
// 3 = 0 (the direct sort: every ray a chunk of one) only the run heads are written.
struct RaySortChunkOrderPush {
    RtDeviceAddress sortedKeys;
    RtDeviceAddress sortedIds;
    RtDeviceAddress chunkSizes;
    RtDeviceAddress chunkBase;
    RtDeviceAddress sortedSizes;  // out (then scanned in place: ScanChunkSize)
    RtDeviceAddress sortedBases;  // out
    RtDeviceAddress runHeads;     // out
    RtDeviceAddress countAddress;
    uint maxCount;
    uint pad0;
};

// raysort/ray_decompress: sorted chunk k < count starts at position p = ScanChunkSize[k]: S[p] = its base
// and heads[p] = 1; with specialization constant 2 = 1 (after the segmented scan) S[p] = 1 and heads[p] = 0,
// which leaves S all ones and the flags all zeros for the next sort.
struct RaySortDecompressPush {
    RtDeviceAddress scanSizes;
    RtDeviceAddress sortedBases;
    RtDeviceAddress segmentValues;  // S
    RtDeviceAddress heads;
    RtDeviceAddress countAddress;
    uint maxCount;
    uint pad0;
};

// raysort/ray_packets: specialization constant 2 selects the step.
//   0: run r < runCount: packetsInRun[r] = ceil(length / packetSize), its length to the next run's start
//      or to the ray count (then exclusively scanned in place: each run's first packet)
//   1: packet p < packetCount: its run r (binary search over the scanned counts), and packets[p] =
//      (runStart[r] + q packetSize, min(packetSize, rest of the run)) for q = p - first packet of r
struct RaySortPacketsPush {
    RtDeviceAddress runStarts;
    RtDeviceAddress packetsInRun;
    RtDeviceAddress packets;  // out (step 1): uvec2 per packet
    RtDeviceAddress runCountAddress;
    RtDeviceAddress rayCountAddress;
    RtDeviceAddress packetCountAddress;
    uint maxCount;
    uint packetSize;
};

// raysort/ray_gather: position i < count takes queue entry e = permutation[i] (or e = i when permutation is
// 0: the copy back): its ray (read through set 0, a RayBuffer's texels), slot and, if payloadIn != 0, its
// vec4 payload (the shadow queue's contribution).
struct RaySortGatherPush {
    RtDeviceAddress permutation;
    RtDeviceAddress raysOut;
    RtDeviceAddress slotsIn;
    RtDeviceAddress slotsOut;
    RtDeviceAddress payloadIn;
    RtDeviceAddress payloadOut;
    RtDeviceAddress countAddress;
    uint maxCount;
    uint pad0;
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::RaySortTraceOrder) == 32);
static_assert(sizeof(rt::gpu::RaySortHashPush) == 80);
static_assert(sizeof(rt::gpu::RaySortArgsPush) == 48);
static_assert(sizeof(rt::gpu::RaySortChunksPush) == 72);
static_assert(sizeof(rt::gpu::RaySortChunkOrderPush) == 72);
static_assert(sizeof(rt::gpu::RaySortDecompressPush) == 48);
static_assert(sizeof(rt::gpu::RaySortPacketsPush) == 56);
static_assert(sizeof(rt::gpu::RaySortGatherPush) == 64);
static_assert(rt::gpu::kRaySortArgsOffset >= 4 * rt::gpu::kRaySortCountWords);
#endif
#endif
