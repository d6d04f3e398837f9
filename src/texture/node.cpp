#include "texture/node.h"

#include <algorithm>
#include <cmath>

namespace senca {

float TextureNode::evaluate_scalar(const ShadingPoint& point) const {
    const Color c = evaluate(point);
    return (c.x + c.y + c.z) / 3.0f;
}

TextureLookup UvTransform::apply(const TextureLookup& l) const {
    return {{l.uv.x * scale.x + offset.x, l.uv.y * scale.y + offset.y},
            {l.duv_dx.x * scale.x, l.duv_dx.y * scale.y},
            {l.duv_dy.x * scale.x, l.duv_dy.y * scale.y}};
}

float SolidTransform::footprint(const ShadingPoint& p) const {
    return p.object_footprint * std::max({std::abs(scale.x), std::abs(scale.y), std::abs(scale.z)});
}

Color ImageNode::evaluate(const ShadingPoint& point) const {
    return texture_.sample(transform_.apply(point.lookup)).xyz();
}

Color ChannelNode::evaluate(const ShadingPoint& point) const {
    const Color c = input_->evaluate(point);
    return Color(channel_ == 0 ? c.x : channel_ == 1 ? c.y : c.z);
}

Color PatternNode::evaluate(const ShadingPoint& point) const {
    const float t = weight(point);
    // Skip the input the weight does not use: inputs may be whole subgraphs.
    if (t <= 0.0f) return a_->evaluate(point);
    if (t >= 1.0f) return b_->evaluate(point);
    return lerp(a_->evaluate(point), b_->evaluate(point), t);
}

float Pattern2DNode::weight(const ShadingPoint& point) const {
    const TextureLookup l = p_.transform.apply(point.lookup);
    const Vec2 fw = footprint_width(l);
    switch (p_.kind) {
        case PatternKind2D::Checker: return checker_pattern(l.uv, fw);
        case PatternKind2D::Stripes:
            return p_.along_v ? stripes_pattern(l.uv.y, p_.width, fw.y) : stripes_pattern(l.uv.x, p_.width, fw.x);
        case PatternKind2D::Grid: return grid_pattern(l.uv, p_.width, fw);
        case PatternKind2D::Bricks: return bricks_pattern(l.uv, p_.bricks, fw);
    }
    return 0.0f;
}

float SolidNode::weight(const ShadingPoint& point) const {
    const Vec3 p = p_.transform.point(point);
    const float fw = p_.transform.footprint(point);
    switch (p_.kind) {
        case SolidKind::Noise: return clamp01(0.5f + 0.5f * perlin_noise(p) * octave_fade(fw));
        case SolidKind::Fbm: return clamp01(0.5f + 0.5f * fbm(p, p_.octaves, fw) / octave_amplitude_sum(p_.octaves));
        case SolidKind::Turbulence: return clamp01(turbulence(p, p_.octaves, fw) / octave_amplitude_sum(p_.octaves));
        case SolidKind::Marble: return marble_pattern(p, p_.marble, fw);
        case SolidKind::Wood: return wood_pattern(p, p_.wood, fw);
        case SolidKind::Granite: return granite_pattern(p, p_.granite, fw);
    }
    return 0.0f;
}

Color MixNode::evaluate(const ShadingPoint& point) const {
    const float t = factor_->evaluate_scalar(point);
    return lerp(a_->evaluate(point), b_->evaluate(point), t);
}

Color RampNode::at(float t) const {
    if (!(t > stops_.front().position)) return stops_.front().color;  // NaN too
    if (t >= stops_.back().position) return stops_.back().color;
    auto hi = std::upper_bound(stops_.begin(), stops_.end(), t,
                               [](float x, const RampStop& s) { return x < s.position; });
    auto lo = hi - 1;
    const float span = hi->position - lo->position;
    return span > 0.0f ? lerp(lo->color, hi->color, (t - lo->position) / span) : hi->color;
}

Color RampNode::evaluate(const ShadingPoint& point) const { return at(input_->evaluate_scalar(point)); }

}  // namespace senca
