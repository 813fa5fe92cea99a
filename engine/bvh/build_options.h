#pragma once
// How the GPU BVH is built (issue 5): the hierarchy builder, the Morton code width and lattice, the centre
// point of a triangle and the leaf size. The parse helpers back rendertool's --bvh, --morton-bits,
// --morton-lattice, --centroid and --max-leaf-size options and throw std::invalid_argument naming the
// accepted values.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rt {

enum class BuilderKind {
    SplitList,  // the seed's split-list construction: markers, compaction, stable sort by level
    Karras,     // Karras 2012's radix tree, built bottom-up as Apetrei 2014 (one thread per leaf)
    // The same tree by Karras 2012's own method: one thread per inner node finds its range and split by
    // binary searches, then bvh/layout and a bottom-up box pass with atomic visit counters.
    KarrasTopDown,
    Ploc,  // Meister & Bittner 2018's locally-ordered clustering over the sorted codes (SAH quality)
};

enum class CentroidKind {
    Barycenter,  // (a + b + c) / 3
    BBox,        // the centre of the triangle's box
};

// The lattice the centre points are quantized on, 2^k cells along the scene box's longest axis.
enum class MortonLattice {
    Box,   // the seed's: the scene box scaled to the unit cube, 2^k cells along every axis
    Cube,  // cubic cells: the box's longest extent on every axis, so short axes get fewer cells
};

struct BuildOptions {
    BuilderKind builder = BuilderKind::Karras;
    uint32_t mortonBits = 30;  // 30 (k = 10) or 63 (k = 21)
    // The box centre by default: it gives about 8% lower SAH cost than the barycentre on the generated
    // sphere scenes (thin pole triangles' barycentres sit off their boxes' centres), on a par with Embree's
    // Morton builder, which uses box centres too (docs/bvh.md).
    CentroidKind centroid = CentroidKind::BBox;
    // Subtrees of at most this many triangles become one leaf (1 = the seed's one triangle per leaf).
    uint32_t maxLeafSize = 1;
    // Cubic cells by default: on the shared scenes they give up to 26% lower SAH cost than the seed's
    // box-shaped ones (whose cells stretch along a scene's long axis) and LBVH traversal 1.0-1.45x faster
    // (docs/bvh.md, "Lattice"); Box is the seed's mapping exactly.
    MortonLattice lattice = MortonLattice::Cube;
    // Also report each node's parent link (Bvh::parents, BvhHost::parents). Nothing in the renderer reads
    // them: traversal walks down with a stack, and no pass refits. Off, the karras pass skips their store,
    // about 8% of spheres-1M's bvh/hierarchy (docs/bvh.md "Parent links"), and Bvh::parents is 0; split-list,
    // PLOC and --max-leaf-size builds still make them for their own passes but do not report them. Embree's
    // builders, the bench's baseline, make none.
    bool parentLinks = false;
};

inline BuilderKind parseBuilderKind(std::string_view text) {
    if (text == "split-list") return BuilderKind::SplitList;
    if (text == "karras") return BuilderKind::Karras;
    if (text == "karras-top-down") return BuilderKind::KarrasTopDown;
    if (text == "ploc") return BuilderKind::Ploc;
    throw std::invalid_argument("--bvh must be split-list, karras, karras-top-down or ploc, not '" +
                                std::string(text) + "'");
}

inline uint32_t parseMortonBits(std::string_view text) {
    if (text == "30") return 30;
    if (text == "63") return 63;
    throw std::invalid_argument("--morton-bits must be 30 or 63, not '" + std::string(text) + "'");
}

inline CentroidKind parseCentroidKind(std::string_view text) {
    if (text == "barycenter") return CentroidKind::Barycenter;
    if (text == "bbox") return CentroidKind::BBox;
    throw std::invalid_argument("--centroid must be barycenter or bbox, not '" + std::string(text) + "'");
}

inline MortonLattice parseMortonLattice(std::string_view text) {
    if (text == "cube") return MortonLattice::Cube;
    if (text == "box") return MortonLattice::Box;
    throw std::invalid_argument("--morton-lattice must be cube or box, not '" + std::string(text) + "'");
}

inline uint32_t parseMaxLeafSize(std::string_view text) {
    uint64_t value = 0;
    bool ok = !text.empty() && text.size() <= 4;
    for (char c : text) {
        if (c < '0' || c > '9') ok = false;
        value = value * 10 + static_cast<uint64_t>(c - '0');
    }
    if (!ok || value < 1 || value > 64)
        throw std::invalid_argument("--max-leaf-size must be an integer in 1..64, not '" + std::string(text) +
                                    "'");
    return static_cast<uint32_t>(value);
}

inline std::string toString(BuilderKind kind) {
    switch (kind) {
        case BuilderKind::SplitList: return "split-list";
        case BuilderKind::Karras: return "karras";
        case BuilderKind::KarrasTopDown:
            return "karras-top-down";
        case BuilderKind::Ploc: return "ploc";
    }
    return "unknown";
}
inline std::string toString(CentroidKind kind) {
    return kind == CentroidKind::BBox ? "bbox" : "barycenter";
}
inline std::string toString(MortonLattice lattice) {
    return lattice == MortonLattice::Cube ? "cube" : "box";
}

// Throws std::invalid_argument for values the builder does not support (checked before any GPU work).
inline void validate(const BuildOptions& options) {
    if (options.mortonBits != 30 && options.mortonBits != 63)
        throw std::invalid_argument("--morton-bits must be 30 or 63");
    if (options.maxLeafSize < 1 || options.maxLeafSize > 64)
        throw std::invalid_argument("--max-leaf-size must be in 1..64");
    // The collapse turns a subtree into a range of the sorted order; PLOC's subtrees are not ranges.
    if (options.builder == BuilderKind::Ploc && options.maxLeafSize > 1)
        throw std::invalid_argument(
            "--max-leaf-size above 1 needs --bvh karras, karras-top-down or split-list, not ploc");
}

}  // namespace rt
