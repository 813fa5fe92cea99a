// Sampling helpers of the path tracer: an orthonormal basis around a normal, the cosine-weighted
// hemisphere, uniform triangles and spheres, and the power heuristic of multiple importance sampling.
// Every mapping takes uniform numbers in [0, 1) and is a pure function of them (no state), so the
// counter-based random numbers of lib/rng.glsl keep a path's image independent of its thread.
#ifndef RT_LIB_SAMPLING_GLSL
#define RT_LIB_SAMPLING_GLSL

const float kSamplingPi = 3.14159265358979323846;

// A right-handed orthonormal basis (t, b, n) around the unit vector n: Frisvad 2012's construction without
// normalization or cross products, with the sign switch of Duff et al. 2017, "Building an Orthonormal Basis,
// Revisited", JCGT 6(1), that removes its loss of precision (and its division by zero) near n.z = -1.
void orthonormalBasis(vec3 n, out vec3 t, out vec3 b) {
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float c = n.x * n.y * a;
    t = vec3(1.0 + s * n.x * n.x * a, s * c, -s * n.x);
    b = vec3(c, s + n.y * n.y * a, -n.y);
}

// A point of the unit disk with uniform density, from Shirley and Chiu 1997, "A Low Distortion Map Between
// Disk and Square" (concentric mapping): square rings go to circles, so strata stay compact. Both wedges
// are computed and one selected, which costs no more than the branch does on a SIMD CPU device.
vec2 sampleConcentricDisk(vec2 u) {
    vec2 o = 2.0 * u - 1.0;
    if (o.x == 0.0 && o.y == 0.0) return vec2(0.0);
    bool xMajor = abs(o.x) > abs(o.y);
    float r = xMajor ? o.x : o.y;
    float phi = xMajor ? (0.25 * kSamplingPi) * (o.y / o.x)
                       : 0.5 * kSamplingPi - (0.25 * kSamplingPi) * (o.x / o.y);
    return r * vec2(cos(phi), sin(phi));
}

// A direction of the z-up hemisphere with density cos(theta) / pi (Malley's method: the disk lifted).
// A point on the disk's rim (u.x or u.y exactly 0) would lift to the horizon, where the pdf is 0 and the
// sample is lost; z is kept at 1e-6 or above (a direction 1e-12 longer than unit, a negligible density change).
vec3 sampleCosineHemisphere(vec2 u) {
    vec2 d = sampleConcentricDisk(u);
    return vec3(d, sqrt(max(1e-12, 1.0 - dot(d, d))));
}

// Solid-angle density of sampleCosineHemisphere; 0 below the horizon, where it never samples.
float cosineHemispherePdf(float cosTheta) { return max(cosTheta, 0.0) * (1.0 / kSamplingPi); }

// Barycentrics (b1, b2) of a uniformly distributed point p = (1 - b1 - b2) v0 + b1 v1 + b2 v2 of a triangle.
// Heitz 2019, "A Low-Distortion Map Between Triangle and Square": each half of the square is sheared onto
// half of the triangle with a constant Jacobian, so no square root, and less distortion than the classic
// sqrt mapping.
vec2 sampleUniformTriangle(vec2 u) {
    if (u.y > u.x) {
        float b1 = 0.5 * u.x;
        return vec2(b1, u.y - b1);
    }
    float b2 = 0.5 * u.y;
    return vec2(u.x - b2, b2);
}

// A direction with density 1 / (4 pi) over the whole sphere (Archimedes: z is uniform in [-1, 1]).
vec3 sampleUniformSphere(vec2 u) {
    float z = 1.0 - 2.0 * u.x;
    float r = sqrt(max(0.0, 1.0 - z * z));
    float phi = 2.0 * kSamplingPi * u.y;
    return vec3(r * cos(phi), r * sin(phi), z);
}

// Veach's power heuristic with beta = 2: the weight of strategy f for a sample that f drew with density fPdf
// and that strategy g would have drawn with gPdf, f^2 / (f^2 + g^2). A delta distribution (a mirror, a
// point light) has density +inf: it then takes the whole weight, and a strategy that cannot draw the
// sample (pdf 0) takes none. Written as 1 / (1 + (g/f)^2), so no pdf is ever squared: f^2 overflows a float
// past 1.8e19, which the GGX density of a nearly smooth surface reaches.
float powerHeuristic(float fPdf, float gPdf) {
    if (!(fPdf > 0.0)) return 0.0;  // also a NaN pdf
    if (isinf(fPdf)) return isinf(gPdf) ? 0.5 : 1.0;
    float ratio = gPdf / fPdf;  // +inf when g is a delta: the weight is then 0
    return 1.0 / (1.0 + ratio * ratio);
}

#endif
