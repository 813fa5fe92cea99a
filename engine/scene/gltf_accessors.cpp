#include "engine/scene/gltf_accessors.h"

#include <tiny_gltf.h>

#include <cstring>
#include <limits>

namespace rt::scene::detail {
namespace {

// No glTF accessor can address more elements than this; it also keeps count * 16 floats in size_t.
constexpr uint64_t kMaxElements = uint64_t{1} << 32;

int componentBytes(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;  // INT and DOUBLE are not glTF 2.0 accessor types
    }
}

const char* componentName(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_INT:
            return "INT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return "FLOAT";
        default:
            return "an unknown component type";
    }
}

int typeComponents(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
        case TINYGLTF_TYPE_MAT2:
            return 4;
        case TINYGLTF_TYPE_MAT3:
            return 9;
        case TINYGLTF_TYPE_MAT4:
            return 16;
        default:
            return 0;
    }
}

std::string typeName(int components) {
    return components == 1 ? "SCALAR" : "VEC" + std::to_string(components);
}

// [offset, offset + length) must lie inside [0, size); written so that nothing can overflow.
bool rangeFits(uint64_t offset, uint64_t length, uint64_t size) {
    return offset <= size && length <= size - offset;
}

// The bytes a strided run of `count` elements spans, or nullopt-like false on overflow.
bool spanBytes(uint64_t count, uint64_t stride, uint64_t elementBytes, uint64_t* bytes) {
    if (count == 0) {
        *bytes = 0;
        return true;
    }
    uint64_t head = 0;
    if (__builtin_mul_overflow(count - 1, stride, &head)) return false;
    return !__builtin_add_overflow(head, elementBytes, bytes);
}

struct ViewBytes {
    const uint8_t* data;
    uint64_t length;
    uint64_t stride;  // 0 = tightly packed
};

ViewBytes viewBufferView(const tinygltf::Model& model, int index, const Loc& loc) {
    if (index < 0 || static_cast<size_t>(index) >= model.bufferViews.size()) {
        loc.fail("bufferView " + std::to_string(index) + " does not exist (the file has " +
                 std::to_string(model.bufferViews.size()) + ")");
    }
    const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(index)];
    Loc viewLoc = loc.with("bufferView", index);
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size()) {
        viewLoc.fail("buffer " + std::to_string(view.buffer) + " does not exist (the file has " +
                     std::to_string(model.buffers.size()) + ")");
    }
    const std::vector<unsigned char>& bytes = model.buffers[static_cast<size_t>(view.buffer)].data;
    if (!rangeFits(view.byteOffset, view.byteLength, bytes.size())) {
        viewLoc.fail("bytes " + std::to_string(view.byteOffset) + " + " + std::to_string(view.byteLength) +
                     " lie outside buffer " + std::to_string(view.buffer) + " of " +
                     std::to_string(bytes.size()) + " bytes");
    }
    return {bytes.data() + view.byteOffset, view.byteLength, view.byteStride};
}

const uint8_t* checkedRun(const ViewBytes& view, uint64_t offset, uint64_t count, uint64_t stride,
                          uint64_t elementBytes, const Loc& loc) {
    uint64_t bytes = 0;
    if (!spanBytes(count, stride, elementBytes, &bytes)) {
        loc.fail("count " + std::to_string(count) + " x stride " + std::to_string(stride) + " overflows");
    }
    if (!rangeFits(offset, bytes, view.length)) {
        loc.fail("count " + std::to_string(count) + " x stride " + std::to_string(stride) + " from offset " +
                 std::to_string(offset) + " needs " + std::to_string(bytes) + " bytes past the offset, " +
                 "but the bufferView has " + std::to_string(view.length));
    }
    return view.data + offset;
}

template <typename T>
float toFloat(T value, bool normalized) {
    if (!normalized) return static_cast<float>(value);
    // glTF's normalization rules: unsigned divide by max, signed divide by max and clamp at -1.
    constexpr float kMax = static_cast<float>(std::numeric_limits<T>::max());
    float scaled = static_cast<float>(value) / kMax;
    return std::is_signed_v<T> ? std::max(scaled, -1.0f) : scaled;
}

template <typename T>
void readRun(const AccessorView& view, float* out) {
    const size_t comps = static_cast<size_t>(view.components);
    if constexpr (std::is_same_v<T, float>) {
        if (view.stride == comps * sizeof(float)) {
            std::memcpy(out, view.data, view.count * comps * sizeof(float));
            return;
        }
    }
    for (uint64_t i = 0; i < view.count; ++i) {
        const uint8_t* element = view.data + i * view.stride;
        for (size_t c = 0; c < comps; ++c) {
            T value;
            std::memcpy(&value, element + c * sizeof(T), sizeof(T));
            out[i * comps + c] = toFloat(value, view.normalized);
        }
    }
}

void readDense(const AccessorView& view, float* out) {
    // No data: the caller zero-filled. No elements: `out` may be an empty vector's null data(), which
    // memcpy must not be given even for 0 bytes (found by tools/fuzz.sh).
    if (view.data == nullptr || view.count == 0) return;
    switch (view.componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            readRun<int8_t>(view, out);
            break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            readRun<uint8_t>(view, out);
            break;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            readRun<int16_t>(view, out);
            break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            readRun<uint16_t>(view, out);
            break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            readRun<uint32_t>(view, out);
            break;
        default:
            readRun<float>(view, out);
            break;
    }
}

uint32_t readIndexAt(const uint8_t* data, uint64_t i, int bytes) {
    switch (bytes) {
        case 1:
            return data[i];
        case 2: {
            uint16_t v;
            std::memcpy(&v, data + i * 2, 2);
            return v;
        }
        default: {
            uint32_t v;
            std::memcpy(&v, data + i * 4, 4);
            return v;
        }
    }
}

struct SparseRuns {
    std::vector<uint32_t> targets;  // element indices being replaced
    AccessorView values;            // same element type as the accessor
};

SparseRuns viewSparse(const tinygltf::Model& model, const tinygltf::Accessor& accessor,
                      const AccessorView& dense, const Loc& loc) {
    Loc sparseLoc = loc.with("sparse");
    const auto& sparse = accessor.sparse;
    if (sparse.count < 1 || static_cast<uint64_t>(sparse.count) > dense.count) {
        sparseLoc.fail("count " + std::to_string(sparse.count) + " is not in 1.." +
                       std::to_string(dense.count));
    }
    const int ct = sparse.indices.componentType;
    if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        sparseLoc.fail(std::string("indices must be unsigned integers, got ") + componentName(ct));
    }
    const int indexBytes = componentBytes(ct);
    if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) sparseLoc.fail("negative byteOffset");
    const uint64_t count = static_cast<uint64_t>(sparse.count);
    Loc indicesLoc = sparseLoc.with("indices");
    ViewBytes indexView = viewBufferView(model, sparse.indices.bufferView, indicesLoc);
    const uint8_t* indexData = checkedRun(
        indexView, static_cast<uint64_t>(sparse.indices.byteOffset), count, static_cast<uint64_t>(indexBytes),
        static_cast<uint64_t>(indexBytes), indicesLoc.with("bufferView", sparse.indices.bufferView));
    SparseRuns runs;
    runs.targets.resize(count);
    for (uint64_t i = 0; i < count; ++i) {
        runs.targets[i] = readIndexAt(indexData, i, indexBytes);
        if (runs.targets[i] >= dense.count) {
            indicesLoc.fail("index " + std::to_string(runs.targets[i]) + " out of range for " +
                            std::to_string(dense.count) + " elements");
        }
    }
    Loc valuesLoc = sparseLoc.with("values");
    const uint64_t elementBytes =
        static_cast<uint64_t>(dense.components * componentBytes(dense.componentType));
    ViewBytes valueView = viewBufferView(model, sparse.values.bufferView, valuesLoc);
    runs.values = dense;
    runs.values.count = count;
    runs.values.stride = elementBytes;
    runs.values.data =
        checkedRun(valueView, static_cast<uint64_t>(sparse.values.byteOffset), count, elementBytes,
                   elementBytes, valuesLoc.with("bufferView", sparse.values.bufferView));
    return runs;
}

void applySparse(const tinygltf::Model& model, const tinygltf::Accessor& accessor, const AccessorView& dense,
                 const Loc& loc, float* out) {
    SparseRuns runs = viewSparse(model, accessor, dense, loc);
    const size_t comps = static_cast<size_t>(dense.components);
    std::vector<float> values(runs.targets.size() * comps);
    readDense(runs.values, values.data());
    for (size_t i = 0; i < runs.targets.size(); ++i) {
        std::memcpy(out + size_t{runs.targets[i]} * comps, values.data() + i * comps, comps * sizeof(float));
    }
}

uint64_t totalBufferBytes(const tinygltf::Model& model) {
    uint64_t total = 0;
    for (const auto& buffer : model.buffers) total += buffer.data.size();
    return total;
}

const tinygltf::Accessor& accessorAt(const tinygltf::Model& model, int index, const Loc& loc) {
    if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) {
        loc.fail("accessor " + std::to_string(index) + " does not exist (the file has " +
                 std::to_string(model.accessors.size()) + ")");
    }
    return model.accessors[static_cast<size_t>(index)];
}

}  // namespace

AccessorView viewAccessor(const tinygltf::Model& model, int index, const Loc& loc) {
    const tinygltf::Accessor& accessor = accessorAt(model, index, loc);
    Loc accessorLoc = loc.with("accessor", index);
    AccessorView view;
    view.componentType = accessor.componentType;
    view.components = typeComponents(accessor.type);
    view.normalized = accessor.normalized;
    view.count = accessor.count;
    const int bytes = componentBytes(accessor.componentType);
    if (bytes == 0)
        accessorLoc.fail(std::string("componentType ") + componentName(accessor.componentType) +
                         " is not allowed");
    if (view.components == 0) accessorLoc.fail("unknown type " + std::to_string(accessor.type));
    if (view.count > kMaxElements) {
        accessorLoc.fail("count " + std::to_string(view.count) +
                         " x stride overflows (more than 2^32 elements)");
    }
    const uint64_t elementBytes = static_cast<uint64_t>(bytes) * static_cast<uint64_t>(view.components);
    view.stride = elementBytes;
    if (accessor.bufferView < 0) {
        // All zeros (sparse may patch some). Nothing in the file backs them, so cap the count by the file's
        // real data, or a few bytes of JSON could demand gigabytes of zeros.
        if (view.count > std::max<uint64_t>(totalBufferBytes(model), 65536)) {
            accessorLoc.fail("count " + std::to_string(view.count) +
                             " without a bufferView exceeds the file's data");
        }
        return view;
    }
    ViewBytes bytesOfView = viewBufferView(model, accessor.bufferView, accessorLoc);
    if (bytesOfView.stride != 0) {
        if (bytesOfView.stride < elementBytes) {
            accessorLoc.with("bufferView", accessor.bufferView)
                .fail("byteStride " + std::to_string(bytesOfView.stride) + " is smaller than the " +
                      std::to_string(elementBytes) + "-byte element");
        }
        view.stride = bytesOfView.stride;
    }
    view.data = checkedRun(bytesOfView, accessor.byteOffset, view.count, view.stride, elementBytes,
                           accessorLoc.with("bufferView", accessor.bufferView));
    return view;
}

uint64_t accessorCount(const tinygltf::Model& model, int index, const Loc& loc) {
    return viewAccessor(model, index, loc).count;
}

namespace {
// Validates the accessor as an attribute of `components` components and fills `out` (zeroed, count *
// components floats) with its dense data and sparse substitutions.
AccessorView attributeView(const tinygltf::Model& model, int index, int components, const char* semantic,
                           const Loc& loc) {
    AccessorView view = viewAccessor(model, index, loc);
    if (view.components != components) {
        loc.with("accessor", index)
            .fail(std::string(semantic) + " must be " + typeName(components) + ", got " +
                  typeName(view.components));
    }
    return view;
}

void fillAttribute(const tinygltf::Model& model, int index, const AccessorView& view, const Loc& loc,
                   float* out) {
    readDense(view, out);
    const tinygltf::Accessor& accessor = model.accessors[static_cast<size_t>(index)];
    if (accessor.sparse.isSparse) applySparse(model, accessor, view, loc.with("accessor", index), out);
}

template <typename Vec>
std::vector<Vec> readVectors(const tinygltf::Model& model, int index, const char* semantic, const Loc& loc) {
    static_assert(sizeof(Vec) == sizeof(float) * Vec::length());
    AccessorView view = attributeView(model, index, Vec::length(), semantic, loc);
    std::vector<Vec> out(view.count, Vec(0.0f));
    fillAttribute(model, index, view, loc, reinterpret_cast<float*>(out.data()));
    return out;
}
}  // namespace

std::vector<float> readFloats(const tinygltf::Model& model, int index, int components, const char* semantic,
                              const Loc& loc) {
    AccessorView view = attributeView(model, index, components, semantic, loc);
    std::vector<float> out(view.count * static_cast<uint64_t>(components), 0.0f);
    fillAttribute(model, index, view, loc, out.data());
    return out;
}

std::vector<glm::vec2> readVec2(const tinygltf::Model& model, int index, const char* semantic,
                                const Loc& loc) {
    return readVectors<glm::vec2>(model, index, semantic, loc);
}
std::vector<glm::vec3> readVec3(const tinygltf::Model& model, int index, const char* semantic,
                                const Loc& loc) {
    return readVectors<glm::vec3>(model, index, semantic, loc);
}
std::vector<glm::vec4> readVec4(const tinygltf::Model& model, int index, const char* semantic,
                                const Loc& loc) {
    return readVectors<glm::vec4>(model, index, semantic, loc);
}

std::vector<uint32_t> readIndices(const tinygltf::Model& model, int index, const Loc& loc) {
    AccessorView view = viewAccessor(model, index, loc);
    const tinygltf::Accessor& accessor = model.accessors[static_cast<size_t>(index)];
    Loc accessorLoc = loc.with("accessor", index);
    const int ct = view.componentType;
    if (view.components != 1) accessorLoc.fail("indices must be SCALAR, got " + typeName(view.components));
    if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        accessorLoc.fail(std::string("indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, got ") +
                         componentName(ct));
    }
    std::vector<uint32_t> out(view.count, 0);
    const int bytes = componentBytes(ct);
    if (view.data != nullptr) {
        if (bytes == 4 && view.stride == 4) {
            std::memcpy(out.data(), view.data, view.count * 4);
        } else {
            for (uint64_t i = 0; i < view.count; ++i)
                out[i] = readIndexAt(view.data + i * view.stride, 0, bytes);
        }
    }
    if (accessor.sparse.isSparse) {
        SparseRuns runs = viewSparse(model, accessor, view, accessorLoc);
        for (size_t i = 0; i < runs.targets.size(); ++i) {
            out[runs.targets[i]] = readIndexAt(runs.values.data, i, bytes);
        }
    }
    return out;
}

}  // namespace rt::scene::detail
