#include "core/color.h"

namespace senca {

float linear_to_srgb(float linear) {
    float c = clamp01(linear);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float encoded) {
    float c = clamp01(encoded);
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

}  // namespace senca
