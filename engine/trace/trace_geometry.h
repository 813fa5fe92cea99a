#pragma once
// The geometry traversal reads (shaders/shared/trace.h): the BVH nodes and the triangles in leaf order,
// each as a texel buffer, bound together in one descriptor set. Built from a BVH on the host (the CPU
// builders of engine/bvh, test trees) or from one already on the GPU (LbvhBuilder), which never leaves it.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <span>

#include "engine/passes/trace_kernel_pass.h"
#include "engine/vk/buffer.h"
#include "engine/vk/descriptors.h"
#include "shaders/shared/bvh_node.h"

namespace rt {

class CommandRecorder;
class TraceGatherPass;
struct Bvh;
struct GpuSceneGeometry;

// A BVH in the layout of shaders/shared/bvh_node.h, on the host.
struct TraceHostBvh {
    std::span<const gpu::BvhNode> nodes;    // node 0 is the root; empty for a scene without triangles
    std::span<const uint32_t> primIndices;  // leaf-order slot -> triangle id
};

// A BVH on the GPU (LbvhBuilder's Bvh with the GpuSceneGeometry it was built from: traceGpuBvh()).
struct TraceGpuBvh {
    VkDescriptorSet geometry = VK_NULL_HANDLE;  // the scene's GpuSceneGeometry::texels set
    uint32_t triangleCount = 0;
    // nodeCount gpu::BvhNode from its start, created with VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT.
    // Borrowed, not copied: the trace geometry views it in place, so it must outlive the geometry and keep
    // this tree (an LbvhBuilder's record() overwrites it).
    const Buffer* nodes = nullptr;
    uint32_t nodeCount = 0;
    VkDeviceAddress primIndices = 0;    // triangleCount uint
    uint32_t depthBound = 0;            // >= the inner nodes on any root-to-leaf path
    VkDeviceAddress triangleFlags = 0;  // optional, gpu::kTraceTriangle* bits per triangle
};

TraceGpuBvh traceGpuBvh(const Bvh& bvh, const GpuSceneGeometry& geometry);

class TraceGeometry {
public:
    TraceGeometry() = default;
    // Validates the tree (indices in range, every node reached once), computes the exact stack need,
    // uploads and gathers; submits and waits. `triangleFlags` is empty or one entry per triangle.
    TraceGeometry(const Context& ctx, std::span<const glm::vec3> positions,
                  std::span<const glm::uvec3> triangles, const TraceHostBvh& bvh,
                  std::span<const uint32_t> triangleFlags = {});
    // Records the gather into `rec` and views bvh.nodes in place; usable once the caller has submitted it
    // (`gather` must live until then). The stack need is taken as depthBound - 1.
    TraceGeometry(const Context& ctx, CommandRecorder& rec, const TraceGatherPass& gather,
                  const TraceGpuBvh& bvh);
    TraceGeometry(TraceGeometry&&) noexcept = default;
    TraceGeometry& operator=(TraceGeometry&&) noexcept = default;

    TraceGeometryView view() const { return {set_.set(), rootIndex_, stackEntries_}; }
    uint32_t triangleCount() const { return triangleCount_; }
    uint32_t nodeCount() const { return nodeCount_; }
    uint32_t stackEntries() const { return stackEntries_; }
    // Device memory this geometry owns (a GPU tree's nodes stay the builder's).
    uint64_t sizeBytes() const { return nodes_.sizeBytes() + triangles_.sizeBytes(); }

private:
    void createViews(const Context& ctx, const Buffer& nodes);

    Buffer nodes_;  // a host tree's nodes; empty for a GPU tree, whose nodes are viewed where they are
    Buffer triangles_;
    TexelBufferView nodeView_;
    TexelBufferView triangleView_;
    BindingSet set_;
    uint32_t rootIndex_ = gpu::kBvhRootIndex;
    uint32_t stackEntries_ = 0;
    uint32_t triangleCount_ = 0;
    uint32_t nodeCount_ = 0;
};

// Exact stack need of a host tree: the most far children pending at once on any root-to-node path
// (each node with two inner children adds one). Throws std::invalid_argument naming the first bad node
// when an index is out of range or a node is reached twice.
uint32_t traceStackEntries(std::span<const gpu::BvhNode> nodes, uint32_t primCount);

}  // namespace rt
