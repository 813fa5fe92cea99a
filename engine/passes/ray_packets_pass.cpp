#include "engine/passes/ray_packets_pass.h"

#include <stdexcept>
#include <string>

#include "engine/vk/command_recorder.h"

namespace rt {

RayPacketsPass::RayPacketsPass(const Context& ctx) {
    for (uint32_t step = 0; step <= 1; ++step)
        pipelines_[step] = ComputePipeline(
            ctx,
            PipelineDesc{
                "raysort/ray_packets", gpu::kRaySortWorkgroupSize, sizeof(gpu::RaySortPacketsPush), {step}});
}

void RayPacketsPass::record(CommandRecorder& rec, const gpu::RaySortPacketsPush& push, uint32_t step,
                            const Buffer& args, VkDeviceSize argsOffset) const {
    if (step > 1) throw std::logic_error("RayPacketsPass: step " + std::to_string(step) + " does not exist");
    if (push.packetSize == 0) throw std::logic_error("RayPacketsPass: packets of 0 rays");
    rec.bind(pipelines_[step]);
    rec.push(push);
    rec.dispatchIndirect(args, argsOffset);
}

}  // namespace rt
