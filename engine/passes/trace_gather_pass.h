#pragma once
// Puts the triangles in leaf order for traversal: shaders/trace/trace_gather.comp. GPU-built nodes are
// not copied: traversal views the builder's node buffer (engine/trace/trace_geometry.h).
#include <vulkan/vulkan.h>

#include "engine/vk/descriptors.h"
#include "engine/vk/pipeline.h"
#include "shaders/shared/trace.h"

namespace rt {

class CommandRecorder;
class Context;

class TraceGatherPass {
public:
    explicit TraceGatherPass(const Context& ctx);
    // See gpu::TraceGatherPush for the buffers; the caller sizes them. `geometry` is the scene's
    // GpuSceneGeometry::texels set. Scope "trace/gather".
    void record(CommandRecorder& rec, const gpu::TraceGatherPush& push, VkDescriptorSet geometry) const;

private:
    BindingSet geometryLayout_;  // only its layout: any GpuSceneGeometry::texels set matches it
    ComputePipeline pipeline_;
};

}  // namespace rt
