// The BSDFs of bsdf.h. Each reflection model is one-sided (wo.z > 0 and wi.z > 0, else 0);
// sample() returns f and pdf through f() and pdf() themselves, so the three always agree.
#include "trace/bsdf.h"

#include <algorithm>
#include <cmath>

#include "trace/sampling.h"

namespace senca::trace {

namespace {

bool same_upper_side(const Vec3& wo, const Vec3& wi) { return wo.z > 0.0f && wi.z > 0.0f; }

float phong_exponent(const Bsdf& b) { return std::max(0.0f, b.exponent); }

// Phong: probability of sampling the specular lobe, max(p_s) / (max(p_d) + max(p_s)): the lobes'
// albedos at normal incidence are p_d and p_s, so this follows where the energy goes.
float phong_specular_probability(const Bsdf& b) {
    float ws = std::max(0.0f, max_channel(b.specular));
    float wd = std::max(0.0f, max_channel(b.diffuse));
    return ws + wd > 0.0f ? ws / (ws + wd) : 0.0f;
}

// Phong's cos(alpha): wi against the mirror of wo, which equals wo against the mirror of wi
// bit for bit (the same three products), so f is exactly reciprocal.
float phong_cos_alpha(const Vec3& wo, const Vec3& wi) { return std::max(0.0f, dot(wi, reflect_local(wo))); }

// GGX reflection f = F(wo.h) D(h) G2(wo, wi) / (4 cos_o cos_i): Walter et al. 2007, eq. 20,
// with Heitz 2014's height-correlated G2. For unit wo, wi: wo.h = wi.h = |wo + wi| / 2, which
// is one expression of the sum and so reciprocal to the last bit.
Color ggx_specular(const Vec3& wo, const Vec3& wi, float alpha, const Color& f0) {
    Vec3 sum = wo + wi;
    Vec3 h = normalize(sum);
    if (h.z <= 0.0f) return {};
    float cos_oh = std::min(1.0f, 0.5f * length(sum));
    float value = ggx_d(h, alpha) * ggx_g2(wo, wi, alpha) / (4.0f * (wo.z * wi.z));
    return fresnel_schlick(f0, cos_oh) * value;
}

// The density of wi = reflect(wo, m) for m drawn from the visible normals: D_wo(m) / (4 wo.m)
// (Heitz 2018, eq. 17 with the reflection Jacobian 1 / (4 wo.m), Walter et al. 2007 eq. 14)
// = G1(wo) D(h) / (4 wo.z).
float ggx_reflection_pdf(const Vec3& wo, const Vec3& wi, float alpha) {
    Vec3 h = normalize(wo + wi);
    return ggx_g1(wo, alpha) * ggx_d(h, alpha) / (4.0f * wo.z);
}

// Plastic: probability of sampling the coat's specular lobe, the Fresnel weight at wo against
// the diffuse weight that survives it (both as max channel).
float plastic_specular_probability(const Bsdf& b, const Vec3& wo) {
    Color fo = fresnel_schlick(b.specular, wo.z);
    float ws = max_channel(fo);
    float wd = max_channel(b.diffuse * (Color(1.0f) - fo));
    return ws + wd > 0.0f ? ws / (ws + wd) : 0.5f;
}

}  // namespace

Color Bsdf::f(const Vec3& wo, const Vec3& wi) const {
    if (is_delta() || !same_upper_side(wo, wi)) return {};
    switch (type) {
        case BsdfType::Lambert:
            return diffuse * kInvPi;
        case BsdfType::OrenNayar:
            return diffuse * (kInvPi * oren_nayar_factor_of(wi.z, wo.z, dot(wi, wo), oren_nayar_coefficients(roughness)));
        case BsdfType::Phong: {
            // Lafortune and Willems 1994, eq. 6: p_d / pi + p_s (n + 2) / (2 pi) cos^n(alpha).
            float n = phong_exponent(*this);
            float lobe = phong_lobe_of(phong_cos_alpha(wo, wi), n);
            return diffuse * kInvPi + specular * lobe;
        }
        case BsdfType::GgxConductor:
            return ggx_specular(wo, wi, roughness_to_alpha(roughness), specular);
        case BsdfType::GgxPlastic: {
            // The coat reflects F(wo.h) of the light through the GGX lobe; light reaching the
            // base and leaving it is weighted by the Schlick transmittance at both ends:
            // f = F(wo.h) D G2 / (4 cos_o cos_i) + p_d / pi (1 - F(cos_o)) (1 - F(cos_i)).
            // The diffuse term is Shirley, Hu, Smits, Lafortune 1997 ("A Practitioners'
            // Assessment of Light Reflection Models", section 5.2) without its 21/20
            // renormalisation and with (1 - F0) at both ends; reciprocal, and unlike glTF 2.0's
            // (1 - F(v.h)) mix it does not exceed albedo 1 at grazing wo.
            Color spec = ggx_specular(wo, wi, roughness_to_alpha(roughness), specular);
            // Smaller cosine first: the same float operations for f(wo, wi) and f(wi, wo).
            float lo = std::min(wo.z, wi.z), hi = std::max(wo.z, wi.z);
            Color t = (Color(1.0f) - fresnel_schlick(specular, lo)) * (Color(1.0f) - fresnel_schlick(specular, hi));
            return spec + diffuse * t * kInvPi;
        }
        case BsdfType::Mirror:
        case BsdfType::Dielectric:
            break;
    }
    return {};
}

float Bsdf::pdf(const Vec3& wo, const Vec3& wi) const {
    if (is_delta() || !same_upper_side(wo, wi)) return 0.0f;
    switch (type) {
        case BsdfType::Lambert:
        case BsdfType::OrenNayar:
            return cosine_hemisphere_pdf(wi.z);
        case BsdfType::Phong: {
            float ps = phong_specular_probability(*this);
            return (1.0f - ps) * cosine_hemisphere_pdf(wi.z) +
                   ps * cosine_power_pdf(phong_cos_alpha(wo, wi), phong_exponent(*this));
        }
        case BsdfType::GgxConductor:
            return ggx_reflection_pdf(wo, wi, roughness_to_alpha(roughness));
        case BsdfType::GgxPlastic: {
            float ps = plastic_specular_probability(*this, wo);
            return (1.0f - ps) * cosine_hemisphere_pdf(wi.z) +
                   ps * ggx_reflection_pdf(wo, wi, roughness_to_alpha(roughness));
        }
        case BsdfType::Mirror:
        case BsdfType::Dielectric:
            break;
    }
    return 0.0f;
}

std::optional<BsdfSample> Bsdf::sample(const Vec3& wo, Vec2 u2, float u1) const {
    if (!(wo.z > 0.0f) && type != BsdfType::Dielectric) return std::nullopt;
    Vec3 wi;
    switch (type) {
        case BsdfType::Lambert:
        case BsdfType::OrenNayar:
            wi = sample_cosine_hemisphere(u2);
            break;
        case BsdfType::Phong:
            if (u1 < phong_specular_probability(*this)) {
                Vec3 local = sample_cosine_power(u2, phong_exponent(*this));
                wi = Frame::from_normal(reflect_local(wo)).to_world(local);
            } else {
                wi = sample_cosine_hemisphere(u2);
            }
            break;
        case BsdfType::GgxConductor:
            wi = reflect(wo, sample_ggx_vndf(wo, roughness_to_alpha(roughness), u2));
            break;
        case BsdfType::GgxPlastic:
            if (u1 < plastic_specular_probability(*this, wo)) {
                wi = reflect(wo, sample_ggx_vndf(wo, roughness_to_alpha(roughness), u2));
            } else {
                wi = sample_cosine_hemisphere(u2);
            }
            break;
        case BsdfType::Mirror: {
            // f = R / cos(wi), pdf = 1: the throughput f cos / pdf is the reflectance R.
            wi = reflect_local(wo);
            return BsdfSample{specular / wi.z, wi, 1.0f, true};
        }
        case BsdfType::Dielectric: {
            if (wo.z == 0.0f || !std::isfinite(wo.z)) return std::nullopt;
            float fr = fresnel_dielectric(wo.z, eta);
            if (u1 < fr) {
                // Reflection with probability F: f cos / pdf = F / F = 1.
                wi = reflect_local(wo);
                return BsdfSample{Color(fr / std::abs(wi.z)), wi, fr, true};
            }
            // Refraction with probability 1 - F. Radiance crossing into a medium of relative
            // index eta_t/eta_i is scaled by (eta_i/eta_t)^2 (Veach 1997, thesis eq. 5.14; PBRT
            // 4th ed. eq. 9.21): wi's side is the transmitted one, so the throughput toward wo
            // is (1 - F) / eta_rel^2 / (1 - F) = 1 / eta_rel^2, eta_rel = eta_wi_side / eta_wo_side.
            bool outside = wo.z > 0.0f;
            float eta_rel = outside ? eta : 1.0f / eta;
            Vec3 n{0.0f, 0.0f, outside ? 1.0f : -1.0f};
            if (!refract(wo, n, eta_rel, wi) || wi.z == 0.0f) return std::nullopt;
            float ft = (1.0f - fr) / (eta_rel * eta_rel) / std::abs(wi.z);
            return BsdfSample{Color(ft), wi, 1.0f - fr, true};
        }
    }
    float p = pdf(wo, wi);
    if (!(p > 0.0f) || !std::isfinite(p)) return std::nullopt;  // below the surface, or degenerate
    return BsdfSample{f(wo, wi), wi, p, false};
}

}  // namespace senca::trace
