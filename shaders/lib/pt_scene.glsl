// The path tracer's view of the scene (set 2, shared/pt.h) and of the frame (set 3): surface points with
// their materials, textures, lights and the environment, for the shade pass and the traversal alpha hook.
// Every scene input is a texel fetch: on lavapipe a texelFetch gathers all lanes at once where a buffer-
// reference load loops over the lanes once per component (shaders/preview/preview_shade.comp measured it).
#ifndef RT_LIB_PT_SCENE_GLSL
#define RT_LIB_PT_SCENE_GLSL

#include "shared/pt.h"
#include "lib/rng.glsl"
#include "lib/sampling.glsl"

layout(set = 2, binding = 0) uniform samplerBuffer ptPositions;         // kPtBindingPositions
layout(set = 2, binding = 1) uniform usamplerBuffer ptTriangles;        // kPtBindingTriangles
layout(set = 2, binding = 2) uniform samplerBuffer ptNormals;           // kPtBindingNormals
layout(set = 2, binding = 3) uniform samplerBuffer ptTexcoords;         // kPtBindingTexcoords
layout(set = 2, binding = 4) uniform samplerBuffer ptTangents;          // kPtBindingTangents
layout(set = 2, binding = 5) uniform samplerBuffer ptColors;            // kPtBindingColors
layout(set = 2, binding = 6) uniform usamplerBuffer ptTriangleMaterials;  // kPtBindingTriangleMaterials
layout(set = 2, binding = 7) uniform samplerBuffer ptMaterials;         // kPtBindingMaterials
layout(set = 2, binding = 8) uniform usamplerBuffer ptTextureTable;     // kPtBindingTextureTable
layout(set = 2, binding = 9) uniform samplerBuffer ptTextureTexels;     // kPtBindingTextureTexels
layout(set = 2, binding = 10) uniform samplerBuffer ptLights;           // kPtBindingLights
layout(set = 2, binding = 11) uniform samplerBuffer ptTriangleLightPmfTexels; // kPtBindingTriangleLightPmf
layout(set = 2, binding = 12) uniform samplerBuffer ptEnvTexels;        // kPtBindingEnvTexels
layout(set = 2, binding = 13) uniform samplerBuffer ptEnvMarginal;      // kPtBindingEnvMarginal
layout(set = 2, binding = 14) uniform samplerBuffer ptEnvConditional;   // kPtBindingEnvConditional

layout(set = 3, binding = 0, scalar) uniform PtFrameBlock { PtFrame frame; };
// The counters as written by the previous dispatches (a uniform read is one scalar load; the appends and
// the count that generate writes go through frame.counters by address).
layout(set = 3, binding = 1, scalar) uniform PtCountersBlock { uint ptCounters[kPtCounterWords]; };
layout(set = 3, binding = 2) uniform usamplerBuffer ptQueueSlotTexels0;
layout(set = 3, binding = 3) uniform usamplerBuffer ptQueueSlotTexels1;
layout(set = 3, binding = 4) uniform usamplerBuffer ptHitTexels;
layout(set = 3, binding = 5) uniform samplerBuffer ptThroughputTexels;
layout(set = 3, binding = 6) uniform samplerBuffer ptRadianceTexels;
layout(set = 3, binding = 7) uniform usamplerBuffer ptShadowSlotTexels;
layout(set = 3, binding = 8) uniform samplerBuffer ptShadowContributionTexels;
layout(set = 3, binding = 9) uniform samplerBuffer ptAovAlbedoTexels;
layout(set = 3, binding = 10) uniform samplerBuffer ptAovNormalDepthTexels;

// The scene's features (shared/pt.h, kPtFeature*): a specialization constant, so what is off compiles away.
#ifndef RT_PT_FEATURES_ID
#define RT_PT_FEATURES_ID 2
#endif
layout(constant_id = RT_PT_FEATURES_ID) const uint kPtFeatures = 8191u;
bool ptHas(uint feature) { return (kPtFeatures & feature) != 0u; }

const float kPtPi = 3.14159265358979;
#define kPtInf uintBitsToFloat(0x7f800000u)

// ---- random numbers -------------------------------------------------------------------------------------

// Dimension d of bounce b (shared/pt.h: two for the pixel jitter, then kPtDimsPerBounce per bounce).
uint ptDimension(uint bounce, uint d) { return 2u + bounce * kPtDimsPerBounce + d; }
float ptRandom(uint pixel, uint sampleIndex, uint dimension) {
    return randomUnit(pixel, sampleIndex, dimension, frame.seed);
}

// ---- textures -------------------------------------------------------------------------------------------

int ptWrap(int i, int size, uint mode) {
    if (mode == 1u) return clamp(i, 0, size - 1);  // clamp to edge
    if (mode == 2u) {                              // mirrored repeat
        int period = 2 * size;
        int m = ((i % period) + period) % period;
        return m < size ? m : period - 1 - m;
    }
    return ((i % size) + size) % size;  // repeat
}

vec3 ptSrgbToLinear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

vec4 ptTexel(uvec4 info, int x, int y) {
    vec4 t = texelFetch(ptTextureTexels, int(info.x) + y * int(info.y) + x);
    if ((info.w & kPtTextureSrgb) != 0u) t.rgb = ptSrgbToLinear(t.rgb);
    return t;
}

// Bilinear (or nearest, as the sampler asks) with the sampler's wrap modes; sRGB texels are decoded
// before filtering, as a GPU's sRGB formats do. No mipmaps.
vec4 ptSampleTexture(uint texture, vec2 uv) {
    uvec4 info = texelFetch(ptTextureTable, int(texture));
    int w = int(info.y), h = int(info.z);
    uint wrapS = info.w & 3u, wrapT = (info.w >> 2) & 3u;
    vec2 p = uv * vec2(w, h);
    if ((info.w & kPtTextureNearest) != 0u) {
        ivec2 i = ivec2(floor(p));
        return ptTexel(info, ptWrap(i.x, w, wrapS), ptWrap(i.y, h, wrapT));
    }
    p -= 0.5;
    vec2 f = p - floor(p);
    ivec2 i0 = ivec2(floor(p));
    int x0 = ptWrap(i0.x, w, wrapS), x1 = ptWrap(i0.x + 1, w, wrapS);
    int y0 = ptWrap(i0.y, h, wrapT), y1 = ptWrap(i0.y + 1, h, wrapT);
    vec4 top = mix(ptTexel(info, x0, y0), ptTexel(info, x1, y0), f.x);
    vec4 bottom = mix(ptTexel(info, x0, y1), ptTexel(info, x1, y1), f.x);
    return mix(top, bottom, f.y);
}

// ---- materials ------------------------------------------------------------------------------------------

vec4 ptMaterialTexel(uint material, uint t) { return texelFetch(ptMaterials, int(material * kPtMaterialTexels + t)); }
uint ptMaterialFlags(uint material) { return floatBitsToUint(ptMaterialTexel(material, 4u).y); }

// The texture of slot `slot` sampled at the vertex coordinates (uv0, uv1), or `fallback` without one.
vec4 ptSampleSlot(uint material, uint slot, vec4 uv01, vec4 fallback) {
    if (!ptHas(kPtFeatureTextures)) return fallback;
    vec4 row0 = ptMaterialTexel(material, 5u + 2u * slot);
    uint texture = floatBitsToUint(row0.w);
    if (texture == kPtNoTexture) return fallback;
    vec4 row1 = ptMaterialTexel(material, 6u + 2u * slot);
    vec2 uv = floatBitsToUint(row1.w) == 1u ? uv01.zw : uv01.xy;
    vec2 st = vec2(dot(row0.xyz, vec3(uv, 1.0)), dot(row1.xyz, vec3(uv, 1.0)));
    return ptSampleTexture(texture, st);
}

// ---- surface points -------------------------------------------------------------------------------------

struct PtSurface {
    vec3 position;
    vec3 geometricNormal;  // unit, the triangle's front side (counter-clockwise winding)
    vec3 shadingNormal;    // unit, interpolated (not yet normal-mapped), on the front side
    vec4 uv01;             // TEXCOORD_0.xy, TEXCOORD_1.zw
    vec4 color;            // COLOR_0
    vec4 tangent;          // interpolated xyz (not unit), w = bitangent sign
    float area;
    uint material;
};

PtSurface ptSurface(uint triangle, vec2 barycentrics) {
    uvec3 v = texelFetch(ptTriangles, int(triangle)).xyz;
    float b1 = barycentrics.x, b2 = barycentrics.y, b0 = 1.0 - b1 - b2;
    vec3 p0 = texelFetch(ptPositions, int(v.x)).xyz;
    vec3 p1 = texelFetch(ptPositions, int(v.y)).xyz;
    vec3 p2 = texelFetch(ptPositions, int(v.z)).xyz;
    PtSurface s;
    s.position = b0 * p0 + b1 * p1 + b2 * p2;
    vec3 cross10 = cross(p1 - p0, p2 - p0);
    float len = length(cross10);
    s.area = 0.5 * len;
    s.geometricNormal = len > 0.0 ? cross10 / len : vec3(0.0, 0.0, 1.0);
    vec3 n = b0 * texelFetch(ptNormals, int(v.x)).xyz + b1 * texelFetch(ptNormals, int(v.y)).xyz +
             b2 * texelFetch(ptNormals, int(v.z)).xyz;
    float nLen = length(n);
    s.shadingNormal = nLen > 0.0 ? n / nLen : s.geometricNormal;
    s.uv01 = b0 * texelFetch(ptTexcoords, int(v.x)) + b1 * texelFetch(ptTexcoords, int(v.y)) +
             b2 * texelFetch(ptTexcoords, int(v.z));
    s.color = vec4(1.0);
    if (ptHas(kPtFeatureVertexColors))
        s.color = b0 * texelFetch(ptColors, int(v.x)) + b1 * texelFetch(ptColors, int(v.y)) +
                  b2 * texelFetch(ptColors, int(v.z));
    s.tangent = vec4(0.0);
    if (ptHas(kPtFeatureNormalMaps)) {
        vec4 t0 = texelFetch(ptTangents, int(v.x));
        s.tangent = vec4(b0 * t0.xyz + b1 * texelFetch(ptTangents, int(v.y)).xyz +
                             b2 * texelFetch(ptTangents, int(v.z)).xyz,
                         t0.w < 0.0 ? -1.0 : 1.0);
    }
    s.material = texelFetch(ptTriangleMaterials, int(triangle)).x;
    return s;
}

// Coverage of a hit for the traversal alpha hook: alpha = base colour alpha x texture alpha x vertex
// alpha; MASK compares it with the cutoff, BLEND keeps the hit with probability alpha. The BLEND coin is
// a hash of the triangle and the hit's barycentrics, a function of the ray alone, so the same ray gets
// the same answer whatever its queue position.
bool ptAlphaAccepts(uint triangle, vec2 barycentrics) {
    if (!ptHas(kPtFeatureAlpha)) return true;
    uint material = texelFetch(ptTriangleMaterials, int(triangle)).x;
    uint flags = ptMaterialFlags(material);
    if ((flags & (kPtMaterialAlphaMask | kPtMaterialAlphaBlend)) == 0u) return true;
    uvec3 v = texelFetch(ptTriangles, int(triangle)).xyz;
    float b1 = barycentrics.x, b2 = barycentrics.y, b0 = 1.0 - b1 - b2;
    vec4 uv01 = b0 * texelFetch(ptTexcoords, int(v.x)) + b1 * texelFetch(ptTexcoords, int(v.y)) +
                b2 * texelFetch(ptTexcoords, int(v.z));
    float vertexAlpha = 1.0;
    if (ptHas(kPtFeatureVertexColors))
        vertexAlpha = b0 * texelFetch(ptColors, int(v.x)).a + b1 * texelFetch(ptColors, int(v.y)).a +
                      b2 * texelFetch(ptColors, int(v.z)).a;
    vec4 factor = ptMaterialTexel(material, 0u);
    float alpha = factor.a * vertexAlpha * ptSampleSlot(material, kPtSlotBaseColor, uv01, vec4(1.0)).a;
    if ((flags & kPtMaterialAlphaMask) != 0u) return alpha >= ptMaterialTexel(material, 1u).w;
    uint coin = hashCombine(hashCombine(triangle, floatBitsToUint(b1)), floatBitsToUint(b2));
    return uintToUnitFloat(coin) < alpha;
}

// The material's emission at a surface point: emissive factor x strength x emissive texture.
vec3 ptEmission(uint material, vec4 uv01) {
    vec3 emissive = ptMaterialTexel(material, 1u).rgb;
    if (emissive == vec3(0.0)) return vec3(0.0);
    return emissive * ptSampleSlot(material, kPtSlotEmissive, uv01, vec4(1.0)).rgb;
}

// ---- environment ----------------------------------------------------------------------------------------

// engine/scene/light_tables.h: u = 0.5 looks down -Z, v = 0 straight up.
vec2 ptDirectionToEquirect(vec3 d) {
    float phi = atan(d.x, -d.z);
    float theta = acos(clamp(d.y, -1.0, 1.0));
    return vec2(phi / (2.0 * kPtPi) + 0.5, theta / kPtPi);
}

vec3 ptEquirectToDirection(vec2 uv) {
    float phi = 2.0 * kPtPi * uv.x - kPtPi, theta = kPtPi * uv.y;
    float sinTheta = sin(theta);
    return vec3(sinTheta * sin(phi), cos(theta), -sinTheta * cos(phi));
}

ivec2 ptEnvTexelOf(vec2 uv) {
    uvec2 size = frame.envMapSize.xy;
    return ivec2(min(uvec2(uv * vec2(size)), size - 1u));
}

// Radiance arriving along -d (d = the direction from the scene towards the sky).
vec3 ptEnvironmentRadiance(vec3 d) {
    if (!ptHas(kPtFeatureEnvMap)) return frame.environment.rgb;
    ivec2 t = ptEnvTexelOf(ptDirectionToEquirect(d));
    return frame.environment.rgb * texelFetch(ptEnvTexels, t.y * int(frame.envMapSize.x) + t.x).rgb;
}

// Solid-angle density with which ptSampleEnvironment returns d (the constant environment: uniform sphere).
float ptEnvironmentPdf(vec3 d) {
    if (!ptHas(kPtFeatureEnvMap)) return 1.0 / (4.0 * kPtPi);
    vec2 uv = ptDirectionToEquirect(d);
    ivec2 t = ptEnvTexelOf(uv);
    float sinTheta = sin(kPtPi * (float(t.y) + 0.5) / float(frame.envMapSize.y));
    vec3 c = frame.environment.rgb * texelFetch(ptEnvTexels, t.y * int(frame.envMapSize.x) + t.x).rgb;
    float f = (c.r + c.g + c.b) / 3.0 * sinTheta;
    float sinDir = sqrt(max(0.0, 1.0 - d.y * d.y));
    if (frame.envMapStats.x <= 0.0 || sinDir <= 0.0) return 0.0;
    return f / (frame.envMapStats.x * 2.0 * kPtPi * kPtPi * sinDir);
}

// The first index i in [0, n) with cdf[i + 1] > u over a texel buffer of n + 1 increasing entries: at most
// 32 halvings, so the loop is bounded whatever the map's size.
int ptSearchCdf(bool marginal, int offset, int n, float u) {
    int lo = 0, hi = n;  // invariant: cdf[lo] <= u < cdf[hi]
    for (int step = 0; step < 32 && hi - lo > 1; ++step) {
        int mid = (lo + hi) / 2;
        float c = marginal ? texelFetch(ptEnvMarginal, mid).x : texelFetch(ptEnvConditional, offset + mid).x;
        if (c <= u) lo = mid; else hi = mid;
    }
    return lo;
}

// A direction towards the sky and its solid-angle pdf.
vec3 ptSampleEnvironment(vec2 u, out float pdf) {
    if (!ptHas(kPtFeatureEnvMap)) {
        float z = 1.0 - 2.0 * u.x, r = sqrt(max(0.0, 1.0 - z * z)), phi = 2.0 * kPtPi * u.y;
        pdf = 1.0 / (4.0 * kPtPi);
        return vec3(r * cos(phi), z, r * sin(phi));
    }
    int w = int(frame.envMapSize.x), h = int(frame.envMapSize.y);
    int row = ptSearchCdf(true, 0, h, u.y);
    float r0 = texelFetch(ptEnvMarginal, row).x, r1 = texelFetch(ptEnvMarginal, row + 1).x;
    float v = (float(row) + clamp((u.y - r0) / max(r1 - r0, 1e-20), 0.0, 1.0)) / float(h);
    int offset = row * (w + 1);
    int column = ptSearchCdf(false, offset, w, u.x);
    float c0 = texelFetch(ptEnvConditional, offset + column).x, c1 = texelFetch(ptEnvConditional, offset + column + 1).x;
    float uu = (float(column) + clamp((u.x - c0) / max(c1 - c0, 1e-20), 0.0, 1.0)) / float(w);
    vec3 d = ptEquirectToDirection(vec2(uu, v));
    pdf = ptEnvironmentPdf(d);
    return d;
}

// ---- lights ---------------------------------------------------------------------------------------------

vec4 ptLightTexel(uint light, uint t) { return texelFetch(ptLights, int(light * kPtLightTexels + t)); }

// Walker's alias table: one uniform number picks a column and decides between it and its alias.
uint ptChooseLight(float u, out float pmf) {
    float scaled = u * float(frame.lightCount);
    uint column = min(uint(scaled), frame.lightCount - 1u);
    vec4 t0 = ptLightTexel(column, 0u);
    uint light = (scaled - float(column)) < t0.x ? column : floatBitsToUint(t0.y);
    pmf = light == column ? t0.z : ptLightTexel(light, 0u).z;
    return light;
}

float ptTriangleLightPmf(uint triangle) { return texelFetch(ptTriangleLightPmfTexels, int(triangle)).x; }

// One light sample seen from `p`: the direction towards it (unit), the distance (+inf for the
// environment and directional lights), the radiance or irradiance-like value it sends (already divided
// by the area or distance terms of its measure), and its pdf in solid angle including the choice of the
// light (delta lights: the choice probability, with isDelta).
struct PtLightSample {
    vec3 direction;
    float distance;
    vec3 value;       // Le for area and environment lights; I / d^2 or E for delta lights (x window)
    float pdf;        // solid angle for area/environment (incl. pmf); pmf for delta lights
    bool isDelta;
    bool isArea;      // an emissive triangle: the shadow ray ends just off lightPoint
    vec3 lightPoint;  // area lights: the point sampled on the emitter (for the shadow ray's end)
    vec3 lightNormal; // area lights: its geometric normal
};

PtLightSample ptSampleLight(vec3 p, vec3 u) {
    PtLightSample ls;
    ls.value = vec3(0.0);
    ls.pdf = 0.0;
    ls.isDelta = false;
    ls.isArea = false;
    ls.distance = kPtInf;
    ls.direction = vec3(0.0, 0.0, 1.0);
    ls.lightPoint = p;
    ls.lightNormal = vec3(0.0, 0.0, 1.0);
    if (frame.lightCount == 0u) return ls;
    float pmf;
    uint light = ptChooseLight(u.x, pmf);
    uint type = floatBitsToUint(ptLightTexel(light, 0u).w);
    vec4 t1 = ptLightTexel(light, 1u);
    if (ptHas(kPtFeatureEmitters) && type == kPtLightTriangle) {
        uint triangle = floatBitsToUint(t1.x);
        vec2 b = sampleUniformTriangle(u.yz);
        PtSurface s = ptSurface(triangle, b);
        vec3 toLight = s.position - p;
        float dist2 = dot(toLight, toLight);
        float dist = sqrt(dist2);
        ls.direction = toLight / max(dist, 1e-30);
        ls.distance = dist;
        ls.lightPoint = s.position;
        ls.lightNormal = s.geometricNormal;
        ls.isArea = true;
        float cosLight = dot(-ls.direction, s.geometricNormal);
        bool twoSided = (ptMaterialFlags(s.material) & kPtMaterialDoubleSided) != 0u;
        if (twoSided) cosLight = abs(cosLight);
        if (cosLight > 0.0 && dist > 0.0 && s.area > 0.0) {
            ls.value = ptEmission(s.material, s.uv01);
            ls.pdf = pmf * dist2 / (cosLight * s.area);
        }
    } else if (ptHas(kPtFeatureEnvLight) && type == kPtLightEnvironment) {
        float pdf;
        ls.direction = ptSampleEnvironment(u.yz, pdf);
        ls.value = ptEnvironmentRadiance(ls.direction);
        ls.pdf = pmf * pdf;
    } else if (ptHas(kPtFeaturePunctual) && type >= kPtLightPoint && type <= kPtLightDirectional) {
        vec4 t2 = ptLightTexel(light, 2u), t3 = ptLightTexel(light, 3u);
        ls.isDelta = true;
        ls.pdf = pmf;
        if (type == kPtLightDirectional) {
            ls.direction = -t2.xyz;
            ls.value = t3.rgb;
        } else {
            vec3 toLight = t1.xyz - p;
            float dist2 = max(dot(toLight, toLight), 1e-30);
            float dist = sqrt(dist2);
            ls.direction = toLight / dist;
            ls.distance = dist;
            ls.lightPoint = t1.xyz;
            // glTF's recommended range window, (1 - (d / range)^4) clamped, over d^2.
            float window = 1.0;
            if (t1.w > 0.0) {
                float ratio = dist / t1.w;
                window = clamp(1.0 - ratio * ratio * ratio * ratio, 0.0, 1.0);
            }
            float cone = 1.0;
            if (type == kPtLightSpot) {
                // KHR_lights_punctual: a smooth falloff, squared linear in cos between outer and inner.
                float cd = dot(t2.xyz, -ls.direction);
                float t = clamp((cd - t2.w) / max(t3.w - t2.w, 1e-4), 0.0, 1.0);
                cone = t * t;
            }
            ls.value = t3.rgb * (window * cone / dist2);
        }
    }
    return ls;
}

#endif
