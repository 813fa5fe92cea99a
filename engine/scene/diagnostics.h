#pragma once

// Where in a glTF file a problem is, and the two ways to report it: a warning that the load survives, or
// an InputError that the loader turns into one SceneError line. Internal to engine/scene.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rt::scene::detail {

// Thrown below the loader boundary; what() is the message without the file name.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A path of glTF objects, "mesh 3, primitive 0, accessor 7". Cheap to copy at the granularity it is
// used (per primitive or accessor, never per vertex).
class Loc {
public:
    Loc() = default;
    explicit Loc(std::string text) : text_(std::move(text)) {}

    Loc with(std::string_view kind, int64_t index) const {
        return with(std::string(kind) + " " + std::to_string(index));
    }
    Loc with(const std::string& part) const { return Loc(text_.empty() ? part : text_ + ", " + part); }

    std::string message(const std::string& what) const { return text_.empty() ? what : text_ + ": " + what; }
    [[noreturn]] void fail(const std::string& what) const { throw InputError(message(what)); }
    const std::string& str() const { return text_; }

private:
    std::string text_;
};

struct Diagnostics {
    std::vector<std::string> warnings;
    std::map<std::string, uint64_t> perKind;  // warnCapped() calls by kind

    void warn(const Loc& loc, const std::string& what) { warnings.push_back(loc.message(what)); }

    // For warnings that repeat per primitive (CAD exports drop zero-area triangles in dozens of meshes):
    // the first few are kept, the rest summed up by finish().
    void warnCapped(const std::string& kind, const Loc& loc, const std::string& what) {
        if (++perKind[kind] <= kCapPerKind) warn(loc, what);
    }

    void finish() {
        for (const auto& [kind, count] : perKind) {
            if (count > kCapPerKind) {
                warnings.push_back(std::to_string(count - kCapPerKind) + " more primitives with " + kind +
                                   " (not listed)");
            }
        }
        perKind.clear();
    }

    static constexpr uint64_t kCapPerKind = 4;
};

}  // namespace rt::scene::detail
