// Light sources: directional, point and spot, each with ambient, diffuse and specular parts.
#pragma once

#include "core/color.h"
#include "core/math.h"

namespace senca {

enum class LightType { Directional, Point, Spot };

struct Light {
    LightType type = LightType::Point;
    Vec3 position{0, 0, 0};    // world space (point, spot)
    Vec3 direction{0, 0, -1};  // unit, the way the light travels (directional, spot axis)
    Color ambient{0, 0, 0};    // I_sa
    Color diffuse{1, 1, 1};    // I_sd
    Color specular{1, 1, 1};   // I_sp
    // 1 / (k_c + k_l d + k_q d^2), OpenGL's GL_*_ATTENUATION; {0, 0, 1} is the physical 1/d^2.
    float constant_attenuation = 1.0f;
    float linear_attenuation = 0.0f;
    float quadratic_attenuation = 0.0f;
    float cutoff_degrees = 180.0f;  // spot cone half-angle, in [0, 90] (GL_SPOT_CUTOFF)
    float exponent = 0.0f;          // spot exponent, in [0, 128] (GL_SPOT_EXPONENT)
    // A smooth penumbra: full light inside inner_cutoff_degrees, fading to none at cutoff_degrees
    // (glTF KHR_lights_punctual's inner and outer cone). Negative: OpenGL's hard cone edge.
    float inner_cutoff_degrees = -1.0f;
    // The rasterizer draws a shadow map for it (when [shadows] is enabled); the path tracer's
    // shadow rays ignore this and always test the geometry.
    bool casts_shadows = true;
    bool has_penumbra() const { return type == LightType::Spot && inner_cutoff_degrees >= 0.0f; }
};

}  // namespace senca
