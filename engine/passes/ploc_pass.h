#pragma once
// The kernels of bvh/hierarchy for --bvh ploc (shaders/bvh/ploc_*.comp), one class: they share one
// push block (gpu::BvhPlocPush) and differ only in their shader and in which descriptor set they read
// (the geometry texels for init, a cluster array's texels for nearest and merge, none otherwise).
// engine/bvh/ploc_hierarchy.h sequences them.
#include <cstdint>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class Buffer;
class CommandRecorder;
class Context;

enum class PlocKernel {
    Init,     // ploc_init: leaf clusters from the sorted keys (reads the geometry texels)
    Nearest,  // ploc_nearest: each cluster's nearest neighbour and whether it survives (cluster texels)
    Merge,    // ploc_merge: nodes of the merged pairs and the compacted next array (reads the cluster texels)
    Advance,  // ploc_advance: the next iteration's cluster count and indirect dispatch
    Finish,   // ploc_finish: the last few hundred clusters merged by one work-group
};

// The descriptor layout of a cluster array's set: one RGBA32F uniform texel buffer at binding 0.
std::vector<BindingDesc> plocClusterBindings();

class PlocPass {
public:
    PlocPass(const Context& ctx, PlocKernel kernel, uint32_t mortonBits);
    // Binds, pushes and dispatches; the caller owns the buffers, barriers and timing scope.
    // One thread per triangle (Init), or the dispatch in state.args (Nearest, Merge), or one
    // invocation (Advance), or one work-group (Finish). `set`: the geometry texels for Init, a cluster set for Nearest and Merge.
    void record(CommandRecorder& rec, const gpu::BvhPlocPush& push, const Buffer& state,
                VkDescriptorSet set = VK_NULL_HANDLE) const;

private:
    PlocKernel kernel_;
    BindingSet setLayout_;  // only its layout (Init, Nearest, Merge)
    ComputePipeline pipeline_;
};

}  // namespace rt
