#pragma once
// A plain copy shader (one uvec4 per invocation): what one read and one write of each byte costs on this
// device, the practical ceiling rendertool-bench compares the sort's traffic with.
// Barrier contract: see engine/prims/prims_common.h. Timing scope: "copy".
#include "engine/prims/prims_common.h"
#include "engine/vk/pipeline.h"

namespace rt {

class CommandRecorder;
class Context;

class DeviceCopy {
public:
    explicit DeviceCopy(const Context& ctx);
    // Copies `bytes` (a multiple of 16) from src to dst; both 16-byte aligned, not overlapping.
    void record(CommandRecorder& rec, DeviceSpan src, DeviceSpan dst, VkDeviceSize bytes) const;

private:
    ComputePipeline copy_;
};

}  // namespace rt
