#include "engine/passes/ray_hash_pass.h"

#include <stdexcept>

#include "engine/trace/ray_buffer.h"
#include "engine/vk/command_recorder.h"

namespace rt {

RayHashPass::RayHashPass(const Context& ctx)
    : ctx_(ctx), rayLayout_(ctx, traceRayBindings(), "raysort/hash-ray-layout") {}

const ComputePipeline& RayHashPass::pipeline(uint32_t keyWords, uint32_t keyKind, bool heads,
                                             bool values) const {
    ComputePipeline& p = pipelines_[keyWords - 1][keyKind][heads ? 1 : 0][values ? 1 : 0];
    if (!p.handle())
        p = ComputePipeline(ctx_, PipelineDesc{"raysort/ray_hash",
                                               gpu::kRaySortWorkgroupSize,
                                               sizeof(gpu::RaySortHashPush),
                                               {keyWords, keyKind, heads ? 1u : 0u, values ? 1u : 0u},
                                               {rayLayout_.layout()}});
    return p;
}

void RayHashPass::record(CommandRecorder& rec, const gpu::RaySortHashPush& push, VkDescriptorSet rays,
                         KeyWidth width, uint32_t keyKind, const Buffer& args,
                         VkDeviceSize argsOffset) const {
    if (keyKind > gpu::kRaySortKeyMorton) throw std::logic_error("RayHashPass: unknown key kind");
    if (push.originBits > gpu::kRaySortMaxOriginBits || push.dirBits > gpu::kRaySortMaxDirBits)
        throw std::logic_error("RayHashPass: more key bits than the hash supports");
    rec.bind(pipeline(static_cast<uint32_t>(width), keyKind, push.heads != 0, push.values != 0));
    rec.bindSet(rays);
    rec.push(push);
    rec.dispatchIndirect(args, argsOffset);
}

}  // namespace rt
