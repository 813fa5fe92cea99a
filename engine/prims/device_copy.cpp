#include "engine/prims/device_copy.h"

#include <algorithm>
#include <stdexcept>

#include "engine/vk/command_recorder.h"
#include "engine/vk/context.h"
#include "shaders/shared/prims.h"

namespace rt {

DeviceCopy::DeviceCopy(const Context& ctx)
    : copy_(ctx, PipelineDesc{"prims/copy", std::max(256u, ctx.subgroupSize()), sizeof(gpu::CopyPush)}) {}

void DeviceCopy::record(CommandRecorder& rec, DeviceSpan src, DeviceSpan dst, VkDeviceSize bytes) const {
    if (bytes % 16 != 0 || src.address % 16 != 0 || dst.address % 16 != 0)
        throw std::logic_error("DeviceCopy: sizes and addresses must be multiples of 16 bytes");
    if (bytes / 16 > UINT32_MAX) throw std::logic_error("DeviceCopy: more than 2^32 uvec4 in one copy");
    requireSpan(src, bytes, "DeviceCopy", "the source");
    requireSpan(dst, bytes, "DeviceCopy", "the destination");
    auto scope = rec.scope("copy");
    gpu::CopyPush push{src.address, dst.address, static_cast<uint32_t>(bytes / 16), 0};
    rec.bind(copy_);
    rec.push(push);
    rec.dispatchThreads(bytes / 16);
    rec.barrier();
}

}  // namespace rt
