#pragma once

// Bounds-checked reads of glTF accessors. tinygltf parses accessors and buffer views but checks none of
// their ranges, so every read goes through viewAccessor(), which proves that count * stride + offset
// fits the buffer view and the view fits its buffer (with overflow checks) before a byte is touched.

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "engine/scene/diagnostics.h"

namespace tinygltf {
class Model;
}

namespace rt::scene::detail {

struct AccessorView {
    const uint8_t* data = nullptr;  // first element; nullptr = no bufferView, all zeros (before sparse)
    uint64_t count = 0;
    uint64_t stride = 0;
    int componentType = 0;
    int components = 0;
    bool normalized = false;
};

// Validates accessor `index` as seen from `loc` and returns where its elements are. Fails with
// "<loc>, accessor 7: ..." on any range, stride, type or overflow problem.
AccessorView viewAccessor(const tinygltf::Model& model, int index, const Loc& loc);

// Reads an attribute as floats, applying `normalized` integer scaling and sparse substitution. The
// accessor must have exactly `components` components per element (named in the error as `semantic`).
std::vector<float> readFloats(const tinygltf::Model& model, int index, int components, const char* semantic,
                              const Loc& loc);

std::vector<glm::vec2> readVec2(const tinygltf::Model& model, int index, const char* semantic,
                                const Loc& loc);
std::vector<glm::vec3> readVec3(const tinygltf::Model& model, int index, const char* semantic,
                                const Loc& loc);
std::vector<glm::vec4> readVec4(const tinygltf::Model& model, int index, const char* semantic,
                                const Loc& loc);

// Index accessors: SCALAR of unsigned byte, short or int (sparse allowed).
std::vector<uint32_t> readIndices(const tinygltf::Model& model, int index, const Loc& loc);

uint64_t accessorCount(const tinygltf::Model& model, int index, const Loc& loc);

}  // namespace rt::scene::detail
