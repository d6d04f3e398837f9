#include "trace/pixel_sampler.h"

namespace senca::trace {
namespace {

uint32_t reverse_bits(uint32_t x) {
    x = (x << 16) | (x >> 16);
    x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
    x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
    x = ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
    return x;
}

// Burley 2020, listing 3: a hash whose bit j depends only on bits 0..j of x, i.e. a random
// permutation of the binary tree of x's low bits (Laine and Karras 2011).
uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

uint32_t mix(uint32_t h) {
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return h;
}

}  // namespace

uint32_t hash_combine(uint32_t seed, uint32_t value) {
    return mix(seed ^ (value + 0x9e3779b9u + (seed << 6) + (seed >> 2)));
}

uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
    return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
}

uint32_t sobol_0(uint32_t i) { return reverse_bits(i); }

// The second Sobol' dimension (primitive polynomial x + 1, all m_k = 1): direction numbers
// v_0 = 2^31, v_k = v_{k-1} ^ (v_{k-1} >> 1), the Pascal matrix mod 2.
// The value is linear over GF(2) in the bits of i, so it is the XOR of one precomputed entry per
// byte of i: four loads instead of a branch per bit (the sampler's hot spot in a profile).
struct Sobol1Tables {
    uint32_t byte[4][256];
};
constexpr Sobol1Tables make_sobol_1_tables() {
    Sobol1Tables t{};
    uint32_t v = 1u << 31;
    for (int bit = 0; bit < 32; ++bit, v ^= v >> 1)
        for (int b = 0; b < 256; ++b)
            if (b & (1 << (bit % 8))) t.byte[bit / 8][b] ^= v;
    return t;
}
constexpr Sobol1Tables kSobol1 = make_sobol_1_tables();
uint32_t sobol_1(uint32_t i) {
    return kSobol1.byte[0][i & 0xffu] ^ kSobol1.byte[1][(i >> 8) & 0xffu] ^ kSobol1.byte[2][(i >> 16) & 0xffu] ^
           kSobol1.byte[3][i >> 24];
}

PixelSampler::PixelSampler(int x, int y, uint32_t seed)
    : pixel_seed_(hash_combine(hash_combine(seed, uint32_t(x)), uint32_t(y))) {}

Vec2 PixelSampler::point(uint32_t index, uint32_t pair, uint32_t pixel_seed) {
    const uint32_t s = hash_combine(pixel_seed, pair);
    const uint32_t i = nested_uniform_scramble(index, s);  // Burley's shuffle of the sample order
    // nested_uniform_scramble(sobol_0(i), .) without its two bit reversals that cancel.
    const uint32_t a = reverse_bits(laine_karras_permutation(i, hash_combine(s, 0x68bc21ebu)));
    const uint32_t b = nested_uniform_scramble(sobol_1(i), hash_combine(s, 0x02e5be93u));
    return {to_unit_float(a), to_unit_float(b)};
}

Vec2 PixelSampler::next_2d() { return point(index_, pair_++, pixel_seed_); }

}  // namespace senca::trace
