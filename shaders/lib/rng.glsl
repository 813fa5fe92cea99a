// Counter-based random numbers: a value is a pure function of (pixel, sample, bounce, dimension, seed),
// never of the thread or queue slot that computes it, so reordering work (ray sorting) cannot change an
// image. PCG hash from Jarzynski and Olano, "Hash Functions for GPU Rendering", JCGT 2020.
#ifndef RT_LIB_RNG_GLSL
#define RT_LIB_RNG_GLSL

uint pcgHash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

uint hashCombine(uint a, uint b) { return pcgHash(a ^ (b + 0x9e3779b9u + (a << 6) + (a >> 2))); }

// A float in [0, 1) from 24 random bits (exactly representable, never 1.0).
float uintToUnitFloat(uint x) { return float(x >> 8) * (1.0 / 16777216.0); }

// The seed is hashed on its own first: hashCombine(seed, pixel) alone mixes a small seed so weakly that
// seeds 1 and 2 give nearly the same streams, moved to other pixels.
float randomUnit(uint pixel, uint sampleIndex, uint dimension, uint seed) {
    return uintToUnitFloat(hashCombine(hashCombine(hashCombine(pcgHash(seed), pixel), sampleIndex), dimension));
}

#endif
