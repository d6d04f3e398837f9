#include "texture/node.h"

#include <algorithm>
#include <cmath>

namespace senca {

float TextureNode::evaluate_scalar(const ShadingPoint& point) const {
    const Color c = evaluate(point);
    return (c.x + c.y + c.z) / 3.0f;
}

UvAffine UvAffine::translation(Vec2 offset) {
    UvAffine a;
    a.m[0][2] = offset.x;
    a.m[1][2] = offset.y;
    return a;
}

UvAffine UvAffine::scaling(Vec2 scale) {
    UvAffine a;
    a.m[0][0] = scale.x;
    a.m[1][1] = scale.y;
    return a;
}

UvAffine UvAffine::rotation(double radians) {
    // In double, then rounded once: cos(pi/2) is 6e-17, not float's -4e-8.
    const float c = float(std::cos(radians)), s = float(std::sin(radians));
    UvAffine a;
    a.m[0][0] = c, a.m[0][1] = -s;
    a.m[1][0] = s, a.m[1][1] = c;
    return a;
}

Vec2 UvAffine::point(Vec2 uv) const {
    return {m[0][0] * uv.x + m[0][1] * uv.y + m[0][2], m[1][0] * uv.x + m[1][1] * uv.y + m[1][2]};
}

Vec2 UvAffine::direction(Vec2 d) const { return {m[0][0] * d.x + m[0][1] * d.y, m[1][0] * d.x + m[1][1] * d.y}; }

TextureLookup UvAffine::apply(const TextureLookup& l) const { return {point(l.uv), direction(l.duv_dx), direction(l.duv_dy)}; }

UvAffine operator*(const UvAffine& a, const UvAffine& b) {
    UvAffine r;
    for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j];
        r.m[i][2] += a.m[i][2];  // b's third column is (t, 1): a's translation adds once
    }
    return r;
}

UvAffine UvTransform::affine() const {
    constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;
    // With no rotation R is the identity and the products are exact: uv * scale + offset.
    return UvAffine::translation(offset) * UvAffine::rotation(rotation_degrees * kRadiansPerDegree) *
           UvAffine::scaling(scale);
}

float SolidTransform::footprint_scale() const { return std::max({std::abs(scale.x), std::abs(scale.y), std::abs(scale.z)}); }

float SolidTransform::footprint(const ShadingPoint& p) const { return p.object_footprint * footprint_scale(); }

Color ImageNode::evaluate(const ShadingPoint& point) const {
    return p_.texture.sample(p_.transform.apply(point.lookup)).xyz();
}

float ImageAlphaChannelNode::evaluate_scalar(const ShadingPoint& point) const {
    return image_->texture().sample(image_->transform().apply(point.lookup)).w;
}

Color ChannelNode::evaluate(const ShadingPoint& point) const {
    const Color c = evaluate_node(*input_, point);
    return Color(p_.channel == 0 ? c.x : p_.channel == 1 ? c.y : c.z);
}

Color PatternNode::blend(float t, const ShadingPoint& point) const {
    // Skip the input the weight does not use: inputs may be whole subgraphs.
    if (t <= 0.0f) return evaluate_node(*a_, point);
    if (t >= 1.0f) return evaluate_node(*b_, point);
    return lerp(evaluate_node(*a_, point), evaluate_node(*b_, point), t);
}

float Pattern2DNode::weight(const ShadingPoint& point) const {
    const TextureLookup l = uv_.apply(point.lookup);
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
    const float t = evaluate_node_scalar(*factor_, point);
    return lerp(evaluate_node(*a_, point), evaluate_node(*b_, point), t);
}

Color RampNode::at(float t) const {
    const std::vector<RampStop>& stops = p_.stops;
    if (!(t > stops.front().position)) return stops.front().color;  // NaN too
    if (t >= stops.back().position) return stops.back().color;
    auto hi = std::upper_bound(stops.begin(), stops.end(), t,
                               [](float x, const RampStop& s) { return x < s.position; });
    auto lo = hi - 1;
    const float span = hi->position - lo->position;
    return span > 0.0f ? lerp(lo->color, hi->color, (t - lo->position) / span) : hi->color;
}

Color RampNode::evaluate(const ShadingPoint& point) const { return at(evaluate_node_scalar(*input_, point)); }

// Each case is the class's own evaluate (the base class's evaluate_scalar, the mean of the
// channels, for all but the image-alpha node), called by its qualified name.
Color evaluate_node(const TextureNode& node, const ShadingPoint& point) {
    switch (node.node_class()) {
        case TextureNodeClass::Constant: return static_cast<const ConstantNode&>(node).ConstantNode::evaluate(point);
        case TextureNodeClass::Image: return static_cast<const ImageNode&>(node).ImageNode::evaluate(point);
        case TextureNodeClass::ImageAlpha:
            return Color(static_cast<const ImageAlphaChannelNode&>(node).ImageAlphaChannelNode::evaluate_scalar(point));
        case TextureNodeClass::Pattern2D: {
            const auto& pattern = static_cast<const Pattern2DNode&>(node);
            return pattern.blend(pattern.Pattern2DNode::weight(point), point);
        }
        case TextureNodeClass::Solid: {
            const auto& solid = static_cast<const SolidNode&>(node);
            return solid.blend(solid.SolidNode::weight(point), point);
        }
        case TextureNodeClass::Scale: return static_cast<const ScaleNode&>(node).ScaleNode::evaluate(point);
        case TextureNodeClass::Channel: return static_cast<const ChannelNode&>(node).ChannelNode::evaluate(point);
        case TextureNodeClass::VertexColor: return static_cast<const VertexColorNode&>(node).VertexColorNode::evaluate(point);
        case TextureNodeClass::Mix: return static_cast<const MixNode&>(node).MixNode::evaluate(point);
        case TextureNodeClass::Ramp: return static_cast<const RampNode&>(node).RampNode::evaluate(point);
        case TextureNodeClass::Other: break;
    }
    return node.evaluate(point);
}

float evaluate_node_scalar(const TextureNode& node, const ShadingPoint& point) {
    switch (node.node_class()) {
        case TextureNodeClass::ImageAlpha:
            return static_cast<const ImageAlphaChannelNode&>(node).ImageAlphaChannelNode::evaluate_scalar(point);
        case TextureNodeClass::Other: return node.evaluate_scalar(point);
        default: {
            const Color c = evaluate_node(node, point);
            return (c.x + c.y + c.z) / 3.0f;  // TextureNode::evaluate_scalar
        }
    }
}

// ---- Descriptions -------------------------------------------------------------------------

std::string_view texture_node_kind_name(TextureNodeKind kind) {
    switch (kind) {
        case TextureNodeKind::Constant: return "constant";
        case TextureNodeKind::Image: return "image";
        case TextureNodeKind::Checker: return "checker";
        case TextureNodeKind::Stripes: return "stripes";
        case TextureNodeKind::Grid: return "grid";
        case TextureNodeKind::Bricks: return "bricks";
        case TextureNodeKind::Noise: return "noise";
        case TextureNodeKind::Fbm: return "fbm";
        case TextureNodeKind::Turbulence: return "turbulence";
        case TextureNodeKind::Marble: return "marble";
        case TextureNodeKind::Wood: return "wood";
        case TextureNodeKind::Granite: return "granite";
        case TextureNodeKind::Scale: return "scale";
        case TextureNodeKind::Mix: return "mix";
        case TextureNodeKind::Ramp: return "ramp";
        case TextureNodeKind::Channel: return "channel";
        case TextureNodeKind::ImageAlpha: return "image-alpha";
        case TextureNodeKind::VertexColor: return "vertex-color";
        case TextureNodeKind::Custom: return "custom";
    }
    return "custom";
}

TextureNodeDescription ConstantNode::description() const { return {TextureNodeKind::Constant, ConstantParameters{value_}, {}}; }

TextureNodeDescription ImageNode::description() const { return {TextureNodeKind::Image, p_, {}}; }

TextureNodeDescription ImageAlphaChannelNode::description() const {
    return {TextureNodeKind::ImageAlpha, ImageParameters{image_->texture(), image_->transform()}, {}};
}

TextureNodeDescription Pattern2DNode::description() const {
    constexpr TextureNodeKind kinds[] = {TextureNodeKind::Checker, TextureNodeKind::Stripes, TextureNodeKind::Grid,
                                         TextureNodeKind::Bricks};
    return {kinds[int(p_.kind)], p_, {{"a", a_}, {"b", b_}}};
}

TextureNodeDescription SolidNode::description() const {
    constexpr TextureNodeKind kinds[] = {TextureNodeKind::Noise,  TextureNodeKind::Fbm,  TextureNodeKind::Turbulence,
                                         TextureNodeKind::Marble, TextureNodeKind::Wood, TextureNodeKind::Granite};
    return {kinds[int(p_.kind)], p_, {{"a", a_}, {"b", b_}}};
}

TextureNodeDescription ScaleNode::description() const { return {TextureNodeKind::Scale, std::monostate{}, {{"a", a_}, {"b", b_}}}; }

TextureNodeDescription ChannelNode::description() const { return {TextureNodeKind::Channel, p_, {{"input", input_}}}; }

TextureNodeDescription VertexColorNode::description() const { return {TextureNodeKind::VertexColor, std::monostate{}, {}}; }

TextureNodeDescription MixNode::description() const {
    return {TextureNodeKind::Mix, std::monostate{}, {{"a", a_}, {"b", b_}, {"factor", factor_}}};
}

TextureNodeDescription RampNode::description() const { return {TextureNodeKind::Ramp, p_, {{"input", input_}}}; }

}  // namespace senca
