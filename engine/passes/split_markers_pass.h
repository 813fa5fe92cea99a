#pragma once
// bvh/hierarchy/markers for --bvh split-list: 3k flagged marker slots per adjacent pair
// (shaders/bvh/split_markers.comp).
#include <cstdint>

#include "engine/vk/pipeline.h"
#include "shaders/shared/bvh_build.h"

namespace rt {

class CommandRecorder;
class Context;

class SplitMarkersPass {
public:
    SplitMarkersPass(const Context& ctx, uint32_t mortonBits);
    // One thread per adjacent pair; the caller owns the buffers, the barriers and the timing scope.
    void record(CommandRecorder& rec, const gpu::BvhSplitMarkersPush& push) const;

private:
    ComputePipeline pipeline_;
};

}  // namespace rt
