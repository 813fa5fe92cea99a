#pragma once
// The CPU binned-SAH reference builder (Wald 2007, "On fast Construction of SAH-based Bounding Volume
// Hierarchies"): top-down, each node split on the best of binCount planes per axis over its centroid box.
// rendertool-bench compares every GPU tree's SAH cost with this one and with Embree's. No Vulkan here.
#include <cstdint>
#include <span>

#include "engine/bvh/bvh_host.h"

namespace rt {

struct SahBuildOptions {
    uint32_t binCount = 32;
    uint32_t maxLeafSize = 1;  // 1: every leaf holds one triangle, like the LBVH builders
    SahConstants constants;    // also decides leaf-versus-split when maxLeafSize > 1
};

// Centre points are the box centres. Triangles whose centres coincide are split at the median.
BvhHost buildBinnedSahCpu(std::span<const Aabb> primBoxes, const SahBuildOptions& options = {});

}  // namespace rt
