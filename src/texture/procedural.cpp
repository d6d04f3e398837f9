#include "texture/procedural.h"

#include <algorithm>
#include <cmath>

namespace senca {

namespace {

// The integral of the unit-period pulse train (1 on [0, duty) of every period) from 0 to x:
// floor(x) duty + min(frac(x), duty). Advanced RenderMan ch. 11.4.
float pulse_integral(float x, float duty) {
    const float whole = std::floor(x);
    return whole * duty + std::min(x - whole, duty);
}

// Below this width (in periods) the box average is numerically the point value.
constexpr float kMinWidth = 1e-6f;

}  // namespace

Vec2 footprint_width(const TextureLookup& lookup) {
    return {std::max(std::abs(lookup.duv_dx.x), std::abs(lookup.duv_dy.x)),
            std::max(std::abs(lookup.duv_dx.y), std::abs(lookup.duv_dy.y))};
}

float filtered_pulse_train(float x, float period, float duty, float w) {
    const float xs = x / period, ws = w / period;
    if (ws < kMinWidth) return xs - std::floor(xs) < duty ? 1.0f : 0.0f;
    // Far below Nyquist the pattern is its mean; exact in the limit, and it avoids
    // cancellation between two large integrals.
    if (ws > 1e4f) return duty;
    const float lo = xs - 0.5f * ws, hi = xs + 0.5f * ws;
    return std::clamp((pulse_integral(hi, duty) - pulse_integral(lo, duty)) / ws, 0.0f, 1.0f);
}

float checker_pattern(Vec2 uv, Vec2 fw) {
    // Odd unit of u: a pulse train of period 2 and duty 1/2 shifted by one unit.
    const float a = filtered_pulse_train(uv.x - 1.0f, 2.0f, 0.5f, fw.x);
    const float b = filtered_pulse_train(uv.y - 1.0f, 2.0f, 0.5f, fw.y);
    // XOR of two independent indicators: a + b - 2ab, linear in each, so exact under the box.
    return a + b - 2.0f * a * b;
}

float stripes_pattern(float u, float duty, float fw) { return filtered_pulse_train(u, 1.0f, duty, fw); }

float grid_pattern(Vec2 uv, float line_width, Vec2 fw) {
    const float w = std::clamp(line_width, 0.0f, 1.0f);
    const float lu = filtered_pulse_train(uv.x + 0.5f * w, 1.0f, w, fw.x);
    const float lv = filtered_pulse_train(uv.y + 0.5f * w, 1.0f, w, fw.y);
    return 1.0f - (1.0f - lu) * (1.0f - lv);  // on a line of either direction
}

float bricks_pattern(Vec2 uv, const BrickLayout& layout, Vec2 fw) {
    const float bw = layout.brick_size.x, bh = layout.brick_size.y;
    const float m = layout.mortar;
    // Bed joints: horizontal mortar centred on every multiple of the row height.
    const float bed = filtered_pulse_train(uv.y + 0.5f * m, bh, std::min(1.0f, m / bh), fw.y);
    // Head joints: vertical mortar in each row, shifted by the row's offset. The row is the
    // one under the footprint's centre (as Advanced RenderMan's brick shader does).
    const float row = std::floor(uv.y / bh);
    const float shift = std::fmod(std::abs(row), 2.0f) == 1.0f ? layout.row_offset * bw : 0.0f;
    const float head = filtered_pulse_train(uv.x - shift + 0.5f * m, bw, std::min(1.0f, m / bw), fw.x);
    return 1.0f - (1.0f - bed) * (1.0f - head);
}

}  // namespace senca
