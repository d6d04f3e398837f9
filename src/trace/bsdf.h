// BSDFs for the path tracer, built from senca's materials. Every BSDF works in a local
// shading frame whose z axis is the shading normal; wo (toward the viewer) and wi (toward
// the light) point away from the surface. f, pdf and sample agree: sample draws wi with
// density pdf(wo, wi) (solid angle) and returns f(wo, wi) with it.
//
// Conventions (src/trace/bsdf.cpp and sampling.h have the formulas and their sources):
// - The reflection models (all but Dielectric) are one-sided: f = pdf = 0 unless wo.z > 0 and
//   wi.z > 0, and sample() returns nullopt for wo.z <= 0 or when the drawn wi falls below the
//   surface (that probability mass is simply lost; f cos / pdf stays unbiased). The caller
//   flips the shading normal toward wo for two-sided surfaces.
// - Delta lobes (Mirror, Dielectric): f() and pdf() are 0 for every direction pair; sample()
//   sets delta, pdf = the probability of choosing that lobe, and f such that f |cos wi| / pdf
//   is the throughput: Mirror R (f = specular / cos wi, pdf 1); Dielectric reflection 1
//   (pdf F), refraction 1 / eta_rel^2 (pdf 1 - F), eta_rel = eta on the wi side / eta on the
//   wo side. That 1/eta_rel^2 is the radiance scaling across the boundary: the integrator
//   must not apply it again. Use |wi.z|: a refracted wi is below the surface.
// - Dielectric: eta = inside / outside; wo.z < 0 means wo is inside. Exact unpolarised
//   Fresnel, total internal reflection included (F = 1). Dielectric and Mirror are not tinted
//   except Mirror by specular.
// - GGX: alpha = clamp(roughness^2, 1e-3, 1); Smith height-correlated G2 (Heitz 2014 eq. 99);
//   Schlick F with F0 = specular; wi sampled from the visible normals (Heitz 2018).
// - Oren-Nayar: the qualitative model of Oren and Nayar 1994 (shading/reflectance.h), sampled
//   like Lambert (cosine-weighted); sigma = roughness.
// - Energy: Lambert albedo p_d; Phong's is at most p_d + p_s (exactly that at normal
//   incidence), so p_d + p_s <= 1 per channel conserves energy (not enforced: the caller may
//   scale). GGX single scattering loses energy at high roughness (no multiple scattering).
#pragma once

#include <optional>

#include "core/color.h"
#include "core/math.h"

namespace senca::trace {

struct BsdfSample {
    Color f;            // f(wo, wi); for a delta lobe, the weight so that f cos / pdf is the throughput
    Vec3 wi;            // sampled direction, local frame
    float pdf = 0;      // solid-angle density; for a delta lobe, the lobe's selection probability
    bool delta = false; // a specular (Dirac) lobe: not reachable by light sampling
};

enum class BsdfType { Lambert, OrenNayar, Phong, GgxConductor, GgxPlastic, Mirror, Dielectric };

// One BSDF, as plain data (no allocation per hit).
struct Bsdf {
    BsdfType type = BsdfType::Lambert;
    Color diffuse{0.8f, 0.8f, 0.8f};  // Lambert p_d, Phong p_d, plastic diffuse base
    Color specular{0, 0, 0};          // Phong p_s, conductor F0, plastic F0 (dielectric coat), mirror reflectance
    float exponent = 1;               // Phong shininess f
    float roughness = 0.5f;           // GGX alpha = roughness^2 (glTF's convention); Oren-Nayar sigma (radians)
    float eta = 1.5f;                 // dielectric: index of refraction inside / outside

    Color f(const Vec3& wo, const Vec3& wi) const;
    float pdf(const Vec3& wo, const Vec3& wi) const;
    // u2 and u1: independent uniform numbers in [0, 1) (two for the direction, one for the lobe).
    std::optional<BsdfSample> sample(const Vec3& wo, Vec2 u2, float u1) const;
    bool is_delta() const { return type == BsdfType::Mirror || type == BsdfType::Dielectric; }
};

}  // namespace senca::trace
