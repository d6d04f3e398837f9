// Procedural 2-D patterns over texture coordinates, anti-aliased by box-filtering over the
// pixel's footprint.
//
// Each pattern returns a weight t in [0, 1] between its two inputs (0: the first, 1: the
// second), already averaged over a box of width (fw_u, fw_v) centred on the point, the
// footprint's extent along each axis. Method: analytic box filtering of pulse trains by
// their integrals, Apodaca & Gritz, "Advanced RenderMan" (2000), ch. 11.4 ("filteredpulsetrain"):
// the box average of f over [x - w/2, x + w/2] is (F(x + w/2) - F(x - w/2)) / w with F the
// integral of f. Products of functions of u and of v are filtered factor by factor, which is
// exact for a separable (axis-aligned box) filter.
#pragma once

#include "core/math.h"
#include "texture/lookup.h"

namespace senca {

// The footprint's extent along u and v (in the lookup's units), from its derivatives:
// fw_u = max(|du/dx|, |du/dy|), fw_v likewise.
Vec2 footprint_width(const TextureLookup& lookup);

// The pulse train f(x) = 1 where frac(x / period) < duty, else 0, averaged over [x - w/2, x + w/2].
float filtered_pulse_train(float x, float period, float duty, float w);

// Checker: squares of side 1; t = 1 where exactly one of floor(u), floor(v) is odd.
float checker_pattern(Vec2 uv, Vec2 fw);

// Stripes across u (bands of constant u, period 1): t = 1 for frac(u) < duty.
float stripes_pattern(float u, float duty, float fw);

// Grid: lines of width `line_width` (cell = 1) centred on every integer u and v; t = 1 on a line.
float grid_pattern(Vec2 uv, float line_width, Vec2 fw);

// Bricks of brick_size (u, v), rows shifted by row_offset (a fraction of the brick width)
// every other row, mortar joints of width `mortar` centred between bricks; t = 1 in the mortar.
struct BrickLayout {
    Vec2 brick_size{1.0f, 0.5f};
    float mortar = 0.05f;
    float row_offset = 0.5f;
};
float bricks_pattern(Vec2 uv, const BrickLayout& layout, Vec2 fw);

}  // namespace senca
