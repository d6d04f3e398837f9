// Perlin's improved gradient noise in 3-D with its analytic gradient, and its band-limited
// sums: fractional Brownian motion and turbulence.
//
// Noise: K. Perlin, "Improving Noise", SIGGRAPH 2002: the fixed permutation of 0..255 from
// the paper, the 12 gradients to the edge midpoints of a cube (padded to 16 by repeating
// (1,1,0), (-1,1,0), (0,-1,1), (0,-1,-1)) and the quintic fade 6t^5 - 15t^4 + 10t^3, whose
// first and second derivatives vanish at the lattice, so the noise is C2. It is 0 at every
// integer point, has period 256 along each axis and stays within [-1.04, 1.04] (the
// trilinear blend of 8 unit-lattice plane waves; the bound is checked in tests/texture_noise_test.cpp).
//
// Band-limiting: octave i of a sum has frequency f_i = lacunarity^i; with a filter width fw
// (the footprint, in the same space as the point) its width in noise periods is fw f_i, and
// the octave is faded by 1 - smoothstep(0.2, 0.75, fw f_i), so nothing finer than the
// Nyquist limit of the footprint reaches the picture ("filteredsnoise", Apodaca & Gritz,
// "Advanced RenderMan", ch. 11.4; Ebert et al., "Texturing & Modeling", 3rd ed., ch. 2). Faded
// octaves of turbulence go to the mean of |noise| instead of 0, so the average shade stays.
#pragma once

#include <cstdint>
#include <span>

#include "core/math.h"

namespace senca {

// The noise value and its gradient d noise / d p.
struct NoiseSample {
    float value = 0.0f;
    Vec3 gradient;
};

float perlin_noise(const Vec3& p);
// The permutation of 0..255 the noise hashes with (Perlin 2002's table).
std::span<const uint8_t, 256> perlin_permutation();
NoiseSample perlin_noise_gradient(const Vec3& p);

// The mean of |perlin_noise| over space, measured from 8e6 random points (checked in
// tests/texture_noise_test.cpp): the value a faded octave of turbulence takes.
constexpr float kMeanAbsNoise = 0.2219f;

// Octave controls shared by fbm and turbulence.
struct OctaveParameters {
    int octaves = 6;           // at most this many octaves
    float lacunarity = 2.0f;   // frequency ratio between octaves
    float gain = 0.5f;         // amplitude ratio between octaves
};

// The fade of an octave whose period holds `width` filter widths: 1 - smoothstep(0.2, 0.75, width).
float octave_fade(float width);

// sum_i gain^i noise(lacunarity^i p), octave i faded by octave_fade(filter_width lacunarity^i).
float fbm(const Vec3& p, const OctaveParameters& octaves, float filter_width);
// The analytic gradient of the same sum (each octave's gradient times its frequency and weight).
NoiseSample fbm_gradient(const Vec3& p, const OctaveParameters& octaves, float filter_width);
// sum_i gain^i |noise(lacunarity^i p)|, faded octaves replaced by their mean kMeanAbsNoise.
float turbulence(const Vec3& p, const OctaveParameters& octaves, float filter_width);

// sum_i gain^i over the octaves: the bound of |fbm| / 1.04 and of turbulence / 1.04, to normalise.
float octave_amplitude_sum(const OctaveParameters& octaves);

// The smoothstep of GLSL: 0 below e0, 1 above e1, 3x^2 - 2x^3 between.
float smoothstep(float e0, float e1, float x);

}  // namespace senca
