#pragma once
// bvh/hierarchy for --bvh ploc: Meister and Bittner, "Parallel Locally-Ordered Clustering for Bounding
// Volume Hierarchy Construction" (TVCG 2018), over the sorted Morton codes. Clusters start as the leaves
// in Morton order; each iteration every cluster finds its nearest neighbour (smallest union area) among
// the kPlocRadius clusters on either side, pairs that chose each other merge into a node, and a prefix
// sum compacts the survivors, keeping their order: ploc_nearest, the scan, ploc_merge, ploc_advance. Greedy agglomeration in a sliding window: a tree of
// about binned-SAH quality (docs/bvh.md, "PLOC"), written straight into the traversal layout with its
// boxes, parents and height.
// The cluster count is known only on the GPU, so every pass of an iteration is dispatched indirectly from
// it, and the whole build stays in the caller's one submit: plocIterations(n) iterations are recorded,
// those past the point where kBvhPlocFinishCount (256) clusters are left dispatch nothing, and ploc_finish
// merges those in one work-group. Every iteration merges at least one pair (shaders/lib/ploc.glsl), but to
// bound the recorded work and the tree's depth, forcedIterations(n) iterations after them pair clusters by
// position (i with i ^ 1), which halves any count that is left down to 256, and ploc_finish does the same
// after its own kBvhPlocFinishIterations.
#include <cstdint>

#include "engine/passes/ploc_pass.h"
#include "engine/prims/prefix_scan.h"
#include "engine/vk/buffer.h"
#include "engine/vk/descriptors.h"

namespace rt {

class CommandRecorder;
class Context;

// The nearest-neighbour search radius (Meister and Bittner found 8-16 best; on the shared scenes r = 8 and
// 16 gave SAH costs within 2 % of each other, and 8 searches half as much).
inline constexpr uint32_t kPlocRadius = 8;

class PlocHierarchy {
public:
    PlocHierarchy(const Context& ctx, uint32_t mortonBits);

    // Dispatched iterations of nearest-neighbour merging recorded for n triangles, until 256 clusters are
    // left (a CPU model of the algorithm on the shared scenes gets there in 25-35 iterations at 100k
    // triangles), and after them the forced pairings; 0 for n <= 256.
    static uint32_t plocIterations(uint32_t triangleCount);
    static uint32_t forcedIterations(uint32_t triangleCount);
    // Each iteration raises a subtree's height by at most one: the tree's depth bound.
    static uint32_t depthBound(uint32_t triangleCount) {
        return plocIterations(triangleCount) + forcedIterations(triangleCount) + gpu::kBvhPlocFinishBound;
    }

    uint64_t requiredBytes(uint32_t triangleCount) const;
    void reserve(uint32_t triangleCount);
    uint64_t deviceBytes() const;

    // Writes nodes[n - 1], parents[1 .. n - 2] (bvh_node.h ids; parents[0] is lbvh_root's), header.treeHeight
    // and, for 30-bit codes, primIds[n] from the sorted keys (n >= 2). Ends with a barrier.
    void record(CommandRecorder& rec, VkDeviceAddress keys, VkDeviceAddress primIds, uint32_t triangleCount,
                VkDeviceAddress nodes, VkDeviceAddress parents, VkDeviceAddress header,
                VkDescriptorSet geometry);

private:
    const Context& ctx_;
    PrefixScan scan_;
    PlocPass init_, nearest_, merge_, advance_, finish_;
    uint32_t capacity_ = 0;
    Buffer clusters_[2];  // ping-pong, 2 texels per cluster
    TexelBufferView clusterTexels_[2];
    BindingSet clusterSets_[2];
    Buffer nearestIds_, keep_, positions_, state_, scanScratch_;
};

}  // namespace rt
