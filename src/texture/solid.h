// Solid textures: patterns of an object-space point, carved out of the material rather than
// pasted on the surface (Perlin, "An Image Synthesizer", SIGGRAPH 1985; Ebert et al.,
// "Texturing & Modeling", 3rd ed., ch. 2 and 6).
//
// Each returns a weight t in [0, 1] between two colours. `p` is the point after the node's
// scale and offset, `filter_width` the footprint's width in the same units; every periodic
// part fades to its mean as its period nears the footprint (noise.h), so a small or far
// picture shows the average colour instead of aliasing.
#pragma once

#include "core/math.h"
#include "texture/noise.h"

namespace senca {

// Marble: veins t = 1/2 + 1/2 sin(2 pi frequency (p.x + amount turbulence(p))), the sine
// itself faded to its mean 1/2 by octave_fade(filter_width frequency).
struct MarbleParameters {
    float frequency = 1.0f;   // veins per unit along x
    float amount = 0.5f;                // how far turbulence bends the veins (units of x)
    OctaveParameters octaves{5, 2.0f, 0.5f};  // of the turbulence
};
float marble_pattern(const Vec3& p, const MarbleParameters& m, float filter_width);

// Wood: rings of the distance r from the z axis, t = 1/2 + 1/2 cos(2 pi (rings r + amount fbm(p))),
// faded to 1/2 as the ring spacing nears the footprint; fbm wobbles the rings.
struct WoodParameters {
    float rings = 4.0f;        // rings per unit of radius
    float amount = 0.15f;      // ring wobble (in rings)
    OctaveParameters octaves{3, 2.0f, 0.5f};
};
float wood_pattern(const Vec3& p, const WoodParameters& w, float filter_width);

// Granite: speckles where high-frequency turbulence exceeds a threshold,
// t = smoothstep(threshold - softness, threshold + softness, turbulence(frequency p) / sum of amplitudes).
// The edge widens with the footprint (softness + the footprint in noise periods), so
// speckles smaller than a pixel blend into their coverage instead of flickering.
struct GraniteParameters {
    float frequency = 8.0f;
    float threshold = 0.3f;
    float softness = 0.03f;
    OctaveParameters octaves{4, 2.0f, 0.5f};
};
float granite_pattern(const Vec3& p, const GraniteParameters& g, float filter_width);

}  // namespace senca
