// The physically based reflectance formulas, written once for a float and for SIMD lanes
// (F = float or FloatLanes): the rasterizer's lighting model (shading/lighting.cpp) and the path
// tracer's BSDFs (trace/bsdf.cpp, trace/sampling.h) both call these, so the two backends cannot
// drift apart. Cosines are taken against the shading normal; every formula names its source.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/color.h"
#include "scene/material.h"
#include "shading/lanes.h"

namespace senca {

inline constexpr float kReflectancePi = 3.14159265358979323846f;

// Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering", eq. 24: the weight
// (1 - cos)^5 in F = F0 + (1 - F0) (1 - cos)^5; cos is clamped to [0, 1].
template <class F>
inline F schlick_weight_of(F cos_theta) {
    const F zero = splat(0.0f, cos_theta), one = splat(1.0f, cos_theta);
    const F m = one - min_of(max_of(cos_theta, zero), one);
    const F m2 = m * m;
    return m2 * m2 * m;
}

// ---- GGX / Trowbridge-Reitz microfacets (isotropic) --------------------------------------

// The smallest alpha: below it D overflows float and the lobe is a delta in all but name.
inline constexpr float kMinAlpha = 1e-3f;
// glTF 2.0's perceptual roughness to alpha: alpha = roughness^2, clamped to [kMinAlpha, 1].
inline float roughness_to_alpha(float roughness) { return std::clamp(roughness * roughness, kMinAlpha, 1.0f); }

// The normal distribution D(m), Walter, Marschner, Li, Torrance 2007, "Microfacet Models for
// Refraction through Rough Surfaces", eq. 33, written as alpha^2 / (pi (alpha^2 cos^2 + sin^2)^2)
// for a unit m with cos = n.m and sin^2 = 1 - cos^2 given separately: no tan (no division by cos
// at grazing m), and a caller in a local frame passes sin^2 = x^2 + y^2, which does not cancel
// near the peak of a narrow lobe. The caller makes D 0 for m below the surface.
template <class F>
inline F ggx_d_of(F cos_m, F sin2_m, float alpha) {
    const float a2 = alpha * alpha;
    const F t = a2 * cos_m * cos_m + sin2_m;
    return a2 / (kReflectancePi * t * t);
}

// Smith's Lambda for GGX, (sqrt(1 + alpha^2 tan^2) - 1) / 2 (Heitz 2014, "Understanding the
// Masking-Shadowing Function in Microfacet-Based BRDFs", JCGT 3(2), eq. 72), as
// x / (2 (sqrt(1 + x) + 1)), x = alpha^2 tan^2, which does not cancel for small x. Infinite at
// grazing (cos = 0).
template <class F>
inline F ggx_lambda_of(F cos_w, float alpha) {
    const F zero = splat(0.0f, cos_w), one = splat(1.0f, cos_w);
    const F c2 = cos_w * cos_w;
    const F x = alpha * alpha * max_of(one - c2, zero) / c2;
    const F lambda = x / (2.0f * (square_root(one + x) + 1.0f));
    return select(c2 > 0.0f, lambda, splat(INFINITY, cos_w));
}

// Smith masking G1 = 1 / (1 + Lambda) (Heitz 2014, eq. 43); 0 at grazing.
template <class F>
inline F ggx_g1_of(F cos_w, float alpha) {
    return 1.0f / (1.0f + ggx_lambda_of(cos_w, alpha));
}

// Height-correlated masking-shadowing G2 = 1 / (1 + Lambda(wo) + Lambda(wi)) (Heitz 2014, eq. 99)
// for wo and wi on the same side. The smaller cosine is evaluated first so that G2(a, b) and
// G2(b, a) are the same float operations (exact reciprocity) wherever they are inlined.
template <class F>
inline F ggx_g2_of(F cos_a, F cos_b, float alpha) {
    const F lo = min_of(cos_a, cos_b), hi = max_of(cos_a, cos_b);
    return 1.0f / (1.0f + (ggx_lambda_of(lo, alpha) + ggx_lambda_of(hi, alpha)));
}

// ---- Oren-Nayar rough diffuse --------------------------------------------------------------

// Oren and Nayar 1994, "Generalization of Lambert's Reflectance Model" (SIGGRAPH), the
// qualitative model, eq. 30: f = p_d / pi (A + B max(0, cos(phi_i - phi_o)) sin(alpha) tan(beta)),
// alpha = max(theta_i, theta_o), beta = min(theta_i, theta_o), sigma the standard deviation of
// the facet slope angle in radians (sigma = 0 is Lambert).
struct OrenNayarCoefficients {
    float a, b;
};
inline OrenNayarCoefficients oren_nayar_coefficients(float sigma) {
    const float s2 = sigma * sigma;
    return {1.0f - 0.5f * s2 / (s2 + 0.33f), 0.45f * s2 / (s2 + 0.09f)};
}
// The factor (A + B ...) that multiplies p_d / pi, from the cosines alone: with the tangential
// parts l_t = l - n (n.l), v_t = v - n (n.v), cos(phi_i - phi_o) sin_i sin_o = l.v - (n.l)(n.v),
// and sin(alpha) tan(beta) = sin_i sin_o / max(cos_i, cos_o), so the term is
// B max(0, l.v - (n.l)(n.v)) / max(n.l, n.v): no trigonometry, symmetric in l and v.
template <class F>
inline F oren_nayar_factor_of(F n_dot_l, F n_dot_v, F l_dot_v, OrenNayarCoefficients c) {
    const F zero = splat(0.0f, n_dot_l);
    const F s = max_of(l_dot_v - n_dot_l * n_dot_v, zero);
    const F t = max_of(n_dot_l, n_dot_v);
    return c.a + c.b * select(t > 0.0f, s / t, zero);
}

// ---- Energy-conserving Phong ---------------------------------------------------------------

// Lafortune and Willems 1994, "Using the Modified Phong Reflectance Model for Physically Based
// Rendering", eq. 6: the specular lobe (n + 2) / (2 pi) cos^n(alpha), alpha the angle between the
// mirror direction of one vector and the other; its albedo at normal incidence is 1.
template <class F>
inline F phong_lobe_of(F cos_alpha, float exponent) {
    const float n = std::max(0.0f, exponent);
    return (n + 2.0f) * (0.5f / kReflectancePi) * power(max_of(cos_alpha, splat(0.0f, cos_alpha)), n);
}

// ---- Microfacet materials: conductor, plastic, glTF 2.0 metallic-roughness --------------------

// The dielectric's specular reflectance at normal incidence in glTF 2.0's metallic-roughness model
// (index 1.5: ((1.5 - 1) / (1.5 + 1))^2 = 0.04).
inline constexpr float kDielectricF0 = 0.04f;

// One GGX coat of Schlick reflectance F0 = coat_f0 over a Lambert base:
//   f = F(wo.h) D G2 / (4 cos_o cos_i) + base / pi (1 - F(cos_o)) (1 - F(cos_i))
// (the base term is Shirley, Hu, Smits, Lafortune 1997, section 5.2, without its 21/20
// renormalisation: reciprocal, and unlike glTF's (1 - F(v.h)) mix never above albedo 1).
// A conductor is the coat alone (base 0, F0 = p_s); plastic has F0 = p_s over base p_d; glTF's
// metallic-roughness mixes a metal (F0 = base colour, no base) and a dielectric (F0 = 0.04 over
// the base colour) by metalness m, which, Schlick being linear in F0, is one coat of
// F0 = mix(0.04, base colour, m) over the base (1 - m) base colour. (glTF 2.0 appendix B mixes
// the dielectric's base by (1 - F(v.h)); this reciprocal form differs from it at grazing angles.)
struct MicrofacetParameters {
    Color coat_f0;
    Color base;
    float alpha;
};
inline MicrofacetParameters microfacet_parameters(const Material& m) {
    const float alpha = roughness_to_alpha(m.roughness);
    switch (m.bsdf) {
        case ScatteringModel::Conductor: return {m.specular, Color(0.0f), alpha};
        case ScatteringModel::MetallicRoughness:
            return {Color(kDielectricF0) * (1.0f - m.metallic) + m.diffuse * m.metallic, m.diffuse * (1.0f - m.metallic),
                    alpha};
        default: return {m.specular, m.diffuse, alpha};  // plastic
    }
}

}  // namespace senca
