#pragma once
// The GPU BVH build of issue 5, as the renderer uses it: triangle boxes and centre points with the scene
// box (bvh/bounds), Morton codes (bvh/morton), the radix sort of (code, triangle id) (bvh/sort), the
// hierarchy by the seed's split list or by Karras 2012 (bvh/hierarchy), its renumbering into the
// traversal layout of shaders/shared/bvh_node.h (bvh/layout) and that layout's boxes, bottom-up
// (bvh/boxes); with --max-leaf-size > 1, subtrees that small become leaves (bvh/collapse). Karras's tree
// is built by Apetrei 2014's bottom-up pass, which writes layout and boxes too: all in bvh/hierarchy,
// with bvh/layout and bvh/boxes left empty. --bvh ploc replaces the radix tree by PLOC's clustering over
// the same sorted codes (engine/bvh/ploc_hierarchy.h), also all in bvh/hierarchy. record() only
// records: the whole build is part of the caller's single submit, and the CPU reads nothing back in between.
// LbvhBuilder owns every buffer of the build, the result's included; a later record() overwrites it.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "engine/bvh/build_options.h"
#include "engine/bvh/bvh_host.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;
struct GpuSceneGeometry;

// The built BVH as traversal shaders read it (valid after the submit that recorded the build).
struct Bvh {
    VkDeviceAddress nodes = 0;        // nodeCount gpu::BvhNode (bvh_node.h); node kBvhRootIndex is the root
    const Buffer* nodeBuffer = nullptr;  // the builder's buffer that `nodes` starts, texel-viewable
    VkDeviceAddress primIndices = 0;  // triangleCount uint: the triangle id of each leaf slot
    // nodeCount uint: parent | kBvhParentRightBit, kBvhInvalidIndex at the root; 0 unless
    // BuildOptions::parentLinks.
    VkDeviceAddress parents = 0;
    uint32_t nodeCount = 0;       // max(triangleCount - 1, 1): the node slots (all used when maxLeafSize = 1)
    VkDeviceAddress nodeCountAddress = 0;  // uint: the nodes in use (fewer after a --max-leaf-size collapse)
    uint32_t triangleCount = 0;
    // Upper bound on the inner nodes of any root-to-leaf path, for sizing traversal stacks: the common
    // prefix of the index-augmented codes grows by at least one bit per level (mortonBits + 32 of them);
    // for PLOC, the iterations recorded (PlocHierarchy::depthBound).
    uint32_t maxDepth = 0;
};

// Choices the build makes for itself from the device and the size; tests force them so that every path
// runs on any device.
struct LbvhBuilderTuning {
    // karras: lbvh_bottom_up reaches the node array by device address even where it fits one storage-buffer
    // binding (the path taken for node arrays above maxStorageBufferRange).
    bool nodesByAddress = false;
    // karras: at most this many 32-byte child slots per storage-buffer binding (a multiple of 8; 0 = the
    // device's maxStorageBufferRange): node arrays of up to twice that are split over two bindings.
    uint32_t slotsPerBinding = 0;
    // bvh/sort's digit width; 0 = the device's choice (defaultSortDigitBits below).
    uint32_t sortDigitBits = 0;
    // bvh/morton counts the sort's first-pass digits, so bvh/sort skips that histogram kernel; unset = the
    // device's choice (on for CPU devices, where it was measured).
    std::optional<bool> fuseSortHistogram;
    // bvh/sort reads its input codes through texel views of bvh/keys and bvh/keys-alt (RadixKeyTexels);
    // unset = the device's choice (on for CPU devices, where it was measured; docs/bvh.md, "Texel reads").
    std::optional<bool> sortKeysFromTexels;
    // karras: lbvh_bottom_up reads the sorted codes through a texel view of bvh/keys, and karras-top-down's
    // searches do; unset = the device's choice (on for CPU devices, where it was measured).
    std::optional<bool> hierarchyKeysFromTexels;
    // karras: the climb reads the sibling's child slot through a storage texel view of the node array;
    // unset = the device's choice (on for CPU devices, where it was measured).
    std::optional<bool> hierarchySiblingsFromTexels;
    // karras: rows of subgroup-size leaves per subgroup of lbvh_bottom_up, 1 or 2: with 2 each lane climbs
    // from two leaves in turn, so the climb loop runs fewer iterations with idle lanes; 0 = the device's
    // choice (2 on CPU devices, where it was measured).
    uint32_t hierarchyRowsPerSubgroup = 0;
    // karras: the climb's visit exchange is a 32-bit imageAtomicExchange on a storage texel view of the visit
    // words, with each child's far end stored beside them, instead of a 64-bit atomic by address; unset =
    // the device's choice (on for CPU devices, where it was measured; docs/bvh.md, "The visit exchange").
    std::optional<bool> hierarchyVisitsAsTexels;
};

// bvh/sort's digit width by default: 10 bits (3 passes) for 30-bit codes on CPU devices, where a pass costs
// more than a 4x longer histogram (docs/bvh.md, "Sort digit width"); else 8.
uint32_t defaultSortDigitBits(const Context& ctx, uint32_t mortonBits);

class LbvhBuilder {
public:
    LbvhBuilder(const Context& ctx, const BuildOptions& options, const LbvhBuilderTuning& tuning = {});
    ~LbvhBuilder();
    LbvhBuilder(const LbvhBuilder&) = delete;
    LbvhBuilder& operator=(const LbvhBuilder&) = delete;

    // Sizes every buffer for up to triangleCount triangles (record() calls it; growing reallocates).
    void reserve(uint32_t triangleCount);

    // The passes read the triangles through geometry.texels; `geometry` must outlive the submit.
    void record(CommandRecorder& rec, const GpuSceneGeometry& geometry);
    // Stages 4 and 5 only (bvh/hierarchy, bvh/layout, bvh/boxes), from sorted keys the caller has put into
    // sortedKeys() (and for 63-bit codes the triangle ids into sortedPrimIds()); the leaves' boxes are those
    // of `geometry`'s triangles. Lets tests feed hand-made codes (duplicates, all equal) to both hierarchy
    // builders. Call reserve() first.
    void recordFromSortedCodes(CommandRecorder& rec, const GpuSceneGeometry& geometry, uint32_t triangleCount);

    Bvh bvh() const;
    // The result on the host (after the submit), for validation, SAH cost and the CPU ray test.
    BvhHost download() const;

    const BuildOptions& options() const { return options_; }
    // Every buffer the builder holds, i.e. its peak device memory during a build (the scene excluded).
    uint64_t deviceBytes() const;
    // What traversal keeps: nodes and primIndices.
    uint64_t bvhBytes() const;

    // Intermediates, for tests and the bench (writable for recordFromSortedCodes).
    // uint64 per triangle, ascending: 30-bit codes as code | triangle id << 32 (a keys-only sort), 63-bit
    // codes alone.
    Buffer& sortedKeys() const;
    // The triangle id of each sorted code (= Bvh::primIndices): the sort's values for 63-bit codes; for
    // 30-bit ones the hierarchy passes write it from the keys.
    Buffer& sortedPrimIds() const;
    Buffer& header() const;         // gpu::BvhBuildHeader

private:
    // bvh/hierarchy, bvh/layout, bvh/boxes and (maxLeafSize > 1) bvh/collapse.
    void matchGeometry(const GpuSceneGeometry& geometry);
    void recordTree(CommandRecorder& rec, VkDescriptorSet geometry, uint32_t triangleCount);

    struct Impl;
    BuildOptions options_;
    LbvhBuilderTuning tuning_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace rt
