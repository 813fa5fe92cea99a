// Ray/box and ray/triangle tests for the traversal kernels (lib/traverse.glsl). engine/trace/cpu_trace.cpp
// repeats the triangle test operation for operation, so the CPU references agree with the GPU bit for bit
// on lavapipe (tests/gpu/test_trace*.cpp compare them).
#ifndef RT_LIB_INTERSECT_GLSL
#define RT_LIB_INTERSECT_GLSL

// What traversal precomputes once per ray.
struct TraceRay {
    vec3 origin;
    float tMin;
    vec3 invDir;     // 1 / direction; +-kTraceParallelInv on axes the ray runs parallel to (see below)
    vec3 slabBias;   // kTraceParallelBias on those axes, 0 elsewhere
    bvec3 negDir;    // direction < 0 per axis (the sign of invDir): picks each slab's near plane
    uvec3 axes;      // watertight test: kx, ky, kz, with kz the dominant axis of the direction
    vec3 shear;      // Sx = d[kx] / d[kz], Sy = d[ky] / d[kz], Sz = 1 / d[kz]
};

// Axes the ray is parallel to (|d| < kTraceParallelLimit, zero components included). 1 / 0 = inf makes
// (plane - origin) * inf a NaN for a ray on the plane, and a large finite 1 / d still gives an exit
// distance of exactly 0 for a ray on the far plane, which misses a box the ray runs along (an axis-aligned
// ray on the boundary of a grid of axis-aligned triangles). So on those axes the slab distances are
// fma(plane - origin, +-1e37, -+1e30): +-huge for an origin inside the slab or on its planes, -+huge
// outside. That widens the slab by 1e30 / 1e37 = 1e-7 units, a conservative error. 1e37 keeps
// 1 / 1e37 a normal float (lavapipe flushes denormals). Components below 1e-20 but not zero are treated
// as parallel too: their true slab distances exceed 1e18 for any plane offset > 1e-2, beyond any tMax.
const float kTraceParallelLimit = 1e-20;
const float kTraceParallelInv = 1e37;
const float kTraceParallelBias = 1e30;
// Ize 2013 ("Robust BVH Ray Traversal", JCGT 2(2)): scaling each box's exit distance by 1 + 2 gamma(3)
// makes the slab test conservative under float rounding (gamma(n) = n u / (1 - n u), u = 2^-24), so a box
// is never missed by a ray that hits a triangle inside it. Without it, grazing rays lose triangles.
const float kTraceFarScale = 1.0000004;

TraceRay makeTraceRay(vec3 origin, vec3 dir, float tMin) {
    TraceRay r;
    r.origin = origin;
    r.tMin = tMin;
    bvec3 parallel = lessThan(abs(dir), vec3(kTraceParallelLimit));
    // The sign bit decides the side, so -0.0 counts as negative, like 1 / -0.0 = -inf.
    bvec3 neg = notEqual(floatBitsToUint(dir) & 0x80000000u, uvec3(0u));
    r.invDir = mix(1.0 / dir, mix(vec3(kTraceParallelInv), vec3(-kTraceParallelInv), neg), parallel);
    r.slabBias = mix(vec3(0.0), vec3(kTraceParallelBias), parallel);
    r.negDir = neg;
    vec3 a = abs(dir);
    uint kz = a.x >= a.y ? (a.x >= a.z ? 0u : 2u) : (a.y >= a.z ? 1u : 2u);
    uint kx = kz == 2u ? 0u : kz + 1u;
    uint ky = kx == 2u ? 0u : kx + 1u;
    // Swapping kx and ky for a negative dominant component keeps the triangle winding, so the edge
    // functions keep their signs (Woop et al., listing 1).
    if (dir[kz] < 0.0) {
        uint swap = kx;
        kx = ky;
        ky = swap;
    }
    r.axes = uvec3(kx, ky, kz);
    float invDz = 1.0 / dir[kz];
    r.shear = vec3(dir[kx] * invDz, dir[ky] * invDz, invDz);
    return r;
}

// intersectBox's result for a missed box.
const float kTraceMissed = 1.0 / 0.0;

// Slab test against one box; returns the entry distance, or kTraceMissed (+inf) when the box is missed
// within (tMin, tMax). An empty box (min = +inf, max = -inf) is always missed: its near plane is at +inf.
float intersectBox(TraceRay r, vec3 boxMin, vec3 boxMax, float tMax) {
    vec3 nearPlane = mix(boxMin, boxMax, r.negDir);
    vec3 farPlane = mix(boxMax, boxMin, r.negDir);
    vec3 tNear3 = fma(nearPlane - r.origin, r.invDir, -r.slabBias);
    vec3 tFar3 = fma(farPlane - r.origin, r.invDir, r.slabBias);
    float tNear = max(max(tNear3.x, tNear3.y), max(tNear3.z, r.tMin));
    float tFar = min(min(tFar3.x, tFar3.y), tFar3.z) * kTraceFarScale;
    return tNear <= min(tFar, tMax) ? tNear : kTraceMissed;
}

// Watertight ray/triangle test: Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection", JCGT 2(1),
// 2013. The vertices are sheared into a space where the ray runs along +z from the origin; the 2D edge
// functions U, V, W of an edge shared by two triangles are computed from the same products in both, so
// they are exact negatives and a ray through the edge hits at least one of them. `precise` forbids the
// compiler from fusing a*b - c*d into an fma in one triangle and not the other, which would break that.
// (The paper's double-precision fallback for U, V or W == 0 only decides ties between the two triangles;
// both report a hit then, so it is left out.) Candidates are tMin < t <= tMax, so that the caller can
// break a tie at its current tMax (traceAcceptsHit); t = T / det, barycentrics (b1, b2) = (V, W) / det
// weight v1 and v2.
bool intersectTriangle(TraceRay r, vec3 v0, vec3 v1, vec3 v2, float tMax, out float t, out vec2 barycentrics) {
    uint kx = r.axes.x, ky = r.axes.y, kz = r.axes.z;
    precise vec3 a = v0 - r.origin;
    precise vec3 b = v1 - r.origin;
    precise vec3 c = v2 - r.origin;
    precise float ax = a[kx] - r.shear.x * a[kz];
    precise float ay = a[ky] - r.shear.y * a[kz];
    precise float bx = b[kx] - r.shear.x * b[kz];
    precise float by = b[ky] - r.shear.y * b[kz];
    precise float cx = c[kx] - r.shear.x * c[kz];
    precise float cy = c[ky] - r.shear.y * c[kz];
    precise float u = cx * by - cy * bx;
    precise float v = ax * cy - ay * cx;
    precise float w = bx * ay - by * ax;
    t = 0.0;
    barycentrics = vec2(0.0);
    if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return false;
    precise float det = u + v + w;
    if (det == 0.0) return false;
    precise float az = r.shear.z * a[kz];
    precise float bz = r.shear.z * b[kz];
    precise float cz = r.shear.z * c[kz];
    precise float T = u * az + v * bz + w * cz;
    precise float invDet = 1.0 / det;
    t = T * invDet;
    barycentrics = vec2(v * invDet, w * invDet);
    return t > r.tMin && t <= tMax;
}

#endif
