#pragma once
// Interleaved work-group order for passes whose work per work-group is uneven (traversal: a ray that
// misses costs a few node steps, one into a dense mesh hundreds). lavapipe hands each worker thread one
// fixed contiguous block of work-groups, so with rays in image order one thread can get the busy half
// of the image and the other wait (measured on the trace bench: the busier half of the work-groups held
// up to 78 % of the loop iterations). Work-group g therefore takes data block (g * stride) mod count with a
// stride near count / golden ratio, coprime to count: a permutation under which every contiguous run of
// work-groups samples the whole range evenly, whatever the number of threads. Devices that schedule
// work-groups dynamically lose nothing: a block is still one work-group's consecutive items.
// GLSL side: interleavedGroupIndex() in shaders/lib/common.glsl.
#include <cstdint>

namespace rt {

// The stride for `groupCount` work-groups (1 for counts below 3, where there is nothing to interleave).
uint32_t interleavedGroupStride(uint64_t groupCount);

}  // namespace rt
