// Sampling and microfacet building blocks for the BSDFs and the path tracer. Directions are
// unit vectors; "local frame" means z is the surface normal, so cos theta = w.z. Every
// function is total: grazing (cos = 0), below-the-surface and degenerate inputs give 0 or a
// valid unit vector, never NaN.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/color.h"
#include "core/math.h"
#include "shading/reflectance.h"

namespace senca::trace {

constexpr float kInvPi = 1.0f / kPi;
constexpr float kInv2Pi = 1.0f / (2.0f * kPi);
constexpr float kInv4Pi = 1.0f / (4.0f * kPi);

inline float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
inline float sqr(float x) { return x * x; }
inline float max_channel(const Color& c) { return std::max(c.x, std::max(c.y, c.z)); }

// ---- Frames ------------------------------------------------------------------------------

// An orthonormal basis (t, b, n) around a unit normal n, branch-free and continuous except at
// n.z = 0-: Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin 2017, "Building an
// Orthonormal Basis, Revisited", JCGT 6(1), listing 3. Exact for n = (0, 0, -1), where the
// original Frisvad 2012 construction divides by zero.
struct Frame {
    Vec3 t, b, n;

    static Frame from_normal(const Vec3& n) {
        float sign = std::copysign(1.0f, n.z);
        float a = -1.0f / (sign + n.z);
        float bb = n.x * n.y * a;
        return {Vec3{1.0f + sign * n.x * n.x * a, sign * bb, -sign * n.x},
                Vec3{bb, sign + n.y * n.y * a, -n.y}, n};
    }
    Vec3 to_local(const Vec3& w) const { return {dot(w, t), dot(w, b), dot(w, n)}; }
    Vec3 to_world(const Vec3& w) const { return t * w.x + b * w.y + n * w.z; }
};

// ---- Direction sampling (Pharr, Jakob, Humphreys, PBRT 4th ed., section A.5) --------------

// Shirley and Chiu 1997's concentric map of [0,1)^2 onto the unit disk: area preserving and
// with low distortion, so stratified u stays stratified.
inline Vec2 sample_concentric_disk(Vec2 u) {
    float ox = 2.0f * u.x - 1.0f, oy = 2.0f * u.y - 1.0f;
    if (ox == 0.0f && oy == 0.0f) return {0, 0};
    float r, theta;
    if (std::abs(ox) > std::abs(oy)) {
        r = ox;
        theta = (kPi / 4.0f) * (oy / ox);
    } else {
        r = oy;
        theta = kPi / 2.0f - (kPi / 4.0f) * (ox / oy);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}

// Malley's method: a uniform disk point lifted to the hemisphere has density cos(theta)/pi.
inline Vec3 sample_cosine_hemisphere(Vec2 u) {
    Vec2 d = sample_concentric_disk(u);
    return {d.x, d.y, safe_sqrt(1.0f - d.x * d.x - d.y * d.y)};
}
inline float cosine_hemisphere_pdf(float cos_theta) { return std::max(0.0f, cos_theta) * kInvPi; }

// Uniform on the unit sphere: z uniform in [-1, 1] (Archimedes), phi uniform. Density 1/(4 pi).
inline Vec3 sample_uniform_sphere(Vec2 u) {
    float z = 1.0f - 2.0f * u.x;
    float r = safe_sqrt(1.0f - z * z);
    float phi = 2.0f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline float uniform_sphere_pdf() { return kInv4Pi; }

// Uniform on the upper hemisphere (z >= 0): z uniform in [0, 1]. Density 1/(2 pi).
inline Vec3 sample_uniform_hemisphere(Vec2 u) {
    float z = u.x;
    float r = safe_sqrt(1.0f - z * z);
    float phi = 2.0f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline float uniform_hemisphere_pdf() { return kInv2Pi; }

// Density proportional to cos^n around +z (the Phong lobe): cos = u^(1/(n+1)), so the pdf is
// (n+1)/(2 pi) cos^n (Lafortune and Willems 1994, section 4).
inline Vec3 sample_cosine_power(Vec2 u, float n) {
    float c = std::pow(u.x, 1.0f / (n + 1.0f));
    float s = safe_sqrt(1.0f - c * c);
    float phi = 2.0f * kPi * u.y;
    return {s * std::cos(phi), s * std::sin(phi), c};
}
inline float cosine_power_pdf(float cos_alpha, float n) {
    return cos_alpha > 0.0f ? (n + 1.0f) * kInv2Pi * std::pow(cos_alpha, n) : 0.0f;
}

// ---- Reflection and refraction ------------------------------------------------------------

// Mirror of w about the local normal +z.
inline Vec3 reflect_local(const Vec3& w) { return {-w.x, -w.y, w.z}; }
// Mirror of w about a unit vector m: 2 (w.m) m - w.
inline Vec3 reflect(const Vec3& w, const Vec3& m) { return m * (2.0f * dot(w, m)) - w; }

// Snell's law (PBRT 4th ed., section 9.3.2): w on the side of the unit normal n (w.n > 0),
// eta = eta_transmitted / eta_incident. False on total internal reflection.
inline bool refract(const Vec3& w, const Vec3& n, float eta, Vec3& wt) {
    float cos_i = dot(n, w);
    float sin2_t = std::max(0.0f, 1.0f - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1.0f) return false;
    float cos_t = safe_sqrt(1.0f - sin2_t);
    wt = -w / eta + n * (cos_i / eta - cos_t);
    return true;
}

// ---- Fresnel ------------------------------------------------------------------------------

// Schlick's Fresnel weight (1 - cos)^5: shading/reflectance.h.
inline float schlick_weight(float cos_theta) { return schlick_weight_of(cos_theta); }
inline Color fresnel_schlick(const Color& f0, float cos_theta) {
    float w = schlick_weight(cos_theta);
    return f0 + (Color(1.0f) - f0) * w;
}

// Exact unpolarised Fresnel reflectance of a smooth dielectric boundary (Born and Wolf; PBRT
// 4th ed. eq. 9.5 and FrDielectric). cos_i = cosine of the incident direction with the normal,
// negative when it comes from the inside; eta = eta_inside / eta_outside. 1 on total internal
// reflection.
inline float fresnel_dielectric(float cos_i, float eta) {
    cos_i = std::clamp(cos_i, -1.0f, 1.0f);
    if (cos_i < 0.0f) {  // from inside: the roles of the media swap
        eta = 1.0f / eta;
        cos_i = -cos_i;
    }
    float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1.0f) return 1.0f;
    float cos_t = safe_sqrt(1.0f - sin2_t);
    float r_parallel = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    float r_perpendicular = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    return 0.5f * (r_parallel * r_parallel + r_perpendicular * r_perpendicular);
}

// ---- GGX / Trowbridge-Reitz microfacets (isotropic) --------------------------------------

// kMinAlpha, roughness_to_alpha and the formulas of D, Lambda, G1 and G2 are in
// shading/reflectance.h (shared with the rasterizer); these take local-frame vectors.

// D(m), 0 for m below the surface; sin^2 = x^2 + y^2 rather than 1 - cos^2 (no cancellation
// near the peak of a narrow lobe).
inline float ggx_d(const Vec3& m, float alpha) {
    if (m.z <= 0.0f) return 0.0f;
    return ggx_d_of(m.z, m.x * m.x + m.y * m.y, alpha);
}
// Smith's Lambda and G1 for GGX; depend on w.z only (w a unit vector).
inline float ggx_lambda(const Vec3& w, float alpha) { return ggx_lambda_of(w.z, alpha); }
inline float ggx_g1(const Vec3& w, float alpha) { return ggx_g1_of(w.z, alpha); }
// Height-correlated G2, symmetric in its arguments (reciprocity), never below G1(wo) G1(wi).
inline float ggx_g2(const Vec3& wo, const Vec3& wi, float alpha) { return ggx_g2_of(wo.z, wi.z, alpha); }

// A microfacet normal from the distribution of normals visible from wo (wo.z > 0), density
// G1(wo) max(0, wo.m) D(m) / wo.z: Heitz 2018, "Sampling the GGX Distribution of Visible
// Normals", JCGT 7(4), listing 1 (isotropic: alpha_x = alpha_y).
inline Vec3 sample_ggx_vndf(const Vec3& wo, float alpha, Vec2 u) {
    // Stretch the view so the ellipsoid of normals becomes the unit hemisphere.
    Vec3 vh = normalize(Vec3{alpha * wo.x, alpha * wo.y, wo.z});
    // An orthonormal basis around vh (T1 = (1, 0, 0) at normal view).
    float len2 = vh.x * vh.x + vh.y * vh.y;
    Vec3 t1 = len2 > 0.0f ? Vec3{-vh.y, vh.x, 0.0f} / std::sqrt(len2) : Vec3{1, 0, 0};
    Vec3 t2 = cross(vh, t1);
    // A uniform disk point, squashed onto the part of the disk that projects onto visible normals.
    float r = std::sqrt(u.x);
    float phi = 2.0f * kPi * u.y;
    float p1 = r * std::cos(phi);
    float p2 = r * std::sin(phi);
    float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * safe_sqrt(1.0f - p1 * p1) + s * p2;
    Vec3 nh = t1 * p1 + t2 * p2 + vh * safe_sqrt(1.0f - p1 * p1 - p2 * p2);
    // Unstretch back to the ellipsoid configuration.
    return normalize(Vec3{alpha * nh.x, alpha * nh.y, std::max(1e-7f, nh.z)});
}
// The visible-normal density D_wo(m) = G1(wo) max(0, wo.m) D(m) / wo.z (Heitz 2018, eq. 1).
inline float ggx_vndf_pdf(const Vec3& wo, const Vec3& m, float alpha) {
    if (wo.z <= 0.0f) return 0.0f;
    return ggx_g1(wo, alpha) * std::max(0.0f, dot(wo, m)) * ggx_d(m, alpha) / wo.z;
}

// ---- Multiple importance sampling ---------------------------------------------------------

// Veach 1997, thesis eq. 9.13, beta = 2: weight of a sample from strategy f (nf samples, pdf
// f_pdf) against strategy g. 0 when both pdfs are 0; 1 when f_pdf is infinite (a delta).
inline float power_heuristic(int nf, float f_pdf, int ng, float g_pdf) {
    float f = nf * f_pdf, g = ng * g_pdf;
    if (std::isinf(f)) return 1.0f;
    float f2 = f * f, g2 = g * g;
    if (f2 + g2 <= 0.0f) return 0.0f;
    return f2 / (f2 + g2);
}

}  // namespace senca::trace
