#pragma once

// How much a point is enclosed by a scene's surfaces, measured by casting rays from it on the CPU: from
// inside a room almost every ray meets a wall that faces the point; from the middle of an object's
// bounding box, many rays leave through open sides, and those that hit a closed object meet the back of
// its surface. The default camera (camera.h) uses this to tell interiors from objects.
//
// Two ways to cast them, neither of which builds a tree over the triangles (a BVH over 10 M triangles
// would cost more than loading them; rt_scene has no Vulkan and cannot use engine/bvh, which sits above
// it): a pinhole view (measureView) projects every triangle once against a small grid of pixel centres,
// and rays in all directions from a point run through a uniform grid of triangle references
// (TriangleGrid: Amanatides & Woo 1987, "A Fast Voxel Traversal Algorithm for Ray Tracing").

#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "engine/scene/scene.h"

namespace rt::scene {

inline constexpr uint64_t kMaxGroups = uint64_t{1} << 20;

struct EnclosureHit {
    float t = 0.0f;
    uint32_t triangle = 0;
    bool frontFacing = false;  // the triangle's shading normal faces the ray's origin
};

class TriangleGrid {
public:
    // References every triangle from the cells its bounding box overlaps and its plane crosses; the
    // grid borrows the three arrays, which must outlive it. It has about `targetCells` cells (at most
    // 128 per axis) over the bounds of the positions, fewer when the references would exceed a budget
    // proportional to the triangle count (scenes of a few huge triangles), so that building never costs
    // much more than reading the triangles. Scenes of more than `maxGroups` triangles are referenced in
    // groups of consecutive triangles (which lie close together in a mesh), each group from the cells
    // of its box: on a 10 M triangle scene that cut the build from 1.6 s to 0.35 s (this 2-core VM,
    // busy).
    TriangleGrid(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                 std::span<const glm::uvec3> triangles, uint64_t targetCells, uint64_t maxGroups = kMaxGroups);

    // The closest hit with t > tMin (double-sided Moller-Trumbore); false when the ray leaves the grid.
    bool closestHit(const glm::vec3& origin, const glm::vec3& direction, float tMin, EnclosureHit& hit) const;

    glm::uvec3 cellsPerAxis() const { return dims_; }
    uint64_t referenceCount() const { return refs_.size(); }
    uint32_t groupSize() const { return groupSize_; }

private:
    bool intersect(uint32_t triangle, const glm::vec3& origin, const glm::vec3& direction, float tMin,
                   float tMax, EnclosureHit& hit) const;
    // Calls visit(cellIndex) for the cells group `group` is referenced from; returns the cells examined.
    template <typename Visit>
    uint64_t forEachCell(uint32_t group, Visit&& visit) const;

    std::span<const glm::vec3> positions_;
    std::span<const glm::vec3> normals_;
    std::span<const glm::uvec3> triangles_;
    uint32_t groupSize_ = 1;  // triangles [g * groupSize_, (g + 1) * groupSize_) form group g
    glm::vec3 lo_{0.0f};
    glm::vec3 cellSize_{1.0f};
    glm::vec3 cellsPerUnit_{1.0f};
    glm::uvec3 dims_{1u};
    std::vector<uint32_t> cellStart_;  // dims.x * dims.y * dims.z + 1 offsets into refs_
    std::vector<uint32_t> refs_;       // group indices, grouped by cell
};

// The shares of `directions` whose first hit is a surface facing `point` (front) or turned away from it
// (back); the rest leave the scene.
struct Enclosure {
    float front = 0.0f;
    float back = 0.0f;
};

Enclosure measureEnclosure(const TriangleGrid& grid, const glm::vec3& point,
                           std::span<const glm::vec3> directions, float tMin);

// What a grid of rays through a pinhole camera's image meets first: surfaces facing the camera, or
// turned away from it (the rest see nothing). One pass over the triangles, no acceleration structure:
// each triangle is projected onto the image, and only the rays whose pixel centre falls inside its
// projected box are tested exactly (Moller-Trumbore), so a dense mesh costs about one multiply-add pass
// over its vertices. Triangles reaching behind the camera are tested against every ray.
struct ViewCoverage {
    uint32_t front = 0;
    uint32_t back = 0;
    uint32_t rays = 0;
};

struct PinholeView {
    glm::vec3 position{0.0f};
    glm::vec3 forward{0, 0, -1};  // unit
    glm::vec3 right{1, 0, 0};     // unit, perpendicular to forward
    glm::vec3 up{0, 1, 0};        // unit, perpendicular to both
    float halfWidth = 1.0f;       // tan of half the horizontal field of view
    float halfHeight = 1.0f;      // tan of half the vertical field of view
};

ViewCoverage measureView(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                         std::span<const glm::uvec3> triangles, const PinholeView& view, uint32_t columns,
                         uint32_t rows, float tMin);

// `count` unit vectors spread evenly over the sphere (a Fibonacci lattice: Gonzalez 2010, "Measurement
// of areas on a sphere using Fibonacci and latitude-longitude lattices").
std::vector<glm::vec3> sphereDirections(uint32_t count);

}  // namespace rt::scene
