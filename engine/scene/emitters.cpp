#include "engine/scene/emitters.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>

namespace rt::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;

float srgbToLinear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

const std::array<float, 256>& srgbTable() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (size_t i = 0; i < t.size(); ++i) t[i] = srgbToLinear(static_cast<float>(i) / 255.0f);
        return t;
    }();
    return table;
}

const std::array<float, 256>& linearTable() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (size_t i = 0; i < t.size(); ++i) t[i] = static_cast<float>(i) / 255.0f;
        return t;
    }();
    return table;
}

int wrapTexel(int i, int size, WrapMode mode) {
    switch (mode) {
        case WrapMode::ClampToEdge:
            return std::clamp(i, 0, size - 1);
        case WrapMode::MirroredRepeat: {
            const int period = 2 * size;
            const int m = ((i % period) + period) % period;
            return m < size ? m : period - 1 - m;
        }
        default:
            return ((i % size) + size) % size;
    }
}

// An emissive texture as linear RGB texels with a box-filtered mip chain: a coarser texel is the mean of
// the texels under it, so integrating a large triangle there still counts a one-texel decal. Level 0 is
// read from the RGBA8 texels through a lookup table; a coarser level is built the first time a triangle
// needs it (most triangles of a detailed mesh cover a few texels and never do), so a 4096 x 4096
// texture costs nothing until then.
class EmissionImage {
public:
    explicit EmissionImage(const Texture& texture)
        : texture_(texture),
          table_(texture.colorSpace == ColorSpace::Srgb ? srgbTable() : linearTable()),
          wrapS_(texture.wrapS),
          wrapT_(texture.wrapT) {
        sizes_.push_back({static_cast<int>(texture.width), static_cast<int>(texture.height)});
        while (sizes_.back().x > 1 || sizes_.back().y > 1) {
            const glm::ivec2 finer = sizes_.back();
            sizes_.push_back({std::max(1, (finer.x + 1) / 2), std::max(1, (finer.y + 1) / 2)});
        }
        coarse_.resize(sizes_.size());
    }

    int levelCount() const { return static_cast<int>(sizes_.size()); }
    glm::ivec2 levelSize(int level) const { return sizes_[static_cast<size_t>(level)]; }

    // Texel (x, y) of `level`, any integers: the sampler's wrap modes bring them into the texture.
    glm::vec3 texel(int level, int x, int y) {
        if (level > 0 && coarse_[static_cast<size_t>(level)].empty()) build(level);
        const glm::ivec2 size = sizes_[static_cast<size_t>(level)];
        const bool inside = static_cast<unsigned>(x) < static_cast<unsigned>(size.x) &&
                            static_cast<unsigned>(y) < static_cast<unsigned>(size.y);
        if (inside) return stored(level, x, y);
        return stored(level, wrapTexel(x, size.x, wrapS_), wrapTexel(y, size.y, wrapT_));
    }

private:
    // (x, y) already wrapped into the level.
    glm::vec3 stored(int level, int x, int y) const {
        const size_t width = static_cast<size_t>(sizes_[static_cast<size_t>(level)].x);
        const size_t i = static_cast<size_t>(y) * width + static_cast<size_t>(x);
        if (level > 0) return coarse_[static_cast<size_t>(level)][i];
        const uint8_t* p = &texture_.rgba8[4 * i];
        return {table_[p[0]], table_[p[1]], table_[p[2]]};
    }

    // Each coarse texel averages the 2 x 2 finer texels under it; on the last row or column of an odd
    // size the one finer texel counts twice, which slightly over-weights that row in the coarse mean.
    void build(int level) {
        if (level > 1 && coarse_[static_cast<size_t>(level - 1)].empty()) build(level - 1);
        const glm::ivec2 fine = sizes_[static_cast<size_t>(level - 1)];
        const glm::ivec2 size = sizes_[static_cast<size_t>(level)];
        std::vector<glm::vec3>& out = coarse_[static_cast<size_t>(level)];
        out.resize(static_cast<size_t>(size.x) * static_cast<size_t>(size.y));
        for (int y = 0; y < size.y; ++y) {
            const int y0 = 2 * y, y1 = std::min(2 * y + 1, fine.y - 1);
            for (int x = 0; x < size.x; ++x) {
                const int x0 = 2 * x, x1 = std::min(2 * x + 1, fine.x - 1);
                out[static_cast<size_t>(y) * static_cast<size_t>(size.x) + static_cast<size_t>(x)] =
                    0.25f * (stored(level - 1, x0, y0) + stored(level - 1, x1, y0) +
                             stored(level - 1, x0, y1) + stored(level - 1, x1, y1));
            }
        }
    }

    const Texture& texture_;
    const std::array<float, 256>& table_;
    WrapMode wrapS_;
    WrapMode wrapT_;
    std::vector<glm::ivec2> sizes_;
    std::vector<std::vector<glm::vec3>> coarse_;  // per level >= 1, empty until built
};

// A convex polygon: a triangle cut by at most four axis-aligned lines, each adding at most one corner.
struct Polygon {
    std::array<glm::vec2, 8> corners;
    int count = 0;
};

// The part of `in` where keepBelow ? p[axis] <= bound : p[axis] >= bound (Sutherland and Hodgman 1974).
Polygon clipped(const Polygon& in, int axis, float bound, bool keepBelow) {
    Polygon out;
    if (in.count == 0) return out;
    const float sign = keepBelow ? 1.0f : -1.0f;
    glm::vec2 p = in.corners[static_cast<size_t>(in.count - 1)];
    float dp = sign * (p[axis] - bound);
    for (int i = 0; i < in.count; ++i) {
        const glm::vec2 q = in.corners[static_cast<size_t>(i)];
        const float dq = sign * (q[axis] - bound);
        if ((dp <= 0.0f) != (dq <= 0.0f))
            out.corners[static_cast<size_t>(out.count++)] = p + dp / (dp - dq) * (q - p);
        if (dq <= 0.0f) out.corners[static_cast<size_t>(out.count++)] = q;
        p = q;
        dp = dq;
    }
    return out;
}

float polygonArea(const Polygon& poly) {
    if (poly.count < 3) return 0.0f;
    float twice = 0.0f;
    glm::vec2 p = poly.corners[static_cast<size_t>(poly.count - 1)];
    for (int i = 0; i < poly.count; ++i) {
        const glm::vec2 q = poly.corners[static_cast<size_t>(i)];
        twice += p.x * q.y - q.x * p.y;
        p = q;
    }
    return 0.5f * std::abs(twice);
}

// Texel coordinates within 1e-4 of a texel edge are taken as on it: a corner at u = 1 that a texture
// transform's rounding moved to 1 + 1e-7 must not reach over the edge and collect a sliver of the
// texel on the far side (with repeat wrapping, the other end of the texture).
glm::vec2 snapped(glm::vec2 p) {
    const glm::vec2 nearest = glm::round(p);
    return glm::mix(p, nearest, glm::lessThan(glm::abs(p - nearest), glm::vec2(1e-4f)));
}

// The exact mean of the box-filtered texture over the UV triangle (a, b, c): each texel under the
// triangle weighs by the area of the triangle it covers. Done on the finest level where the triangle's
// bounding box spans at most kEmissionTexelsPerTriangle texels, so no triangle costs more; on the
// coarsest level (1 x 1, the texture's mean) whatever its size.
glm::vec3 meanOverTriangle(EmissionImage& image, glm::vec2 a, glm::vec2 b, glm::vec2 c) {
    const int last = image.levelCount() - 1;
    // A level's box holds at least the triangle's bounding-box area in its texels, which fall by 4 per
    // level: no level finer than this one can be within the bound.
    const glm::vec2 extent = (glm::max(a, glm::max(b, c)) - glm::min(a, glm::min(b, c))) *
                             glm::vec2(image.levelSize(0));
    const float boxTexels = extent.x * extent.y;
    const int coarsestNeeded =
        boxTexels > static_cast<float>(kEmissionTexelsPerTriangle) && std::isfinite(boxTexels)
            ? static_cast<int>(std::ceil(0.5f * std::log2(boxTexels / kEmissionTexelsPerTriangle)))
            : 0;
    for (int level = std::min(coarsestNeeded, last); level < last; ++level) {
        const glm::vec2 size(image.levelSize(level));
        const glm::vec2 pa = snapped(a * size), pb = snapped(b * size), pc = snapped(c * size);
        const glm::vec2 lo = glm::floor(glm::min(pa, glm::min(pb, pc)));
        const glm::vec2 hi = glm::ceil(glm::max(pa, glm::max(pb, pc)));
        // Beyond 2^24 texel coordinates are no longer exact in float; such a triangle spans the texture
        // many times over and its mean is the coarsest level's.
        constexpr float kExactFloat = 16777216.0f;
        if (!(glm::all(glm::lessThan(glm::abs(lo), glm::vec2(kExactFloat))) &&
              glm::all(glm::lessThan(glm::abs(hi), glm::vec2(kExactFloat))))) {
            break;
        }
        const glm::ivec2 span(glm::max(hi - lo, glm::vec2(1.0f)));
        if (span.x * span.y > static_cast<int>(kEmissionTexelsPerTriangle)) continue;
        const glm::ivec2 origin(lo);
        if (span.x == 1 && span.y == 1) return image.texel(level, origin.x, origin.y);
        // Corners relative to the box keep the clipping exact to a small fraction of a texel.
        Polygon triangle;
        triangle.corners = {pa - lo, pb - lo, pc - lo};
        triangle.count = 3;
        const float area = polygonArea(triangle);
        if (!(area > 1e-9f)) {
            // No extent in UV (the corners on one line): the texel under the centroid.
            const glm::ivec2 under =
                origin + glm::ivec2((triangle.corners[0] + triangle.corners[1] + triangle.corners[2]) / 3.0f);
            return image.texel(level, under.x, under.y);
        }
        // Where every texel under the box is the same (the black of a decal texture, mostly), so is the
        // mean: no clipping.
        std::array<glm::vec3, kEmissionTexelsPerTriangle> texels;
        bool uniform = true;
        for (int j = 0; j < span.y; ++j) {
            for (int i = 0; i < span.x; ++i) {
                const size_t k = static_cast<size_t>(j * span.x + i);
                texels[k] = image.texel(level, origin.x + i, origin.y + j);
                uniform = uniform && texels[k] == texels[0];
            }
        }
        if (uniform) return texels[0];
        // Inclusion and exclusion over the grid lines: with F(i, j) the triangle's area left of line
        // x = i and below line y = j, a cell's share is F(i + 1, j + 1) - F(i, j + 1) - F(i + 1, j) +
        // F(i, j), so an m x n box takes m n - 1 clips of a triangle by one line or two.
        std::array<float, 2 * (kEmissionTexelsPerTriangle + 1)> cumulative{};  // (m + 1) x (n + 1) <= this
        const int rowStride = span.y + 1;
        auto F = [&](int i, int j) -> float& {
            return cumulative[static_cast<size_t>(i * rowStride + j)];
        };
        auto below = [](const Polygon& polygon, int j) {
            return polygonArea(clipped(polygon, 1, static_cast<float>(j), /* keepBelow = */ true));
        };
        for (int j = 1; j <= span.y; ++j) F(span.x, j) = j == span.y ? area : below(triangle, j);
        for (int i = 1; i < span.x; ++i) {
            const Polygon left = clipped(triangle, 0, static_cast<float>(i), /* keepBelow = */ true);
            for (int j = 1; j <= span.y; ++j) F(i, j) = j == span.y ? polygonArea(left) : below(left, j);
        }
        glm::vec3 sum(0.0f);
        for (int i = 0; i < span.x; ++i) {
            for (int j = 0; j < span.y; ++j) {
                const float covered = F(i + 1, j + 1) - F(i, j + 1) - F(i + 1, j) + F(i, j);
                if (covered > 0.0f) sum += covered * texels[static_cast<size_t>(j * span.x + i)];
            }
        }
        return sum / area;
    }
    return image.texel(last, 0, 0);
}

float triangleArea(const Scene& scene, const glm::uvec3& t) {
    const glm::vec3& a = scene.positions[t.x];
    return 0.5f * glm::length(glm::cross(scene.positions[t.y] - a, scene.positions[t.z] - a));
}

// A deterministic point in the unit square for sample k (the R2 sequence, Roberts 2018), mapped to
// barycentric coordinates uniform over a triangle.
glm::vec3 barycentricSample(uint32_t k) {
    const double u = std::fmod(0.5 + 0.7548776662466927 * k, 1.0);
    const double v = std::fmod(0.5 + 0.5698402909980532 * k, 1.0);
    const double r = std::sqrt(u);
    return glm::vec3(glm::dvec3(1.0 - r, r * (1.0 - v), r * v));
}

struct SurfacePoint {
    glm::vec3 position;
    glm::vec3 normal;  // geometric, unit; the front is where the winding is counter-clockwise
    bool twoSided;
};

SurfacePoint pointOn(const Scene& scene, uint32_t triangle, uint32_t k) {
    const glm::uvec3& t = scene.triangles[triangle];
    const glm::vec3 b = barycentricSample(k);
    const glm::vec3& p0 = scene.positions[t.x];
    const glm::vec3& p1 = scene.positions[t.y];
    const glm::vec3& p2 = scene.positions[t.z];
    const glm::vec3 cross = glm::cross(p1 - p0, p2 - p0);
    const float length = glm::length(cross);
    return {b.x * p0 + b.y * p1 + b.z * p2, length > 0.0f ? cross / length : glm::vec3(0.0f),
            scene.materials[scene.triangleMaterials[triangle]].doubleSided};
}

// Systematic sampling: `count` points at the quantiles (k + 1/2) / count of a running total, visiting the
// items once in order. weightOf(i) >= 0; calls place(item, k) for each point.
template <typename Weight, typename Place>
void systematicSamples(size_t items, double total, uint32_t count, Weight weightOf, Place place) {
    if (!(total > 0.0)) return;
    double running = 0.0;
    uint32_t k = 0;
    for (size_t i = 0; i < items && k < count; ++i) {
        running += weightOf(i);
        while (k < count && (k + 0.5) / count * total <= running) place(i, k++);
    }
    while (k < count && items > 0) place(items - 1, k++);  // what rounding left for the last item
}

}  // namespace

std::vector<Emitter> findEmitters(const Scene& scene) {
    struct MaterialEmission {
        bool emits = false;
        const Texture* texture = nullptr;  // nullptr: the factor alone
        EmissionImage* image = nullptr;  // made at the first triangle that needs it
        const std::vector<glm::vec2>* texcoords = nullptr;
        glm::vec3 row0, row1;  // emissiveUv's affine map, its sine and cosine taken once
    };
    std::vector<MaterialEmission> perMaterial(scene.materials.size());
    bool anyEmits = false;
    for (size_t m = 0; m < scene.materials.size(); ++m) {
        const Material& material = scene.materials[m];
        MaterialEmission& emission = perMaterial[m];
        emission.emits = isEmissive(material);
        anyEmits = anyEmits || emission.emits;
        if (material.emissiveTexture != kNoTexture)
            emission.texture = &scene.textures[static_cast<size_t>(material.emissiveTexture)];
        const bool set1 = material.emissiveUv.texCoord == 1 && !scene.texcoords1.empty();
        emission.texcoords = set1 ? &scene.texcoords1 : &scene.texcoords;
        emission.row0 = material.emissiveUv.row0();
        emission.row1 = material.emissiveUv.row1();
    }
    std::vector<Emitter> emitters;
    if (!anyEmits) return emitters;
    std::map<const Texture*, std::unique_ptr<EmissionImage>> images;  // one per texture, shared by materials
    for (size_t t = 0; t < scene.triangles.size(); ++t) {
        const uint32_t m = scene.triangleMaterials[t];
        MaterialEmission& emission = perMaterial[m];
        if (!emission.emits) continue;
        const Material& material = scene.materials[m];
        const glm::uvec3& tri = scene.triangles[t];
        glm::vec3 mean(1.0f);
        if (emission.texture != nullptr) {
            if (emission.image == nullptr) {
                std::unique_ptr<EmissionImage>& image = images[emission.texture];
                if (!image) image = std::make_unique<EmissionImage>(*emission.texture);
                emission.image = image.get();
            }
            const std::vector<glm::vec2>& uv = *emission.texcoords;
            auto transformed = [&](uint32_t v) {
                const glm::vec3 p(uv[v], 1.0f);
                return glm::vec2(glm::dot(emission.row0, p), glm::dot(emission.row1, p));
            };
            mean = meanOverTriangle(*emission.image, transformed(tri.x), transformed(tri.y),
                                    transformed(tri.z));
        }
        const glm::vec3 radiance = material.emissive * mean;
        const double power = static_cast<double>(triangleArea(scene, tri)) * kPi *
                             (static_cast<double>(radiance.r) + radiance.g + radiance.b) / 3.0;
        if (power > 0.0 && std::isfinite(power))
            emitters.push_back({static_cast<uint32_t>(t), static_cast<float>(power)});
    }
    return emitters;
}

EmitterLighting estimateEmitterLighting(const Scene& scene) {
    EmitterLighting lighting;
    if (scene.emitters.empty()) return lighting;
    for (const Emitter& e : scene.emitters) lighting.powerW += e.power;

    // Emitter points as arrays of floats: the receiver loop below is the hot one (K_r x K_e pairs).
    struct EmitterPoints {
        std::vector<glm::vec3> position, normal;
        std::vector<float> twoSided;     // 1 or 0
        std::vector<float> patchOverPi;  // area over which the triangle's mean radiance emits the flux, / pi
    } sources;
    const double fluxPerPoint = lighting.powerW / kEmitterSamples;
    systematicSamples(
        scene.emitters.size(), lighting.powerW, kEmitterSamples,
        [&](size_t i) { return static_cast<double>(scene.emitters[i].power); },
        [&](size_t i, uint32_t k) {
            const Emitter& e = scene.emitters[i];
            const SurfacePoint p = pointOn(scene, e.triangle, k);
            // flux = pi x radiance x patch area, with radiance = power / (pi x triangle area).
            const double area = triangleArea(scene, scene.triangles[e.triangle]);
            sources.position.push_back(p.position);
            sources.normal.push_back(p.normal);
            sources.twoSided.push_back(p.twoSided ? 1.0f : 0.0f);
            sources.patchOverPi.push_back(static_cast<float>(fluxPerPoint * area / e.power / kPi));
        });

    double totalArea = 0.0;
    for (const glm::uvec3& t : scene.triangles) totalArea += triangleArea(scene, t);
    double irradianceSum = 0.0;
    uint32_t receivers = 0;
    const size_t sourceCount = sources.position.size();
    systematicSamples(
        scene.triangles.size(), totalArea, kReceiverSamples,
        [&](size_t i) { return static_cast<double>(triangleArea(scene, scene.triangles[i])); },
        [&](size_t i, uint32_t k) {
            const SurfacePoint receiver = pointOn(scene, static_cast<uint32_t>(i), k + kEmitterSamples);
            // Per pair, with d = receiver - emitter: cos_e cos_r / d^2 = (n_e . d)(-n_r . d) / |d|^4, so
            // no square root; the sum below is the irradiance x pi / flux per point.
            float sum = 0.0f;
            for (size_t j = 0; j < sourceCount; ++j) {
                const glm::vec3 d = receiver.position - sources.position[j];
                const float distance2 = glm::dot(d, d);
                float emitted = glm::dot(sources.normal[j], d);
                float received = -glm::dot(receiver.normal, d);
                if (sources.twoSided[j] != 0.0f) emitted = std::abs(emitted);
                if (receiver.twoSided) received = std::abs(received);
                if (!(emitted > 0.0f && received > 0.0f && distance2 > 0.0f)) continue;
                sum += emitted * received / (distance2 * (distance2 + sources.patchOverPi[j]));
            }
            irradianceSum += static_cast<double>(sum) * fluxPerPoint / kPi;
            ++receivers;
        });
    lighting.receiverSamples = receivers;
    lighting.emitterSamples = static_cast<uint32_t>(sourceCount);
    lighting.meanIrradiance = receivers > 0 ? irradianceSum / receivers : 0.0;
    lighting.ratioToEnvironment = lighting.meanIrradiance / kPi;
    return lighting;
}

}  // namespace rt::scene
