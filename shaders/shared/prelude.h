// Included first by every header in shaders/shared/: lets one struct definition compile as C++ (inside
// namespace rt::gpu, with glm types) and as GLSL 460 (where the namespace macros vanish).
// Buffers are reached through 64-bit device addresses (GL_EXT_buffer_reference), so no pass is limited
// by maxStorageBufferRange (128 MiB on lavapipe) and no descriptor sets are needed for plain buffers.
#ifndef RT_SHARED_PRELUDE_H
#define RT_SHARED_PRELUDE_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
#define RT_GPU_BEGIN     \
    namespace rt::gpu {  \
    using uint = uint32_t; \
    using vec2 = glm::vec2; \
    using vec4 = glm::vec4; \
    using uvec2 = glm::uvec2; \
    using uvec4 = glm::uvec4; \
    using ivec4 = glm::ivec4; \
    using mat4 = glm::mat4;
#define RT_GPU_END }
#define RT_GPU_CONST inline constexpr uint32_t
using RtDeviceAddress = uint64_t;
#else
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference2 : require
#extension GL_EXT_scalar_block_layout : require
#define RT_GPU_BEGIN
#define RT_GPU_END
#define RT_GPU_CONST const uint
#define RtDeviceAddress uint64_t
#endif

#endif
