// Layouts shared by the GPU BVH build passes (shaders/bvh/*.comp, engine/passes/*_pass.cpp) and
// sequenced by engine/bvh/lbvh_builder: the intermediate tree both hierarchy builders emit, the build
// header and one push-constant block per pass. The traversal layout they converge to is bvh_node.h.
#ifndef RT_SHARED_BVH_BUILD_H
#define RT_SHARED_BVH_BUILD_H
#include "prelude.h"

RT_GPU_BEGIN

// Every BVH pass uses 256 invocations: on llvmpipe fewer, larger work-groups measured 15-25% faster than
// 64 in the hierarchy and box passes (fewer work-group launches); GPUs do not mind either way.
RT_GPU_CONST kBvhWorkgroupSize = 256;
RT_GPU_CONST kBvhReduceWorkgroupSize = 256;
RT_GPU_CONST kBvhBoundsItemsPerInvocation = 16u;  // bvh/bounds: items each invocation folds
// Child references in BvhBuildNode: kBvhLeafFlag | sorted position for a leaf, else a builder node id.
RT_GPU_CONST kBvhLeafFlag = 0x80000000u;
RT_GPU_CONST kBvhCentroidBarycenter = 0u;
RT_GPU_CONST kBvhCentroidBBox = 1u;
// Specialization constant id 2 of every pass that reads Morton codes: 30 or 63 (lib/morton.glsl).
RT_GPU_CONST kBvhSpecMortonBits = 2u;
// Specialization constant id 3 of bvh/lbvh_boxes (2 is the Morton width): 1 = memory barriers in divergent
// code (all but llvmpipe).
RT_GPU_CONST kBvhSpecDivergentBarriers = 3u;
// bvh/bounds: id 2 = 1 reduces over the vertices instead of the triangles (every vertex referenced).
RT_GPU_CONST kBvhSpecBoundsOverVertices = 2u;
// bvh/lbvh_bottom_up: id 2 is the Morton width, 3 the divergent barriers, 4 = 1 with --max-leaf-size > 1.
RT_GPU_CONST kBvhSpecBottomUpBarriers = 3u;
RT_GPU_CONST kBvhSpecBottomUpCollapse = 4u;

// One inner node of the binary radix tree, indexed by a builder-specific id in [0, n - 2]: the split list
// and Karras's top-down construction use the split position (root = wherever it falls); bvh/layout maps it
// to the split-position order of bvh_node.h. (The default karras builds write that order directly,
// lbvh_bottom_up.comp.)
struct BvhBuildNode {
    uint left;    // child reference (see kBvhLeafFlag)
    uint right;
    uint parent;  // builder id of the parent, kBvhInvalidIndex (bvh_node.h) at the root
    uint split;   // the node splits the sorted order between positions split and split + 1
    uint first;   // the node covers sorted positions [first, last]
    uint last;
};

// Device-side build state, one per build, written and read only by the passes.
struct BvhBuildHeader {
    uvec4 sceneMinKey;  // ordered-uint keys (see lib/aabb.glsl) of the scene box; filled 0xFFFFFFFF first
    uvec4 sceneMaxKey;  // filled 0 first; xyz used
    uint rootNode;      // builder id of the root, set by the hierarchy pass
    uint rootSplit;     // split position of the root: its bvh_node.h id is swapped with 0
    uint treeHeight;    // inner nodes on the longest root-to-leaf path, set by bvh/boxes
    uint nodeCount;     // nodes left after bvh/collapse (--max-leaf-size > 1), set by its scan
};

// The passes that read triangles do so through the geometry texels (set 0, lib/geometry_texels.glsl); no
// pass stores triangle boxes or centre points.
struct BvhBoundsPush {
    RtDeviceAddress header;  // atomicMin/atomicMax into sceneMinKey/sceneMaxKey
    uint count;              // triangles, or vertices with specialization constant 2 (kBvhSpecBoundsOverVertices)
    uint pad0;
};

struct BvhMortonPush {
    RtDeviceAddress header;   // reads the scene box
    RtDeviceAddress keys;     // out: uint64 per triangle, 30-bit code | id << 32, or the 63-bit code
    RtDeviceAddress primIds;  // out (63-bit codes): identity, the sort's values
    uint primCount;
    uint centroidMode;  // kBvhCentroidBarycenter or kBvhCentroidBBox
    uint cubeLattice;   // 1: MortonLattice::Cube, 0: the seed's box lattice
    uint codeGuard;     // 0; a value the compiler cannot see (bvh/morton_codes.comp)
    RtDeviceAddress histogram;  // with the fused first sort histogram: RadixSort::histogram(scratch)
    uint chunkRows;             // ... and its chunks' rows (RadixSort::chunkSizeFor / subgroup size)
    uint pad0;
};

struct BvhSplitMarkersPush {
    RtDeviceAddress keys;   // sorted Morton codes
    RtDeviceAddress flags;  // out: 3k uint per adjacent pair, slot 3k i + (h - 1) = marker <i, h>
    uint primCount;
    uint pad0;
};

struct BvhSplitArgsPush {
    RtDeviceAddress markerCount;  // uint, written by the compaction
    RtDeviceAddress args;         // out: VkDispatchIndirectCommand for max(markerCount, n) threads
    uint primCount;
    uint groupSize;   // workgroup size of the indirectly dispatched passes
    uint maxGroupsX;  // maxComputeWorkGroupCount[0]
    uint pad0;
};

struct BvhSplitUnpackPush {
    RtDeviceAddress slots;        // compacted slot numbers of the markers
    RtDeviceAddress markerCount;  // uint
    RtDeviceAddress levels;       // out: h of each marker (the sort key)
    RtDeviceAddress pairs;        // out: i of each marker (the sort value)
};

struct BvhSplitNodesPush {
    RtDeviceAddress keys;         // sorted Morton codes
    RtDeviceAddress levels;       // markers sorted by level: the level of each
    RtDeviceAddress pairs;        // ... and the pair index i of each
    RtDeviceAddress markerCount;  // uint
    RtDeviceAddress buildNodes;   // out: n - 1 BvhBuildNode, id = split position
    RtDeviceAddress header;       // out: rootNode, rootSplit
    uint primCount;
    uint pad0;
};

// --bvh karras-top-down: Karras 2012's own construction, one thread per inner node (karras_nodes.comp).
struct BvhKarrasNodesPush {
    RtDeviceAddress keys;        // sorted Morton codes
    RtDeviceAddress buildNodes;  // out: n - 1 BvhBuildNode, id = the split position (as the split list's)
    RtDeviceAddress header;      // out: rootNode, rootSplit
    uint primCount;
    uint pad0;
};

struct BvhLayoutPush {
    RtDeviceAddress buildNodes;
    RtDeviceAddress header;       // reads rootSplit
    RtDeviceAddress primIds;      // out (n = 1 only): primIds[0] = 0
    RtDeviceAddress nodes;        // out (n < 2 only): nodes[0]
    RtDeviceAddress parents;      // out: max(n - 1, 1) uint, bvh_node.h parent | kBvhParentRightBit
    RtDeviceAddress leafParents;  // out: n uint, the same for each leaf
    RtDeviceAddress ranges;       // out when maxLeafSize > 1: uvec2 (first, last) per bvh_node.h id
    RtDeviceAddress keep;         // out when maxLeafSize > 1: 1 = stays a node, 0 = collapses into a leaf
    uint primCount;
    uint maxLeafSize;
};

struct BvhBoxesPush {
    RtDeviceAddress keys;         // sorted keys (mortonLoadKeyAndPrimId)
    RtDeviceAddress primIds;      // sorted position -> triangle id: read for 63-bit codes, written for 30
    RtDeviceAddress parents;      // from bvh/layout
    RtDeviceAddress leafParents;  // from bvh/layout
    RtDeviceAddress nodes;        // out: every child slot of the n - 1 BvhNode
    RtDeviceAddress visitCounts;  // n - 1 uint, zeroed before the pass
    RtDeviceAddress header;       // out: treeHeight
    uint primCount;
    uint pad0;
};

// bvh/hierarchy (--bvh karras), first of two passes: the root's split position (so that every node's
// bvh_node.h id is known before any node exists) and the whole tree of 0 or 1 triangles. One thread.
struct BvhRootPush {
    RtDeviceAddress keys;       // sorted Morton codes
    RtDeviceAddress primIds;    // out (n = 1 only): primIds[0] = 0
    RtDeviceAddress nodes;      // out (n < 2 only): nodes[0]
    RtDeviceAddress parents;    // out: parents[0] = kBvhInvalidIndex (the root's)
    RtDeviceAddress header;     // out: rootNode = 0, rootSplit
    uint primCount;
    uint pad0;
};

// bvh/hierarchy (--bvh karras), second pass: Apetrei 2014's bottom-up construction of the same radix tree,
// straight into the traversal layout, with its boxes, parents and height.
struct BvhBottomUpPush {
    RtDeviceAddress keys;           // sorted keys (mortonLoadKeyAndPrimId)
    RtDeviceAddress primIds;        // sorted position -> triangle id: read for 63-bit codes, written for 30
    RtDeviceAddress nodes;          // out: every child slot of the n - 1 BvhNode
    RtDeviceAddress parents;        // out: n - 1 uint, parent | kBvhParentRightBit (the root's by BvhRootPush)
    RtDeviceAddress visitWords;     // n - 1 uint64, zeroed before the pass: the first child's far range
                                    // end, delta there + 1 and height + 1 (lbvh_bottom_up.comp)
    RtDeviceAddress header;         // reads rootSplit, writes treeHeight
    RtDeviceAddress ranges;         // out with --max-leaf-size > 1: uvec2 (first, last) per node
    RtDeviceAddress keep;           // out with --max-leaf-size > 1: 1 = stays a node
    uint primCount;
    uint maxLeafSize;
};

// bvh/collapse (--max-leaf-size > 1): subtrees of at most maxLeafSize triangles become leaves.
struct BvhCollapsePush {
    RtDeviceAddress nodes;      // the full tree, filled by bvh/boxes
    RtDeviceAddress parents;    // its parents
    RtDeviceAddress ranges;     // uvec2 (first, last) per node
    RtDeviceAddress keep;       // 1 = stays a node
    RtDeviceAddress newIds;     // exclusive prefix sum of keep: each kept node's id in the result
    RtDeviceAddress outNodes;   // out: header.nodeCount BvhNode
    RtDeviceAddress outParents; // out: their parents
    uint primCount;
    uint pad0;
};

// bvh/hierarchy for --bvh ploc: Meister and Bittner 2018's parallel locally-ordered clustering over the
// sorted codes (engine/bvh/ploc_hierarchy.h). A cluster is the child slot its node will get in its parent
// (bvh_node.h), as two RGBA32F texels: (lo.xyz, index), (hi.xyz, count | height << 16), with count 1 for a
// leaf (index = its sorted position) and 0 for an inner node (index = its node id); the height is the
// subtree's inner nodes on its longest path. Iterations ping-pong between two cluster arrays.
RT_GPU_CONST kBvhPlocHeightShift = 16u;
RT_GPU_CONST kBvhPlocCountMask = 0xFFFFu;
// At most this many clusters are left to ploc_finish, which merges them in one work-group (shared memory
// and barriers instead of a dispatch per iteration); it runs kBvhPlocFinishIterations nearest-neighbour
// iterations and then forced pairings, kBvhPlocFinishBound iterations in all.
RT_GPU_CONST kBvhPlocFinishCount = kBvhWorkgroupSize;
RT_GPU_CONST kBvhPlocFinishIterations = 48u;
RT_GPU_CONST kBvhPlocFinishBound = 56u;  // + log2(256) forced halvings

// The iteration state on the GPU: the live cluster count and the indirect dispatch that covers it.
struct BvhPlocState {
    uint clusterCount;  // m: clusters of the current iteration
    uint nextCount;     // the scan of keep's total: clusters after this iteration's merges
    uint current;       // which cluster array (0: clustersA, 1: clustersB) holds the live clusters
    uint pad0;
    uvec4 args;         // xyz: the VkDispatchIndirectCommand for m threads, 0 groups once m <= kBvhPlocFinishCount
};

// One push block for the PLOC kernels; each reads the fields its contract names.
struct BvhPlocPush {
    RtDeviceAddress keys;         // init: the sorted keys
    RtDeviceAddress primIds;      // init: out for 30-bit codes (leaf order), in for 63-bit ones
    RtDeviceAddress clustersOut;  // init, merge: 2 vec4 per cluster (the input is the texel set)
    RtDeviceAddress clustersA;    // finish: the two cluster arrays (state.current picks the live one)
    RtDeviceAddress clustersB;
    RtDeviceAddress nearest;      // nearest: out; merge: in; the chosen partner per cluster
    RtDeviceAddress keep;         // nearest: out; merge: in; 0 for the right cluster of a merged pair
    RtDeviceAddress positions;    // merge: the exclusive scan of keep (each survivor's new slot)
    RtDeviceAddress nodes;        // merge: out, BvhNode per inner node
    RtDeviceAddress parents;      // merge: out, parent | kBvhParentRightBit per inner node
    RtDeviceAddress header;       // merge: out, treeHeight when it makes the root
    RtDeviceAddress state;        // BvhPlocState
    uint primCount;               // n
    uint radius;                  // nearest, finish: the search radius; 0 pairs cluster i with i ^ 1 (forced)
    uint maxGroupsX;              // advance: the device's maxComputeWorkGroupCount[0]
    uint outParity;               // advance: the array (0 A, 1 B) the iteration before it wrote
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::BvhPlocState) == 32);
static_assert(sizeof(rt::gpu::BvhPlocPush) == 112);
static_assert(sizeof(rt::gpu::BvhBuildNode) == 24);
static_assert(sizeof(rt::gpu::BvhBuildHeader) == 48);
static_assert(sizeof(rt::gpu::BvhBoundsPush) == 16);
static_assert(sizeof(rt::gpu::BvhMortonPush) == 56);
static_assert(sizeof(rt::gpu::BvhSplitMarkersPush) == 24);
static_assert(sizeof(rt::gpu::BvhSplitArgsPush) == 32);
static_assert(sizeof(rt::gpu::BvhSplitUnpackPush) == 32);
static_assert(sizeof(rt::gpu::BvhSplitNodesPush) == 56);
static_assert(sizeof(rt::gpu::BvhKarrasNodesPush) == 32);
static_assert(sizeof(rt::gpu::BvhBoxesPush) == 64);
static_assert(sizeof(rt::gpu::BvhLayoutPush) == 72);
static_assert(sizeof(rt::gpu::BvhCollapsePush) == 64);
static_assert(sizeof(rt::gpu::BvhRootPush) == 48);
static_assert(sizeof(rt::gpu::BvhBottomUpPush) == 72);
#else
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer BvhBuildNodeArray { BvhBuildNode v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer BvhBuildHeaderRef { BvhBuildHeader h; };
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer BvhPlocStateRef { BvhPlocState s; };
#endif
#endif
