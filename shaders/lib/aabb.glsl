// Box helpers for the BVH passes: the ordered-uint encoding that lets atomicMin/atomicMax on uint reduce
// floats (no float-atomic feature needed), and the empty box.
#ifndef RT_LIB_AABB_GLSL
#define RT_LIB_AABB_GLSL

// Monotonic map float -> uint: a < b (as floats, -0 < +0) <=> key(a) < key(b). Positive floats get the
// sign bit set, negative ones are bit-inverted so that larger magnitudes sort lower.
uint orderedKeyFromFloat(float f) {
    uint u = floatBitsToUint(f);
    return (u & 0x80000000u) != 0u ? ~u : (u | 0x80000000u);
}
float floatFromOrderedKey(uint k) {
    return uintBitsToFloat((k & 0x80000000u) != 0u ? (k & 0x7FFFFFFFu) : ~k);
}
uvec3 orderedKeyFromVec3(vec3 v) {
    return uvec3(orderedKeyFromFloat(v.x), orderedKeyFromFloat(v.y), orderedKeyFromFloat(v.z));
}
vec3 vec3FromOrderedKey(uvec3 k) {
    return vec3(floatFromOrderedKey(k.x), floatFromOrderedKey(k.y), floatFromOrderedKey(k.z));
}

// The empty box: min = +inf > max = -inf, so no ray hits it and any union ignores it.
vec3 aabbEmptyMin() { return vec3(uintBitsToFloat(0x7F800000u)); }
vec3 aabbEmptyMax() { return vec3(uintBitsToFloat(0xFF800000u)); }

#endif
