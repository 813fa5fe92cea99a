#include "engine/scene/mesh_ops.h"

#include <cmath>

namespace rt::scene {
namespace {

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::vec3 faceCross(const MeshData& mesh, const glm::uvec3& t) {
    const glm::vec3& a = mesh.positions[t.x];
    return glm::cross(mesh.positions[t.y] - a, mesh.positions[t.z] - a);
}

template <typename T>
void remapArray(std::vector<T>& values, const std::vector<uint32_t>& newIndex, size_t keptCount) {
    if (values.empty()) return;
    std::vector<T> kept(keptCount);
    for (size_t i = 0; i < values.size(); ++i) {
        if (newIndex[i] != UINT32_MAX) kept[newIndex[i]] = values[i];
    }
    values.swap(kept);
}

template <typename T>
std::vector<T> expandPerCorner(const std::vector<T>& values, const std::vector<glm::uvec3>& triangles) {
    if (values.empty()) return {};
    std::vector<T> out(triangles.size() * 3);
    for (size_t i = 0; i < triangles.size(); ++i) {
        out[3 * i] = values[triangles[i].x];
        out[3 * i + 1] = values[triangles[i].y];
        out[3 * i + 2] = values[triangles[i].z];
    }
    return out;
}

// Cross products of huge coordinates can overflow; such a face still needs some unit normal.
glm::vec3 safeNormalize(const glm::vec3& v) {
    float len2 = glm::dot(v, v);
    if (!(len2 > 0.0f) || !std::isfinite(len2)) return glm::vec3(0, 0, 1);
    return v / std::sqrt(len2);
}

// Unnormalised area-weighted vertex normals; zero where no triangle has area.
std::vector<glm::vec3> accumulateFaceNormals(const MeshData& mesh) {
    std::vector<glm::vec3> sum(mesh.positions.size(), glm::vec3(0.0f));
    for (const glm::uvec3& t : mesh.triangles) {
        glm::vec3 n = faceCross(mesh, t);
        sum[t.x] += n;
        sum[t.y] += n;
        sum[t.z] += n;
    }
    return sum;
}

}  // namespace

std::vector<glm::uvec3> triangulate(int mode, const std::vector<uint32_t>& indices, uint64_t* ignored) {
    const size_t n = indices.size();
    std::vector<glm::uvec3> out;
    *ignored = 0;
    if (mode == 4) {
        out.resize(n / 3);
        for (size_t i = 0; i < out.size(); ++i)
            out[i] = {indices[3 * i], indices[3 * i + 1], indices[3 * i + 2]};
        *ignored = n % 3;
        return out;
    }
    if (n < 3) {
        *ignored = n;
        return out;
    }
    out.resize(n - 2);
    for (size_t i = 0; i + 2 < n; ++i) {
        if (mode == 5) {
            // Odd strip triangles swap their first two corners to keep one winding.
            out[i] = {indices[i], indices[i + 1 + i % 2], indices[i + 2 - i % 2]};
        } else {
            out[i] = {indices[i + 1], indices[i + 2], indices[0]};
        }
    }
    return out;
}

DropCounts dropBadTriangles(const std::vector<glm::vec3>& positions, std::vector<glm::uvec3>& triangles) {
    DropCounts counts;
    size_t kept = 0;
    for (const glm::uvec3& t : triangles) {
        const glm::vec3& a = positions[t.x];
        const glm::vec3& b = positions[t.y];
        const glm::vec3& c = positions[t.z];
        if (!finite(a) || !finite(b) || !finite(c)) {
            ++counts.nonFinite;
            continue;
        }
        glm::vec3 n = glm::cross(b - a, c - a);
        // Written as !(x > 0) so that a NaN from overflowing coordinates also counts as degenerate.
        if (t.x == t.y || t.y == t.z || t.x == t.z || !(glm::dot(n, n) > 0.0f)) {
            ++counts.degenerate;
            continue;
        }
        triangles[kept++] = t;
    }
    triangles.resize(kept);
    return counts;
}

void compactVertices(MeshData& mesh) {
    std::vector<uint32_t> newIndex(mesh.positions.size(), UINT32_MAX);
    uint32_t next = 0;
    for (glm::uvec3& t : mesh.triangles) {
        for (int c = 0; c < 3; ++c) {
            if (newIndex[t[c]] == UINT32_MAX) newIndex[t[c]] = next++;
            t[c] = newIndex[t[c]];
        }
    }
    remapArray(mesh.positions, newIndex, next);
    remapArray(mesh.normals, newIndex, next);
    remapArray(mesh.texcoords, newIndex, next);
    remapArray(mesh.tangents, newIndex, next);
    remapArray(mesh.colors, newIndex, next);
    remapArray(mesh.texcoords1, newIndex, next);
}

void makeFlatNormals(MeshData& mesh) {
    std::vector<glm::vec3> normals(mesh.triangles.size() * 3);
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
        glm::vec3 n = safeNormalize(faceCross(mesh, mesh.triangles[i]));
        normals[3 * i] = normals[3 * i + 1] = normals[3 * i + 2] = n;
    }
    mesh.positions = expandPerCorner(mesh.positions, mesh.triangles);
    mesh.texcoords = expandPerCorner(mesh.texcoords, mesh.triangles);
    mesh.tangents = expandPerCorner(mesh.tangents, mesh.triangles);
    mesh.colors = expandPerCorner(mesh.colors, mesh.triangles);
    mesh.texcoords1 = expandPerCorner(mesh.texcoords1, mesh.triangles);
    mesh.normals = std::move(normals);
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
        const uint32_t base = static_cast<uint32_t>(3 * i);
        mesh.triangles[i] = {base, base + 1, base + 2};
    }
}

uint64_t repairNormals(MeshData& mesh) {
    std::vector<size_t> bad;
    for (size_t i = 0; i < mesh.normals.size(); ++i) {
        const glm::vec3& n = mesh.normals[i];
        if (!finite(n) || !(glm::dot(n, n) > 1e-12f)) bad.push_back(i);
    }
    if (bad.empty()) return 0;
    std::vector<glm::vec3> smooth = accumulateFaceNormals(mesh);
    for (size_t i : bad) {
        mesh.normals[i] = safeNormalize(smooth[i]);
    }
    return bad.size();
}

glm::vec3 anyPerpendicular(const glm::vec3& n) {
    glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    return glm::normalize(glm::cross(axis, n));
}

void computeTangents(MeshData& mesh) {
    const size_t count = mesh.positions.size();
    std::vector<glm::vec3> sdir(count, glm::vec3(0.0f));
    std::vector<glm::vec3> tdir(count, glm::vec3(0.0f));
    if (!mesh.texcoords.empty()) {
        for (const glm::uvec3& t : mesh.triangles) {
            glm::vec3 e1 = mesh.positions[t.y] - mesh.positions[t.x];
            glm::vec3 e2 = mesh.positions[t.z] - mesh.positions[t.x];
            glm::vec2 d1 = mesh.texcoords[t.y] - mesh.texcoords[t.x];
            glm::vec2 d2 = mesh.texcoords[t.z] - mesh.texcoords[t.x];
            float det = d1.x * d2.y - d2.x * d1.y;
            if (!(std::abs(det) > 0.0f) || !std::isfinite(det)) continue;
            float r = 1.0f / det;
            glm::vec3 s = (e1 * d2.y - e2 * d1.y) * r;
            glm::vec3 u = (e2 * d1.x - e1 * d2.x) * r;
            for (int c = 0; c < 3; ++c) {
                sdir[t[c]] += s;
                tdir[t[c]] += u;
            }
        }
    }
    mesh.tangents.resize(count);
    for (size_t i = 0; i < count; ++i) {
        const glm::vec3& n = mesh.normals[i];
        glm::vec3 t = sdir[i] - n * glm::dot(n, sdir[i]);
        float len2 = glm::dot(t, t);
        if (!(len2 > 1e-20f) || !std::isfinite(len2)) {
            mesh.tangents[i] = glm::vec4(anyPerpendicular(n), 1.0f);
            continue;
        }
        float w = glm::dot(glm::cross(n, t), tdir[i]) < 0.0f ? -1.0f : 1.0f;
        mesh.tangents[i] = glm::vec4(t / std::sqrt(len2), w);
    }
}

}  // namespace rt::scene
