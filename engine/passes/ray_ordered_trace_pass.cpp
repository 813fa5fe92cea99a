#include "engine/passes/ray_ordered_trace_pass.h"

#include <stdexcept>

#include "shaders/shared/pt.h"
#include "shaders/shared/raysort.h"

namespace rt {
namespace {

TracePassOptions orderedOptions(TracePassOptions options) {
    if (options.kernelSpecConstants.size() != gpu::kRaySortSpecTraceOrder - gpu::kPtSpecFeaturesTrace)
        throw std::logic_error(
            "RayOrderedTracePass: the trace options must end with the feature mask (id 6)");
    options.kernelSpecConstants.push_back(1u);  // kRaySortSpecTraceOrder
    return options;
}

}  // namespace

RayOrderedTracePass::RayOrderedTracePass(const Context& ctx, const PtLayouts& layouts, Stage stage,
                                         const TracePassOptions& options)
    : stage_(stage),
      kernel_(ctx, stage == Stage::Extend ? "pt/pt_extend" : "pt/pt_shadow",
              stage == Stage::Extend ? static_cast<uint32_t>(sizeof(gpu::Hit)) : 0u, orderedOptions(options),
              {layouts.scene(), layouts.frame()}) {}

void RayOrderedTracePass::record(CommandRecorder& rec, const TraceGeometryView& geometry,
                                 const TraceLaunch& launch, const Buffer& args, VkDeviceSize argsOffset,
                                 VkDeviceAddress order, const PtSets& sets) const {
    if (order == 0) throw std::logic_error("RayOrderedTracePass: no trace order");
    VkDescriptorSet extra[] = {sets.scene, sets.frame};
    kernel_.recordIndirect(rec, geometry, launch, args, argsOffset, order,
                           stage_ == Stage::Extend ? "extend" : "shadow", extra);
}

}  // namespace rt
