#include "texture/solid.h"

#include <cmath>

namespace senca {

float marble_pattern(const Vec3& p, const MarbleParameters& m, float filter_width) {
    const float bend = m.amount * turbulence(p, m.octaves, filter_width);
    const float wave = std::sin(2.0f * kPi * m.frequency * (p.x + bend));
    return 0.5f + 0.5f * wave * octave_fade(filter_width * m.frequency);
}

float wood_pattern(const Vec3& p, const WoodParameters& w, float filter_width) {
    const float r = std::hypot(p.x, p.y);
    const float phase = w.rings * r + w.amount * fbm(p, w.octaves, filter_width);
    return 0.5f + 0.5f * std::cos(2.0f * kPi * phase) * octave_fade(filter_width * w.rings);
}

float granite_pattern(const Vec3& p, const GraniteParameters& g, float filter_width) {
    const float width = filter_width * g.frequency;  // in noise periods
    const float t = turbulence(p * g.frequency, g.octaves, width) / octave_amplitude_sum(g.octaves);
    const float edge = g.softness + width;
    return smoothstep(g.threshold - edge, g.threshold + edge, t);
}

}  // namespace senca
