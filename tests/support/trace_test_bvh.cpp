#include "trace_test_bvh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>

namespace rt::test {
namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

float bitsAsFloat(uint32_t u) {
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

struct Box {
    glm::vec3 lo{kInf}, hi{-kInf};
    void grow(const glm::vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void grow(const Box& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
};

// A child reference as bvh_node.h stores it: (index, count) plus its box.
struct Child {
    Box box;
    uint32_t index = gpu::kBvhInvalidIndex;
    uint32_t count = 0;
};

void setChild(gpu::BvhNode& node, bool left, const Child& c) {
    glm::vec4 mn(c.box.lo, bitsAsFloat(c.index)), mx(c.box.hi, bitsAsFloat(c.count));
    (left ? node.leftMin : node.rightMin) = mn;
    (left ? node.leftMax : node.rightMax) = mx;
}

struct MedianBuilder {
    const TestMesh& mesh;
    uint32_t maxLeaf;
    TestBvh& out;
    std::vector<Box> boxes;
    std::vector<glm::vec3> centroids;

    Box boxOf(uint32_t begin, uint32_t end) const {
        Box b;
        for (uint32_t i = begin; i < end; ++i) b.grow(boxes[out.primIndices[i]]);
        return b;
    }
    // Builds [begin, end) into the child reference the parent stores; `nodeSlot` is the inner node to
    // fill when the range is split (allocated by the caller, so the root is node 0).
    Child build(uint32_t begin, uint32_t end, uint32_t depth) {
        Child c;
        c.box = boxOf(begin, end);
        if (end - begin <= maxLeaf) {
            c.index = begin;
            c.count = end - begin;
            return c;
        }
        uint32_t node = static_cast<uint32_t>(out.nodes.size());
        out.nodes.emplace_back();
        out.depth = std::max(out.depth, depth);
        Box cb;
        for (uint32_t i = begin; i < end; ++i) cb.grow(centroids[out.primIndices[i]]);
        glm::vec3 ext = cb.hi - cb.lo;
        int axis = ext.x >= ext.y ? (ext.x >= ext.z ? 0 : 2) : (ext.y >= ext.z ? 1 : 2);
        uint32_t mid = begin + (end - begin) / 2;
        std::nth_element(out.primIndices.begin() + begin, out.primIndices.begin() + mid,
                         out.primIndices.begin() + end,
                         [&](uint32_t a, uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
        Child l = build(begin, mid, depth + 1);
        Child r = build(mid, end, depth + 1);
        setChild(out.nodes[node], true, l);
        setChild(out.nodes[node], false, r);
        c.index = node;
        c.count = 0;
        return c;
    }
};
}  // namespace

TestBvh buildMedianBvh(const TestMesh& mesh, uint32_t maxLeafSize) {
    TestBvh out;
    uint32_t n = static_cast<uint32_t>(mesh.triangles.size());
    if (n == 0) return out;
    MedianBuilder b{mesh, std::max(maxLeafSize, 1u), out, {}, {}};
    for (const glm::uvec3& t : mesh.triangles) {
        Box box;
        box.grow(mesh.positions[t.x]);
        box.grow(mesh.positions[t.y]);
        box.grow(mesh.positions[t.z]);
        b.boxes.push_back(box);
        b.centroids.push_back((box.lo + box.hi) * 0.5f);
    }
    out.primIndices.resize(n);
    std::iota(out.primIndices.begin(), out.primIndices.end(), 0u);
    // The root is always an inner node: a range that fits one leaf becomes the root's left child.
    out.nodes.emplace_back();
    out.depth = 1;
    uint32_t mid = n <= b.maxLeaf ? n : n / 2;
    if (n > b.maxLeaf) {
        Box cb;
        for (const glm::vec3& c : b.centroids) cb.grow(c);
        glm::vec3 ext = cb.hi - cb.lo;
        int axis = ext.x >= ext.y ? (ext.x >= ext.z ? 0 : 2) : (ext.y >= ext.z ? 1 : 2);
        std::nth_element(out.primIndices.begin(), out.primIndices.begin() + mid, out.primIndices.end(),
                         [&](uint32_t x, uint32_t y) { return b.centroids[x][axis] < b.centroids[y][axis]; });
    }
    Child l = b.build(0, mid, 2);
    Child r = mid < n ? b.build(mid, n, 2) : Child{};
    setChild(out.nodes[0], true, l);
    setChild(out.nodes[0], false, r);
    return out;
}

void makeDeepStack(uint32_t layers, TestMesh& mesh, TestBvh& bvh) {
    mesh = {};
    bvh = {};
    for (uint32_t k = 0; k < layers; ++k) {
        float z = static_cast<float>(k + 1);
        uint32_t base = static_cast<uint32_t>(mesh.positions.size());
        mesh.positions.insert(mesh.positions.end(), {{-1, -1, z}, {1, -1, z}, {1, 1, z}, {-1, 1, z}});
        mesh.triangles.push_back({base, base + 1, base + 2});
        mesh.triangles.push_back({base, base + 2, base + 3});
    }
    bvh.primIndices.resize(mesh.triangles.size());
    std::iota(bvh.primIndices.begin(), bvh.primIndices.end(), 0u);
    auto quadBox = [](uint32_t first, uint32_t last) {  // quads first..last inclusive
        Box b;
        b.lo = {-1, -1, static_cast<float>(first + 1)};
        b.hi = {1, 1, static_cast<float>(last + 1)};
        return b;
    };
    // Node 2k: quad k's subtree is node 2k + 1 (two one-triangle leaves); the rest is node 2k + 2. The
    // last quad's two triangles are the last spine node's leaves.
    for (uint32_t k = 0; k + 1 < layers; ++k) {
        gpu::BvhNode spine{}, quad{};
        setChild(quad, true, {quadBox(k, k), 2 * k, 1});
        setChild(quad, false, {quadBox(k, k), 2 * k + 1, 1});
        setChild(spine, true, {quadBox(k, k), 2 * k + 1, 0});
        bool lastSpine = k + 2 == layers;
        uint32_t restIndex = lastSpine ? 2 * (k + 1) : 2 * k + 2;
        setChild(spine, false, {quadBox(k + 1, layers - 1), restIndex, lastSpine ? 2u : 0u});
        bvh.nodes.push_back(spine);
        bvh.nodes.push_back(quad);
    }
    bvh.depth = layers;
}

TestMesh makeSphere(glm::vec3 center, float radius, uint32_t rings, uint32_t segments) {
    TestMesh m;
    const float pi = 3.14159265358979f;
    m.positions.push_back(center + glm::vec3(0, radius, 0));
    for (uint32_t r = 1; r < rings; ++r) {
        float theta = pi * static_cast<float>(r) / static_cast<float>(rings);
        for (uint32_t s = 0; s < segments; ++s) {
            float phi = 2.0f * pi * static_cast<float>(s) / static_cast<float>(segments);
            m.positions.push_back(center + radius * glm::vec3(std::sin(theta) * std::cos(phi),
                                                              std::cos(theta),
                                                              std::sin(theta) * std::sin(phi)));
        }
    }
    uint32_t south = static_cast<uint32_t>(m.positions.size());
    m.positions.push_back(center - glm::vec3(0, radius, 0));
    auto ringVertex = [&](uint32_t r, uint32_t s) { return 1 + (r - 1) * segments + s % segments; };
    for (uint32_t s = 0; s < segments; ++s)
        m.triangles.push_back({0, ringVertex(1, s + 1), ringVertex(1, s)});
    for (uint32_t r = 1; r + 1 < rings; ++r)
        for (uint32_t s = 0; s < segments; ++s) {
            uint32_t a = ringVertex(r, s), b = ringVertex(r, s + 1), c = ringVertex(r + 1, s),
                     d = ringVertex(r + 1, s + 1);
            m.triangles.push_back({a, b, d});
            m.triangles.push_back({a, d, c});
        }
    for (uint32_t s = 0; s < segments; ++s)
        m.triangles.push_back({south, ringVertex(rings - 1, s), ringVertex(rings - 1, s + 1)});
    return m;
}

TestMesh makeRandomTriangles(uint32_t count, float size, uint32_t seed) {
    TestMesh m;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), edge(-size, size);
    for (uint32_t i = 0; i < count; ++i) {
        glm::vec3 p(unit(rng), unit(rng), unit(rng));
        uint32_t base = static_cast<uint32_t>(m.positions.size());
        m.positions.push_back(p);
        m.positions.push_back(p + glm::vec3(edge(rng), edge(rng), edge(rng)));
        m.positions.push_back(p + glm::vec3(edge(rng), edge(rng), edge(rng)));
        m.triangles.push_back({base, base + 1, base + 2});
    }
    return m;
}

void appendMesh(TestMesh& mesh, const TestMesh& other) {
    uint32_t base = static_cast<uint32_t>(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), other.positions.begin(), other.positions.end());
    for (const glm::uvec3& t : other.triangles) mesh.triangles.push_back(t + glm::uvec3(base));
}

std::vector<gpu::Ray> makeRandomRays(uint32_t count, glm::vec3 lo, glm::vec3 hi, uint32_t seed) {
    std::vector<gpu::Ray> rays;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (uint32_t i = 0; i < count; ++i) {
        glm::vec3 o = lo + glm::vec3(unit(rng), unit(rng), unit(rng)) * (hi - lo);
        float z = 2.0f * unit(rng) - 1.0f, phi = 6.2831853f * unit(rng),
              r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        rays.push_back({glm::vec4(o, 0.0f), glm::vec4(r * std::cos(phi), r * std::sin(phi), z, kInf)});
    }
    return rays;
}

std::vector<std::string> sharedScenePaths() {
    std::vector<std::string> paths;
    std::filesystem::path dir(RT_SHARED_SCENES_DIR);
    if (!std::filesystem::is_directory(dir)) return paths;
    for (const auto& sub : std::filesystem::directory_iterator(dir)) {
        if (!sub.is_directory()) continue;
        for (const auto& f : std::filesystem::directory_iterator(sub.path())) {
            std::string ext = f.path().extension().string();
            if (ext == ".gltf" || ext == ".glb") paths.push_back(f.path().string());
        }
    }
    std::sort(paths.begin(), paths.end());
    return paths;
}

}  // namespace rt::test
