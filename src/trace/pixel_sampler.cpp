#include "trace/pixel_sampler.h"

namespace senca::trace {
namespace {

uint32_t reverse_bits(uint32_t x) {
    x = __builtin_bswap32(x);  // the bytes reversed (one instruction), then the bits in each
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

// nested_uniform_scramble, inlined where the sampler's points call it (twice per 2-D point).
__attribute__((always_inline)) inline uint32_t owen_scramble(uint32_t x, uint32_t seed) {
    return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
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

uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) { return owen_scramble(x, seed); }

uint32_t sobol_0(uint32_t i) { return reverse_bits(i); }

void PixelSampler::start(uint32_t index, uint32_t pair) {
    reversed_index_ = reverse_bits(index);  // the first step of every pair's shuffle of the index
    pair_ = pair;
}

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

// sobol_1 between two bit reversals, reverse(sobol_1(reverse(t))): linear over GF(2) as well, so
// the same four byte tables. point() takes the second coordinate from the shuffled index before
// its last bit reversal, which saves two reversals a point.
constexpr Sobol1Tables make_reversed_sobol_1_tables() {
    Sobol1Tables t{};
    uint32_t v = 1u << 31;  // v_k, the direction number of bit k of sobol_1's argument
    for (int k = 0; k < 32; ++k, v ^= v >> 1) {
        uint32_t reversed = 0;  // reverse_bits(v), by a loop that can run at compile time
        for (int bit = 0; bit < 32; ++bit)
            if (v & (1u << bit)) reversed |= 1u << (31 - bit);
        const int bit = 31 - k;  // bit k of reverse(t) is bit 31 - k of t
        for (int b = 0; b < 256; ++b)
            if (b & (1 << (bit % 8))) t.byte[bit / 8][b] ^= reversed;
    }
    return t;
}
constexpr Sobol1Tables kReversedSobol1 = make_reversed_sobol_1_tables();
uint32_t reversed_sobol_1(uint32_t t) {
    return kReversedSobol1.byte[0][t & 0xffu] ^ kReversedSobol1.byte[1][(t >> 8) & 0xffu] ^
           kReversedSobol1.byte[2][(t >> 16) & 0xffu] ^ kReversedSobol1.byte[3][t >> 24];
}

PixelSampler::PixelSampler(int x, int y, uint32_t seed)
    : pixel_seed_(hash_combine(hash_combine(seed, uint32_t(x)), uint32_t(y))) {}

PixelSampler::PairSeeds PixelSampler::pair_seeds(uint32_t pair, uint32_t pixel_seed) {
    const uint32_t s = hash_combine(pixel_seed, pair);
    return {s, hash_combine(s, 0x68bc21ebu), hash_combine(s, 0x02e5be93u)};
}

Vec2 PixelSampler::point(uint32_t reversed_index, const PairSeeds& seeds) {
    // Burley's shuffle of the sample order, owen_scramble(index, seeds.order), is reverse_bits(t).
    const uint32_t t = laine_karras_permutation(reversed_index, seeds.order);
    const uint32_t i = reverse_bits(t);
    // nested_uniform_scramble(sobol_0(i), .) without its two bit reversals that cancel.
    const uint32_t a = reverse_bits(laine_karras_permutation(i, seeds.x));
    // nested_uniform_scramble(sobol_1(i), .) = reverse(LK(reverse(sobol_1(reverse(t))), .)).
    const uint32_t b = reverse_bits(laine_karras_permutation(reversed_sobol_1(t), seeds.y));
    return {to_unit_float(a), to_unit_float(b)};
}

Vec2 PixelSampler::point(uint32_t index, uint32_t pair, uint32_t pixel_seed) {
    return point(reverse_bits(index), pair_seeds(pair, pixel_seed));
}

Vec2 PixelSampler::next_2d() {
    const uint32_t pair = pair_++;
    if (pair < kept_) return point(reversed_index_, seeds_[pair]);
    const PairSeeds seeds = pair_seeds(pair, pixel_seed_);
    if (pair == kept_ && pair < kKeptPairs) seeds_[kept_++] = seeds;
    return point(reversed_index_, seeds);
}

}  // namespace senca::trace
