#include "engine/scene/enclosure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rt::scene {
namespace {

constexpr uint32_t kMaxCellsPerAxis = 128;

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Per axis, the cell counts that give cells about as wide in every direction and about `targetCells`
// of them; a flat axis (a board, a floor) gets one cell.
glm::uvec3 cellCounts(const glm::vec3& extent, uint64_t targetCells) {
    const float longest = std::max({extent.x, extent.y, extent.z});
    const glm::vec3 e = glm::max(extent, glm::vec3(longest * 1e-3f));
    const double volume = double(e.x) * e.y * e.z;
    const double cell = std::cbrt(volume / double(std::max<uint64_t>(targetCells, 1)));
    glm::uvec3 dims;
    for (int a = 0; a < 3; ++a) {
        const double n = std::ceil(double(e[a]) / cell);
        dims[a] = static_cast<uint32_t>(std::clamp(n, 1.0, double(kMaxCellsPerAxis)));
    }
    return dims;
}

}  // namespace

template <typename Visit>
uint64_t TriangleGrid::forEachCell(uint32_t group, Visit&& visit) const {
    const auto first = static_cast<size_t>(group) * groupSize_;
    const size_t end = std::min(first + groupSize_, triangles_.size());
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    for (size_t t = first; t < end; ++t) {
        const glm::uvec3& tri = triangles_[t];
        const glm::vec3 &a = positions_[tri.x], &b = positions_[tri.y], &c = positions_[tri.z];
        lo = glm::min(lo, glm::min(a, glm::min(b, c)));
        hi = glm::max(hi, glm::max(a, glm::max(b, c)));
    }
    // In cell units from the grid's corner: never negative for finite positions, so truncation is floor.
    const glm::vec3 rel0 = (lo - lo_) * cellsPerUnit_;
    const glm::vec3 rel1 = (hi - lo_) * cellsPerUnit_;
    constexpr float kFar = 1e9f;
    if (!(rel0.x >= 0.0f && rel0.y >= 0.0f && rel0.z >= 0.0f && rel1.x < kFar && rel1.y < kFar && rel1.z < kFar))
        return 0;  // NaN or infinite corners (the loader drops such triangles; a hand-made scene may not)
    const glm::uvec3 maxCell = dims_ - 1u;
    const glm::uvec3 c0 = glm::min(glm::uvec3(rel0), maxCell);
    const glm::uvec3 c1 = glm::min(glm::uvec3(rel1), maxCell);
    if (c0 == c1) {
        visit((uint64_t{c0.z} * dims_.y + c0.y) * dims_.x + c0.x);
        return 1;
    }
    // A single triangle over several cells is referenced only where its plane crosses the cell (a
    // conservative test: the cell's box reaches the plane), so a big slanted wall takes a sheet of
    // cells, not its box; a group takes its box.
    glm::vec3 normal(0.0f);
    float reach = std::numeric_limits<float>::infinity();
    glm::vec3 onPlane(0.0f);
    if (end - first == 1) {
        const glm::uvec3& tri = triangles_[first];
        onPlane = positions_[tri.x];
        normal = glm::cross(positions_[tri.y] - onPlane, positions_[tri.z] - onPlane);
        reach = glm::dot(glm::abs(normal), 0.5f * cellSize_) * 1.0001f;
    }
    uint64_t examined = 0;
    for (uint32_t z = c0.z; z <= c1.z; ++z) {
        for (uint32_t y = c0.y; y <= c1.y; ++y) {
            for (uint32_t x = c0.x; x <= c1.x; ++x) {
                ++examined;
                const glm::vec3 centre = lo_ + (glm::vec3(x, y, z) + 0.5f) * cellSize_;
                if (std::abs(glm::dot(normal, centre - onPlane)) <= reach)
                    visit((uint64_t{z} * dims_.y + y) * dims_.x + x);
            }
        }
    }
    return examined;
}

TriangleGrid::TriangleGrid(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                           std::span<const glm::uvec3> triangles, uint64_t targetCells, uint64_t maxGroups)
    : positions_(positions), normals_(normals), triangles_(triangles) {
    for (const glm::uvec3& t : triangles) {
        if (t.x >= positions.size() || t.y >= positions.size() || t.z >= positions.size())
            throw std::invalid_argument("enclosure grid: a triangle names a vertex past the positions");
    }
    maxGroups = std::max<uint64_t>(maxGroups, 1);
    groupSize_ = static_cast<uint32_t>(std::max<uint64_t>(1, (triangles.size() + maxGroups - 1) / maxGroups));
    const auto groups = static_cast<uint32_t>((triangles.size() + groupSize_ - 1) / groupSize_);
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    for (const glm::vec3& p : positions) {
        if (!finite(p)) continue;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    if (!(lo.x <= hi.x)) lo = hi = glm::vec3(0.0f);
    // A margin keeps points on the bounds (the walls of a box-shaped room) inside the last cells.
    const glm::vec3 margin = glm::vec3(1e-4f * std::max(glm::length(hi - lo), 1e-6f));
    lo_ = lo - margin;
    const glm::vec3 extent = (hi + margin) - lo_;
    // Examining cells is the cost; when huge triangles would make it large against the group count,
    // coarser cells cost less and still separate what the rays need.
    const uint64_t budget = std::max<uint64_t>(uint64_t{8} * groups, uint64_t{1} << 22);
    for (uint64_t target = targetCells;; target = std::max<uint64_t>(target / 8, 1)) {
        dims_ = cellCounts(extent, target);
        cellSize_ = extent / glm::vec3(dims_);
        cellsPerUnit_ = glm::vec3(dims_) / extent;
        const uint64_t cells = uint64_t{dims_.x} * dims_.y * dims_.z;
        cellStart_.assign(cells + 1, 0);
        uint64_t examined = 0;
        for (uint32_t g = 0; g < groups; ++g) {
            examined += forEachCell(g, [&](uint64_t cell) { ++cellStart_[cell + 1]; });
            if (examined > budget) break;
        }
        if (examined <= budget || cells == 1) break;
    }
    for (size_t i = 1; i < cellStart_.size(); ++i) cellStart_[i] += cellStart_[i - 1];  // <= budget, fits
    refs_.resize(cellStart_.back());
    std::vector<uint32_t> next(cellStart_.begin(), cellStart_.end() - 1);
    for (uint32_t g = 0; g < groups; ++g) {
        forEachCell(g, [&](uint64_t cell) { refs_[next[cell]++] = g; });
    }
}

namespace {

// Moller & Trumbore 1997, "Fast, Minimum Storage Ray/Triangle Intersection", both sides; a hit needs
// tMin < t < tMax. Facing is judged by the shading normal (the sum of the corners'), which glTF files
// get right more often than winding, falling back on the winding where the normals cancel.
bool intersectTriangle(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                       std::span<const glm::uvec3> triangles, uint32_t triangle, const glm::vec3& origin,
                       const glm::vec3& direction, float tMin, float tMax, EnclosureHit& hit) {
    const glm::uvec3& tri = triangles[triangle];
    const glm::vec3& a = positions[tri.x];
    const glm::vec3 e1 = positions[tri.y] - a;
    const glm::vec3 e2 = positions[tri.z] - a;
    const glm::vec3 p = glm::cross(direction, e2);
    const float det = glm::dot(e1, p);
    if (!(std::abs(det) > 0.0f)) return false;
    const float inv = 1.0f / det;
    const glm::vec3 s = origin - a;
    const float u = glm::dot(s, p) * inv;
    if (u < 0.0f || u > 1.0f) return false;
    const glm::vec3 q = glm::cross(s, e1);
    const float v = glm::dot(direction, q) * inv;
    if (v < 0.0f || u + v > 1.0f) return false;
    const float t = glm::dot(e2, q) * inv;
    if (!(t > tMin && t < tMax)) return false;
    glm::vec3 normal = glm::cross(e1, e2);
    if (normals.size() == positions.size()) {
        const glm::vec3 shading = normals[tri.x] + normals[tri.y] + normals[tri.z];
        if (glm::dot(shading, shading) > 0.0f) normal = shading;
    }
    hit.t = t;
    hit.triangle = triangle;
    hit.frontFacing = glm::dot(normal, direction) < 0.0f;
    return true;
}

}  // namespace

bool TriangleGrid::intersect(uint32_t triangle, const glm::vec3& origin, const glm::vec3& direction, float tMin,
                             float tMax, EnclosureHit& hit) const {
    return intersectTriangle(positions_, normals_, triangles_, triangle, origin, direction, tMin, tMax, hit);
}

bool TriangleGrid::closestHit(const glm::vec3& origin, const glm::vec3& direction, float tMin,
                              EnclosureHit& hit) const {
    if (triangles_.empty()) return false;
    // Enter the grid's box (slab test), then walk its cells in the order the ray crosses them.
    const glm::vec3 hiCorner = lo_ + cellSize_ * glm::vec3(dims_);
    float tEnter = tMin, tLeave = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) {
        if (direction[a] == 0.0f) {
            if (origin[a] < lo_[a] || origin[a] > hiCorner[a]) return false;
            continue;
        }
        float t0 = (lo_[a] - origin[a]) / direction[a];
        float t1 = (hiCorner[a] - origin[a]) / direction[a];
        if (t0 > t1) std::swap(t0, t1);
        tEnter = std::max(tEnter, t0);
        tLeave = std::min(tLeave, t1);
    }
    if (!(tEnter <= tLeave)) return false;
    const glm::vec3 start = origin + direction * tEnter;
    glm::ivec3 cell, step;
    glm::vec3 tNext, tDelta;
    for (int a = 0; a < 3; ++a) {
        const int n = static_cast<int>(dims_[a]);
        cell[a] = std::clamp(static_cast<int>(std::floor((start[a] - lo_[a]) / cellSize_[a])), 0, n - 1);
        if (direction[a] > 0.0f) {
            step[a] = 1;
            tNext[a] = (lo_[a] + float(cell[a] + 1) * cellSize_[a] - origin[a]) / direction[a];
            tDelta[a] = cellSize_[a] / direction[a];
        } else if (direction[a] < 0.0f) {
            step[a] = -1;
            tNext[a] = (lo_[a] + float(cell[a]) * cellSize_[a] - origin[a]) / direction[a];
            tDelta[a] = -cellSize_[a] / direction[a];
        } else {
            step[a] = 0;
            tNext[a] = tDelta[a] = std::numeric_limits<float>::infinity();
        }
    }
    bool found = false;
    EnclosureHit best;
    best.t = std::numeric_limits<float>::infinity();
    for (;;) {
        const uint64_t index = (uint64_t(cell.z) * dims_.y + uint64_t(cell.y)) * dims_.x + uint64_t(cell.x);
        for (uint32_t r = cellStart_[index]; r < cellStart_[index + 1]; ++r) {
            const size_t first = size_t{refs_[r]} * groupSize_;
            const size_t end = std::min(first + groupSize_, triangles_.size());
            for (size_t t = first; t < end; ++t) {
                EnclosureHit candidate;
                if (intersect(static_cast<uint32_t>(t), origin, direction, tMin, best.t, candidate)) {
                    best = candidate;
                    found = true;
                }
            }
        }
        const float cellExit = std::min({tNext.x, tNext.y, tNext.z});
        // A hit inside this cell is final: every later cell lies further along the ray.
        if (found && best.t <= cellExit) break;
        const int axis = tNext.x <= tNext.y ? (tNext.x <= tNext.z ? 0 : 2) : (tNext.y <= tNext.z ? 1 : 2);
        cell[axis] += step[axis];
        if (cell[axis] < 0 || cell[axis] >= static_cast<int>(dims_[axis])) break;
        tNext[axis] += tDelta[axis];
    }
    if (found) hit = best;
    return found;
}

Enclosure measureEnclosure(const TriangleGrid& grid, const glm::vec3& point, std::span<const glm::vec3> directions,
                           float tMin) {
    Enclosure e;
    if (directions.empty()) return e;
    uint32_t front = 0, back = 0;
    for (const glm::vec3& d : directions) {
        EnclosureHit hit;
        if (!grid.closestHit(point, d, tMin, hit)) continue;
        if (hit.frontFacing)
            ++front;
        else
            ++back;
    }
    e.front = static_cast<float>(front) / static_cast<float>(directions.size());
    e.back = static_cast<float>(back) / static_cast<float>(directions.size());
    return e;
}

ViewCoverage measureView(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                         std::span<const glm::uvec3> triangles, const PinholeView& view, uint32_t columns,
                         uint32_t rows, float tMin) {
    ViewCoverage coverage;
    coverage.rays = columns * rows;
    if (coverage.rays == 0) return coverage;
    // Pixel (i, j) looks along forward + x right + y up, x and y at its centre; an image-plane point
    // (x, y) lies at pixel coordinate ((x / halfWidth + 1) columns - 1) / 2, where centres are integers.
    const float toColumn = 0.5f * static_cast<float>(columns) / view.halfWidth;
    const float toRow = 0.5f * static_cast<float>(rows) / view.halfHeight;
    const float columnOffset = 0.5f * static_cast<float>(columns) - 0.5f;
    const float rowOffset = 0.5f * static_cast<float>(rows) - 0.5f;
    std::vector<glm::vec3> directions(coverage.rays);
    for (uint32_t j = 0; j < rows; ++j) {
        for (uint32_t i = 0; i < columns; ++i) {
            const float x = (static_cast<float>(i) - columnOffset) / toColumn;
            const float y = (static_cast<float>(j) - rowOffset) / toRow;
            directions[j * columns + i] = glm::normalize(view.forward + x * view.right + y * view.up);
        }
    }
    std::vector<EnclosureHit> nearest(coverage.rays);
    for (EnclosureHit& h : nearest) h.t = std::numeric_limits<float>::infinity();
    auto test = [&](uint32_t t, uint32_t i0, uint32_t i1, uint32_t j0, uint32_t j1) {
        for (uint32_t j = j0; j <= j1; ++j) {
            for (uint32_t i = i0; i <= i1; ++i) {
                const uint32_t ray = j * columns + i;
                EnclosureHit hit;
                if (intersectTriangle(positions, normals, triangles, t, view.position, directions[ray], tMin,
                                      nearest[ray].t, hit))
                    nearest[ray] = hit;
            }
        }
    };
    const glm::vec3 toColumnAxis = view.right * toColumn;
    const glm::vec3 toRowAxis = view.up * toRow;
    constexpr float kNearDepth = 1e-6f;
    const float lastColumn = static_cast<float>(columns - 1), lastRow = static_cast<float>(rows - 1);
    // The pixel centres inside the image of the points `corners`, or false when there are none; `all`
    // when some point lies at or behind the camera plane, where the image is unbounded.
    auto centresCovered = [&](const glm::vec3* corners, int count, uint32_t& i0, uint32_t& i1, uint32_t& j0,
                              uint32_t& j1, bool& all) {
        float minColumn = std::numeric_limits<float>::max(), maxColumn = std::numeric_limits<float>::lowest();
        float minRow = minColumn, maxRow = maxColumn;
        all = false;
        for (int k = 0; k < count; ++k) {
            const glm::vec3 rel = corners[k] - view.position;
            const float depth = glm::dot(rel, view.forward);
            if (!(depth > kNearDepth)) {  // at or behind the camera plane, or NaN
                all = true;
                return true;
            }
            const float inverseDepth = 1.0f / depth;
            const float column = glm::dot(rel, toColumnAxis) * inverseDepth + columnOffset;
            const float row = glm::dot(rel, toRowAxis) * inverseDepth + rowOffset;
            minColumn = std::min(minColumn, column);
            maxColumn = std::max(maxColumn, column);
            minRow = std::min(minRow, row);
            maxRow = std::max(maxRow, row);
        }
        if (!(maxColumn >= 0.0f && minColumn <= lastColumn && maxRow >= 0.0f && minRow <= lastRow)) return false;
        i0 = static_cast<uint32_t>(std::ceil(std::max(minColumn, 0.0f)));
        i1 = static_cast<uint32_t>(std::min(maxColumn, lastColumn));
        j0 = static_cast<uint32_t>(std::ceil(std::max(minRow, 0.0f)));
        j1 = static_cast<uint32_t>(std::min(maxRow, lastRow));
        return i0 <= i1 && j0 <= j1;
    };
    // Triangles in runs of kRun: a run whose box covers no pixel centre is skipped after one pass of
    // min and max over its corners. Consecutive triangles of a mesh lie close together, so on a dense
    // mesh nearly every run is skipped; on a 10 M triangle scene (tools/make_scene.py --dragons 10x10)
    // this pass cost 4 times a bare read of every triangle's corners, projecting every triangle 11 times.
    constexpr uint32_t kRun = 32;
    const auto triangleCount = static_cast<uint32_t>(triangles.size());
    for (uint32_t first = 0; first < triangleCount; first += kRun) {
        const uint32_t end = std::min(first + kRun, triangleCount);
        glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
        for (uint32_t t = first; t < end; ++t) {
            const glm::uvec3& tri = triangles[t];
            const glm::vec3 &a = positions[tri.x], &b = positions[tri.y], &c = positions[tri.z];
            lo = glm::min(lo, glm::min(a, glm::min(b, c)));
            hi = glm::max(hi, glm::max(a, glm::max(b, c)));
        }
        const glm::vec3 box[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z},
                                  {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}};
        uint32_t i0 = 0, i1 = 0, j0 = 0, j1 = 0;
        bool all = false;
        if (!centresCovered(box, 8, i0, i1, j0, j1, all)) continue;
        for (uint32_t t = first; t < end; ++t) {
            const glm::uvec3& tri = triangles[t];
            const glm::vec3 corners[3] = {positions[tri.x], positions[tri.y], positions[tri.z]};
            if (!centresCovered(corners, 3, i0, i1, j0, j1, all)) continue;
            if (all) {
                test(t, 0, columns - 1, 0, rows - 1);  // the exact test sorts out which rays meet it
            } else {
                test(t, i0, i1, j0, j1);
            }
        }
    }
    for (const EnclosureHit& h : nearest) {
        if (!std::isfinite(h.t)) continue;
        (h.frontFacing ? coverage.front : coverage.back) += 1;
    }
    return coverage;
}

std::vector<glm::vec3> sphereDirections(uint32_t count) {
    std::vector<glm::vec3> out;
    out.reserve(count);
    const double goldenAngle = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
    for (uint32_t i = 0; i < count; ++i) {
        const double y = 1.0 - (2.0 * i + 1.0) / count;  // equal-area bands, pole to pole
        const double r = std::sqrt(std::max(0.0, 1.0 - y * y));
        const double phi = goldenAngle * i;
        out.emplace_back(static_cast<float>(r * std::cos(phi)), static_cast<float>(y),
                         static_cast<float>(r * std::sin(phi)));
    }
    return out;
}

}  // namespace rt::scene
