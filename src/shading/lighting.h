// The lighting model of the notes (and of OpenGL's fixed-function pipeline), in one place.
//
// Per RGB channel, for a surface point with unit normal n, unit view vector v and lights i:
//
//   I = p_e + p_a G_a + sum_i att_i spot_i ( I_sa,i p_a + I_sd,i p_d max(0, n.l_i) + I_sp,i p_s spec_i )
//
//   spec_i = max(0, r_i.v)^f   (Phong; r_i = 2 (n.l_i) n - l_i, the mirror direction of l_i)
//          = max(0, n.h_i)^f   (Blinn; h_i = normalize(l_i + v), what OpenGL computes)
//   and spec_i = 0 where n.l_i <= 0 (a light behind the surface makes no highlight; OpenGL's f_i).
//   att_i  = 1 / (k_c + k_l d + k_q d^2) for point and spot lights, 1 for directional ones.
//   spot_i = max(0, -l_i.s_i)^exponent inside the cone (-l_i.s_i >= cos cutoff), 0 outside,
//            1 for a light that is not a spot;
//            with a penumbra (an inner cone) also times t^2, t = clamp((c - cos outer) / (cos inner - cos outer)),
//            c = -l_i.s_i: glTF KHR_lights_punctual's smooth angular attenuation, 1 inside the inner cone.
//
// That is the classic model, a material's bsdf = "auto". The other models (Material::bsdf:
// Lambert, energy-conserving Phong, Oren-Nayar, GGX conductor, plastic, glTF metallic-roughness)
// replace the diffuse and specular parts by pi f(v, l_i) I_sd,i / I_sp,i max(0, n.l_i), with the
// BRDF f of shading/reflectance.h, the same formulas the path tracer's BSDFs evaluate.
//
// Flat, Gouraud and Phong shading differ only in where the rasterizer calls evaluate().
#pragma once

#include <vector>

#include "core/color.h"
#include "scene/scene.h"
#include "shading/lanes.h"

namespace senca {

// The four parts of the notes' "ambientna + difuzna + zrcalna" slide, plus emission.
struct LightingTerms {
    Color emission;  // p_e
    Color ambient;   // p_a G_a + sum_i att_i spot_i I_sa,i p_a
    Color diffuse;   // sum_i att_i spot_i I_sd,i p_d max(0, n.l_i)
    Color specular;  // sum_i att_i spot_i I_sp,i p_s spec_i
    Color sum() const { return emission + ambient + diffuse + specular; }
};

// The same four terms for F = float or for kLanes points at once (F = FloatLanes).
template <class F>
struct LightingTermsOf {
    Vec3Of<F> emission, ambient, diffuse, specular;
};

// Lane i of a batch, as the scalar terms.
inline LightingTerms lane(const LightingTermsOf<FloatLanes>& t, int i) {
    auto at = [i](const Vec3Of<FloatLanes>& v) { return Vec3{v.x[i], v.y[i], v.z[i]}; };
    return {at(t.emission), at(t.ambient), at(t.diffuse), at(t.specular)};
}

class LightingModel {
public:
    // Lights and settings from the scene; the viewer from its camera.
    explicit LightingModel(const Scene& scene);
    LightingModel(const std::vector<Light>& lights, const ShadingSettings& settings, const Camera& camera);

    // The terms at world-space point p with unit normal n (the zero vector lights nothing but
    // ambient and emission). The normal is used as given: two-sided lighting flips it first.
    LightingTerms evaluate(const Vec3& p, const Vec3& n, const Material& material) const;
    // The same at kLanes points with one material (unit normals, or zero).
    LightingTermsOf<FloatLanes> evaluate(const Vec3Of<FloatLanes>& p, const Vec3Of<FloatLanes>& n,
                                         const Material& material) const;

    // The colour the pixel gets: the sum, clamped to [0, 1] in the classic mode.
    Color shade(const Vec3& p, const Vec3& n, const Material& material) const { return finish(evaluate(p, n, material)); }
    Color finish(const LightingTerms& terms) const { return clamp_ ? clamp01(terms.sum()) : terms.sum(); }
    bool clamps() const { return clamp_; }

private:
    // The lighting equation, written once for both.
    template <class F>
    LightingTermsOf<F> evaluate_of(const Vec3Of<F>& p, const Vec3Of<F>& n, const Material& material) const;

    struct PreparedLight {
        Light light;
        float cos_cutoff;  // the cone test's threshold; only for spots
        bool is_spot;
        // The penumbra's ramp t = c * penumbra_scale + penumbra_offset (scale 0, offset 1: none).
        float penumbra_scale, penumbra_offset;
    };
    std::vector<PreparedLight> lights_;
    Color global_ambient_;
    SpecularModel specular_;
    bool local_viewer_;
    bool clamp_;
    Vec3 eye_;            // the viewer, for a local viewer
    Vec3 toward_viewer_;  // v for a viewer at infinity: eye space +z, in world space
};

// Distance attenuation 1 / (k_c + k_l d + k_q d^2) (OpenGL 2.1 spec, eq. 2.5's att_i).
float attenuation(const Light& light, float distance);

// The spotlight factor for unit vector l from the surface toward the light.
float spot_factor(const Light& light, float cos_cutoff, const Vec3& l);

// The penumbra's linear ramp in c = cos(angle to the axis): t = c * scale + offset, 1 at the inner
// cone and 0 at the outer one ({0, 1}: a light without a penumbra).
struct PenumbraRamp {
    float scale, offset;
};
PenumbraRamp penumbra_ramp(const Light& light);

}  // namespace senca
