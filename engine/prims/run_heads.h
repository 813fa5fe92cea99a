#pragma once
// Head flags for runs of equal keys: flags[i] = 1 when i == 0 or keys[i] != keys[i-1], else 0, for 32- or
// 64-bit keys (ray hashes, Morton codes). One invocation per element.
// Barrier contract: see engine/prims/prims_common.h. Timing scope: "run_heads".
#include "engine/prims/prims_common.h"
#include "engine/vk/pipeline.h"

namespace rt {

class CommandRecorder;
class Context;

class RunHeads {
public:
    explicit RunHeads(const Context& ctx);

    // keys: count keys of `width`; flags: count uint32, must not overlap keys. Needs no scratch.
    void record(CommandRecorder& rec, DeviceSpan keys, KeyWidth width, DeviceSpan flags,
                ElementCount count) const;

private:
    ComputePipeline keys32_;
    ComputePipeline keys64_;
};

}  // namespace rt
