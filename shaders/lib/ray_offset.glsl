// Self-intersection avoidance for secondary rays: Wächter and Binder, "A Fast and Robust Method for
// Avoiding Self-Intersection", Ray Tracing Gems (2019), chapter 6. The origin moves along the geometric
// normal by a fixed number of float ULPs (integer arithmetic on the bit pattern), which scales the offset
// with the position's magnitude; near the world origin, where ULPs become tiny, a small absolute offset
// is used instead. engine/trace/cpu_trace.cpp has the same function for the host-side ray sets.
#ifndef RT_LIB_RAY_OFFSET_GLSL
#define RT_LIB_RAY_OFFSET_GLSL

// p: a point on the surface; n: the geometric normal on the side the new ray leaves (unit length).
vec3 offsetRayOrigin(vec3 p, vec3 n) {
    const float kOrigin = 1.0 / 32.0;
    const float kFloatScale = 1.0 / 65536.0;
    const float kIntScale = 256.0;
    ivec3 ofi = ivec3(kIntScale * n);
    vec3 pi = intBitsToFloat(floatBitsToInt(p) + mix(ofi, -ofi, lessThan(p, vec3(0.0))));
    precise vec3 nearOrigin = p + kFloatScale * n;  // precise: no fma, so the host copy matches exactly
    return mix(pi, nearOrigin, lessThan(abs(p), vec3(kOrigin)));
}

#endif
