#include "core/tone_map.h"

#include <algorithm>
#include <cmath>

namespace senca {
namespace {

constexpr std::string_view kNames[] = {"clamp", "reinhard", "reinhard-white", "aces", "filmic"};

// Negative and NaN channels are no light.
float non_negative(float v) { return v > 0.0f ? v : 0.0f; }

// Narkowicz 2015: the fitted ACES curve, before its clip.
float aces_curve(float x) { return x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f); }

// Hable 2010: the Uncharted 2 curve, before its normalisation by the white point.
float hable_curve(float x) {
    constexpr float A = 0.15f, B = 0.50f, C = 0.10f, D = 0.20f, E = 0.02f, F = 0.30f;
    return (x * (A * x + C * B) + D * E) / (x * (A * x + B) + D * F) - E / F;
}

float filmic_channel(float x) {
    constexpr float kExposureBias = 2.0f, kWhite = 11.2f;
    static const float white_scale = 1.0f / hable_curve(kWhite);
    return hable_curve(kExposureBias * x) * white_scale;
}

// A luminance operator applied with the colour's channel ratios kept.
template <class Curve>
Color scale_by_luminance(const Color& c, Curve curve) {
    const float l = luminance(c);
    if (!(l > 0.0f)) return {0, 0, 0};
    return c * (curve(l) / l);
}

}  // namespace

std::span<const std::string_view> tone_map_names() { return kNames; }

std::string_view tone_map_name(ToneMapOperator op) { return kNames[static_cast<int>(op)]; }

std::optional<ToneMapOperator> tone_map_from_name(std::string_view name) {
    for (size_t i = 0; i < std::size(kNames); ++i)
        if (kNames[i] == name) return static_cast<ToneMapOperator>(i);
    return std::nullopt;
}

Color tone_map(const Color& color, ToneMapOperator op, float white_luminance) {
    const Color c{non_negative(color.x), non_negative(color.y), non_negative(color.z)};
    switch (op) {
        case ToneMapOperator::Clamp: return clamp01(c);
        case ToneMapOperator::Reinhard:
            return clamp01(scale_by_luminance(c, [](float l) { return l / (1.0f + l); }));
        case ToneMapOperator::ReinhardWhite: {
            if (!(white_luminance > 0.0f) || !std::isfinite(white_luminance))
                return tone_map(c, ToneMapOperator::Reinhard);
            const float inv_white2 = 1.0f / (white_luminance * white_luminance);
            return clamp01(scale_by_luminance(c, [=](float l) { return l * (1.0f + l * inv_white2) / (1.0f + l); }));
        }
        case ToneMapOperator::Aces: return clamp01(Color{aces_curve(c.x), aces_curve(c.y), aces_curve(c.z)});
        case ToneMapOperator::Filmic:
            return clamp01(Color{filmic_channel(c.x), filmic_channel(c.y), filmic_channel(c.z)});
    }
    return clamp01(c);
}

Image apply_tone_mapping(const Image& image, const ToneMapping& mapping) {
    if (mapping.is_identity()) return image;
    const float scale = std::exp2(mapping.exposure);
    Image out = image;
    for (Color& c : out.pixels) c = c * scale;
    float white = 0.0f;
    if (mapping.op == ToneMapOperator::ReinhardWhite)
        for (const Color& c : out.pixels) {
            const float l = luminance(Color{non_negative(c.x), non_negative(c.y), non_negative(c.z)});
            if (std::isfinite(l)) white = std::max(white, l);
        }
    for (Color& c : out.pixels) c = tone_map(c, mapping.op, white);
    return out;
}

}  // namespace senca
