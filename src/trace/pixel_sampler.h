// The path tracer's random numbers: Owen-scrambled Sobol' points, after Burley, "Practical
// Hash-based Owen Scrambling", JCGT 9(4), 2020.
//
// Each pair of dimensions (pixel position, a light sample, a BSDF sample, ...) is the first two
// Sobol' dimensions (van der Corput and its (0,2)-sequence partner), with the sample index
// shuffled by a nested uniform (Owen) scramble and each coordinate Owen-scrambled, all seeded
// by a hash of the pixel, the user's seed and the pair: so the pairs are decorrelated
// ("padded"), every power-of-two prefix of a pixel's samples is a scrambled (0, m, 2)-net, and
// a pixel's numbers depend only on the pixel, not on the thread or the order of tiles.
#pragma once

#include <cstdint>

#include "core/math.h"

namespace senca::trace {

// The 32-bit hash used for seeds (a murmur3-style finaliser of a combined value).
uint32_t hash_combine(uint32_t seed, uint32_t value);
// Burley's Laine-Karras style hash permutation, nested uniform scramble of the bit-reversed value.
uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed);
// The first two Sobol' dimensions of index i, as 32-bit fixed point.
uint32_t sobol_0(uint32_t i);
uint32_t sobol_1(uint32_t i);
// A 32-bit fixed-point value as a float in [0, 1).
inline float to_unit_float(uint32_t x) { return float(x >> 8) * (1.0f / 16777216.0f); }

class PixelSampler {
public:
    // The sampler of pixel (x, y) for the render seed `seed`.
    PixelSampler(int x, int y, uint32_t seed);
    // Starts sample `index` of this pixel at pair of dimensions `pair` (0: the first).
    void start(uint32_t index, uint32_t pair = 0);
    // The next 2-D point (a fresh pair of dimensions): point(index, pair, pixel seed).
    Vec2 next_2d();
    // The next 1-D number (the first coordinate of a fresh pair).
    float next_1d() { return next_2d().x; }

    // Point `index` of pair `pair` for pixel seed `pixel_seed`, without state.
    static Vec2 point(uint32_t index, uint32_t pair, uint32_t pixel_seed);

private:
    // A pair's three scrambling seeds (the sample order's, x's and y's): they depend on the pixel
    // and the pair only, so a pixel's sampler makes them once for all the samples it draws.
    struct PairSeeds {
        uint32_t order, x, y;
    };
    static PairSeeds pair_seeds(uint32_t pair, uint32_t pixel_seed);
    static Vec2 point(uint32_t reversed_index, const PairSeeds& seeds);
    // Pairs from here on (paths of more than about 12 bounces) make their seeds every time.
    static constexpr uint32_t kKeptPairs = 64;

    uint32_t pixel_seed_;
    uint32_t reversed_index_ = 0;  // the sample's index, bit-reversed
    uint32_t pair_ = 0;
    uint32_t kept_ = 0;  // pairs [0, kept_) have their seeds in seeds_
    PairSeeds seeds_[kKeptPairs];
};

}  // namespace senca::trace
