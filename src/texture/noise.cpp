#include "texture/noise.h"

#include <array>
#include <cmath>

namespace senca {

namespace {

// The permutation of "Improving Noise" (Perlin 2002), repeated so p[i + 256] needs no wrap.
constexpr std::array<uint8_t, 256> kPermutation = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103, 30,  69,  142,
    8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203,
    117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175, 74,  165,
    71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,
    55,  46,  245, 40,  244, 102, 143, 54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,
    18,  169, 200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250,
    124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,  182, 189,
    28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,  228, 251, 34,
    242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,
    181, 199, 106, 157, 184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114,
    67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};

// The 12 cube-edge gradients, padded to 16 so `hash & 15` picks one (Perlin 2002, section 3).
constexpr float kGradients[16][3] = {{1, 1, 0},  {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1},
                                     {1, 0, -1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, 1},  {0, 1, -1}, {0, -1, -1},
                                     {1, 1, 0},  {-1, 1, 0}, {0, -1, 1}, {0, -1, -1}};

int perm(int i) { return kPermutation[size_t(i & 255)]; }

// The lattice repeats every 256 cells: a cell's index mod 256, from the floor of a coordinate.
// Exact for every finite float: below 2^31 in magnitude the conversion to int is exact (and & 255
// is mod 256 for negative values too, in two's complement); from 2^31 on a float's spacing is at
// least 256, so the floor is a multiple of 256 and the index 0 (where the conversion would
// overflow).
int lattice_index(float floor_of_coordinate) {
    return std::abs(floor_of_coordinate) < 2147483648.0f ? int(floor_of_coordinate) & 255 : 0;
}

// The quintic fade and its derivative.
float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
float fade_derivative(float t) { return 30.0f * t * t * (t * (t - 2.0f) + 1.0f); }

}  // namespace

NoiseSample perlin_noise_gradient(const Vec3& p) {
    // A point beyond float range (an octave's frequency times a far coordinate): noise there
    // averages out over any pixel, so it is the mean, 0.
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return {};
    const float fx = std::floor(p.x), fy = std::floor(p.y), fz = std::floor(p.z);
    const int X = lattice_index(fx), Y = lattice_index(fy), Z = lattice_index(fz);
    const float d[3] = {p.x - fx, p.y - fy, p.z - fz};  // the point within its cell
    const float s[3] = {fade(d[0]), fade(d[1]), fade(d[2])};
    const float ds[3] = {fade_derivative(d[0]), fade_derivative(d[1]), fade_derivative(d[2])};

    // noise = sum over the 8 corners c of w_c(p) g_c . (p - c), w_c = prod_k (c_k ? s_k : 1 - s_k);
    // its gradient is sum_c (grad w_c) (g_c . (p - c)) + w_c g_c.
    NoiseSample out;
    for (int corner = 0; corner < 8; ++corner) {
        const int c[3] = {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1};
        const int hash = perm(perm(perm(X + c[0]) + Y + c[1]) + Z + c[2]);
        const float* g = kGradients[hash & 15];
        const float offset[3] = {d[0] - float(c[0]), d[1] - float(c[1]), d[2] - float(c[2])};
        const float plane = g[0] * offset[0] + g[1] * offset[1] + g[2] * offset[2];
        float w[3], dw[3];
        for (int k = 0; k < 3; ++k) {
            w[k] = c[k] ? s[k] : 1.0f - s[k];
            dw[k] = c[k] ? ds[k] : -ds[k];
        }
        const float weight = w[0] * w[1] * w[2];
        out.value += weight * plane;
        out.gradient.x += dw[0] * w[1] * w[2] * plane + weight * g[0];
        out.gradient.y += w[0] * dw[1] * w[2] * plane + weight * g[1];
        out.gradient.z += w[0] * w[1] * dw[2] * plane + weight * g[2];
    }
    return out;
}

float perlin_noise(const Vec3& p) { return perlin_noise_gradient(p).value; }

std::span<const uint8_t, 256> perlin_permutation() { return kPermutation; }

float smoothstep(float e0, float e1, float x) {
    const float t = clamp01((x - e0) / (e1 - e0));
    return t * t * (3.0f - 2.0f * t);
}

float octave_fade(float width) { return 1.0f - smoothstep(0.2f, 0.75f, width); }

float octave_amplitude_sum(const OctaveParameters& o) {
    float sum = 0.0f, amplitude = 1.0f;
    for (int i = 0; i < o.octaves; ++i, amplitude *= o.gain) sum += amplitude;
    return sum;
}

NoiseSample fbm_gradient(const Vec3& p, const OctaveParameters& o, float filter_width) {
    NoiseSample sum;
    float frequency = 1.0f, amplitude = 1.0f;
    for (int i = 0; i < o.octaves; ++i, frequency *= o.lacunarity, amplitude *= o.gain) {
        const float weight = amplitude * octave_fade(filter_width * frequency);
        if (weight == 0.0f) break;  // this octave and every finer one are past Nyquist
        const NoiseSample n = perlin_noise_gradient(p * frequency);
        sum.value += weight * n.value;
        sum.gradient += n.gradient * (weight * frequency);
    }
    return sum;
}

float fbm(const Vec3& p, const OctaveParameters& o, float filter_width) {
    float sum = 0.0f, frequency = 1.0f, amplitude = 1.0f;
    for (int i = 0; i < o.octaves; ++i, frequency *= o.lacunarity, amplitude *= o.gain) {
        const float weight = amplitude * octave_fade(filter_width * frequency);
        if (weight == 0.0f) break;
        sum += weight * perlin_noise(p * frequency);
    }
    return sum;
}

float turbulence(const Vec3& p, const OctaveParameters& o, float filter_width) {
    float sum = 0.0f, frequency = 1.0f, amplitude = 1.0f;
    for (int i = 0; i < o.octaves; ++i, frequency *= o.lacunarity, amplitude *= o.gain) {
        const float fade_weight = octave_fade(filter_width * frequency);
        const float detail = fade_weight > 0.0f ? std::abs(perlin_noise(p * frequency)) : 0.0f;
        sum += amplitude * (fade_weight * detail + (1.0f - fade_weight) * kMeanAbsNoise);
    }
    return sum;
}

}  // namespace senca
