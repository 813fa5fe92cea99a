// Helpers every compute shader uses: the specialization constants set by ComputePipeline, the 2D grid
// flattening that lets one dispatch exceed maxComputeWorkGroupCount[0] (65535 on lavapipe), and typed
// views of device addresses.
#ifndef RT_LIB_COMMON_GLSL
#define RT_LIB_COMMON_GLSL

#extension GL_KHR_shader_subgroup_basic : require

// Specialization constant 0 is the workgroup size, 1 the device's subgroup size (pinned at pipeline
// creation with requiredSubgroupSize where the device allows it). Neither is ever hard-coded.
layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint kWorkgroupSize = 64;
layout(constant_id = 1) const uint kSubgroupSize = 32;

// CommandRecorder::dispatchGroups folds large group counts into x * y; this undoes it. Groups past the
// requested count exist when the count is not a multiple of 65535 and must return early.
uint linearGroupIndex() { return gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x; }
uint linearInvocationIndex() { return linearGroupIndex() * kWorkgroupSize + gl_LocalInvocationIndex; }

// The data block of this work-group under engine/vk/group_order.h's interleaved order: block
// (g * stride) mod groupCount for the dispatch's groupCount work-groups (stride coprime to it, so every
// block is taken once). Groups past groupCount keep their own index, which lies past the data.
uint interleavedGroupIndex(uint stride, uint groupCount) {
    uint g = linearGroupIndex();
    if (g >= groupCount) return g;
    return uint((uint64_t(g) * uint64_t(stride)) % uint64_t(groupCount));
}

layout(buffer_reference, std430, buffer_reference_align = 4) buffer UintArray { uint v[]; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Uint64Array { uint64_t v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) buffer FloatArray { float v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) buffer Vec4Array { vec4 v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) buffer UVec4Array { uvec4 v[]; };

#endif
