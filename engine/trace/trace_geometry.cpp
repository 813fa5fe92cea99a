#include "engine/trace/trace_geometry.h"

#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/bvh/gpu_scene_geometry.h"
#include "engine/bvh/lbvh_builder.h"
#include "engine/passes/trace_gather_pass.h"
#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"

namespace rt {
namespace {
constexpr VkBufferUsageFlags kTexelUsage = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;

uint32_t asUint(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

// The tree of a scene without triangles: one root whose two children are empty.
gpu::BvhNode emptyRoot() {
    const float inf = std::numeric_limits<float>::infinity();
    float invalid, zero = 0.0f;
    uint32_t bits = gpu::kBvhInvalidIndex;
    std::memcpy(&invalid, &bits, 4);
    glm::vec4 lo(inf, inf, inf, invalid), hi(-inf, -inf, -inf, zero);
    return {lo, hi, lo, hi};
}
}  // namespace

uint32_t traceStackEntries(std::span<const gpu::BvhNode> nodes, uint32_t primCount) {
    if (nodes.empty()) return 0;
    std::vector<uint8_t> seen(nodes.size(), 0);
    struct Entry {
        uint32_t node;
        uint32_t pending;  // far children on the stack when this node is fetched
    };
    std::vector<Entry> todo{{gpu::kBvhRootIndex, 0}};
    uint32_t most = 0;
    while (!todo.empty()) {
        Entry e = todo.back();
        todo.pop_back();
        if (e.node >= nodes.size())
            throw std::invalid_argument("BVH: child index " + std::to_string(e.node) + " past the " +
                                        std::to_string(nodes.size()) + " nodes");
        if (seen[e.node]++)
            throw std::invalid_argument("BVH: node " + std::to_string(e.node) + " is reached twice");
        const gpu::BvhNode& n = nodes[e.node];
        uint32_t inner = 0;
        for (auto [mn, mx] : {std::pair{n.leftMin, n.leftMax}, std::pair{n.rightMin, n.rightMax}}) {
            uint32_t index = asUint(mn.w), count = asUint(mx.w);
            if (index == gpu::kBvhInvalidIndex) continue;  // empty child
            if (count == 0) {
                ++inner;
                continue;
            }
            if (uint64_t{index} + count > primCount)
                throw std::invalid_argument("BVH: node " + std::to_string(e.node) + " has a leaf [" +
                                            std::to_string(index) + ", +" + std::to_string(count) +
                                            ") past the " + std::to_string(primCount) + " triangles");
        }
        // Visiting the nearer of two inner children leaves the farther one on the stack.
        uint32_t below = e.pending + (inner == 2 ? 1 : 0);
        most = std::max(most, below);
        if (asUint(n.leftMin.w) != gpu::kBvhInvalidIndex && asUint(n.leftMax.w) == 0)
            todo.push_back({asUint(n.leftMin.w), below});
        if (asUint(n.rightMin.w) != gpu::kBvhInvalidIndex && asUint(n.rightMax.w) == 0)
            todo.push_back({asUint(n.rightMin.w), below});
    }
    return most;
}

TraceGeometry::TraceGeometry(const Context& ctx, std::span<const glm::vec3> positions,
                             std::span<const glm::uvec3> triangles, const TraceHostBvh& bvh,
                             std::span<const uint32_t> triangleFlags)
    : triangleCount_(static_cast<uint32_t>(triangles.size())) {
    if (bvh.primIndices.size() != triangles.size())
        throw std::invalid_argument("trace geometry: " + std::to_string(bvh.primIndices.size()) +
                                    " primIndices for " + std::to_string(triangles.size()) + " triangles");
    if (!triangleFlags.empty() && triangleFlags.size() != triangles.size())
        throw std::invalid_argument("trace geometry: " + std::to_string(triangleFlags.size()) +
                                    " flags for " + std::to_string(triangles.size()) + " triangles");
    if (bvh.nodes.empty() && !triangles.empty())
        throw std::invalid_argument("trace geometry: a BVH without nodes");
    for (const glm::uvec3& t : triangles)
        if (t.x >= positions.size() || t.y >= positions.size() || t.z >= positions.size())
            throw std::invalid_argument("trace geometry: a vertex index past the " +
                                        std::to_string(positions.size()) + " vertices");
    for (uint32_t p : bvh.primIndices)
        if (p >= triangles.size())
            throw std::invalid_argument("trace geometry: primIndices entry " + std::to_string(p));
    stackEntries_ = traceStackEntries(bvh.nodes, triangleCount_);

    std::vector<gpu::BvhNode> root;
    std::span<const gpu::BvhNode> nodes = bvh.nodes;
    if (nodes.empty()) {
        root.push_back(emptyRoot());
        nodes = root;
    }
    nodeCount_ = static_cast<uint32_t>(nodes.size());
    nodes_ = Buffer(ctx, nodes.size_bytes(), MemoryUsage::DeviceLocal, "trace/nodes", kTexelUsage);
    nodes_.upload(nodes.data(), nodes.size_bytes());

    GpuSceneGeometry scene = GpuSceneGeometry::upload(ctx, positions, triangles);
    Buffer primBuffer(ctx, bvh.primIndices.size_bytes(), MemoryUsage::DeviceLocal,
                      "trace/upload-prim-indices");
    primBuffer.upload(bvh.primIndices.data(), bvh.primIndices.size_bytes());
    Buffer flagBuffer;
    if (!triangleFlags.empty()) {
        flagBuffer = Buffer(ctx, triangleFlags.size_bytes(), MemoryUsage::DeviceLocal, "trace/upload-flags");
        flagBuffer.upload(triangleFlags.data(), triangleFlags.size_bytes());
    }
    triangles_ = Buffer(ctx, uint64_t{triangleCount_} * gpu::kTraceTexelsPerTriangle * 16,
                        MemoryUsage::DeviceLocal, "trace/triangles", kTexelUsage);
    gpu::TraceGatherPush push{};
    push.primIndices = primBuffer.address();
    push.flags = flagBuffer.valid() ? flagBuffer.address() : 0;
    push.texels = triangles_.address();
    push.slotCount = triangleCount_;
    TraceGatherPass gather(ctx);
    CommandRecorder rec(ctx);
    gather.record(rec, push, scene.texels.set());
    rec.submitAndWait();
    createViews(ctx, nodes_);
}

TraceGpuBvh traceGpuBvh(const Bvh& bvh, const GpuSceneGeometry& geometry) {
    TraceGpuBvh out;
    out.geometry = geometry.texels.set();
    out.triangleCount = bvh.triangleCount;
    out.nodes = bvh.nodeBuffer;
    out.nodeCount = bvh.nodeCount;
    out.primIndices = bvh.primIndices;
    out.depthBound = bvh.maxDepth;
    return out;
}

TraceGeometry::TraceGeometry(const Context& ctx, CommandRecorder& rec, const TraceGatherPass& gather,
                             const TraceGpuBvh& bvh)
    : stackEntries_(bvh.depthBound > 0 ? bvh.depthBound - 1 : 0),
      triangleCount_(bvh.triangleCount),
      nodeCount_(bvh.nodeCount) {
    if (!bvh.nodes || bvh.nodeCount == 0 ||
        (bvh.triangleCount > 0 && (bvh.geometry == VK_NULL_HANDLE || !bvh.primIndices)))
        throw std::invalid_argument(
            "trace geometry: a GPU BVH needs nodes, and the scene's geometry texels and primIndices");
    if (bvh.nodes->sizeBytes() < uint64_t{bvh.nodeCount} * sizeof(gpu::BvhNode))
        throw std::invalid_argument("trace geometry: node buffer '" + bvh.nodes->name() + "' holds " +
                                    std::to_string(bvh.nodes->sizeBytes()) + " bytes, not " +
                                    std::to_string(bvh.nodeCount) + " nodes");
    if (!(bvh.nodes->usage() & kTexelUsage))
        throw std::invalid_argument("trace geometry: node buffer '" + bvh.nodes->name() +
                                    "' was not created for texel views");
    triangles_ = Buffer(ctx, uint64_t{triangleCount_} * gpu::kTraceTexelsPerTriangle * 16,
                        MemoryUsage::DeviceLocal, "trace/triangles", kTexelUsage);
    gpu::TraceGatherPush push{bvh.primIndices, bvh.triangleFlags, triangles_.address(), triangleCount_, 0};
    gather.record(rec, push, bvh.geometry);
    rec.barrier();
    createViews(ctx, *bvh.nodes);
}

void TraceGeometry::createViews(const Context& ctx, const Buffer& nodes) {
    nodeView_ = TexelBufferView(ctx, nodes, VK_FORMAT_R32G32B32A32_SFLOAT, 16, "trace/nodes-view");
    triangleView_ =
        TexelBufferView(ctx, triangles_, VK_FORMAT_R32G32B32A32_SFLOAT, 16, "trace/triangles-view");
    set_ = BindingSet(ctx, traceGeometryBindings(), "trace/geometry");
    set_.writeTexelBuffer(gpu::kTraceBindingNodes, nodeView_);
    set_.writeTexelBuffer(gpu::kTraceBindingTriangles, triangleView_);
}

}  // namespace rt
