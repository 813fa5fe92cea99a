#pragma once
// SPIR-V compiled from shaders/**/*.comp at build time and linked into rt_shaders.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace rt::shaders {
// Name is the path below shaders/ without ".comp", e.g. "prims/scan_reduce". Throws if unknown.
std::span<const uint32_t> findShader(std::string_view name);
std::vector<std::string_view> shaderNames();
}  // namespace rt::shaders
