// The lighting model of the notes (and of OpenGL's fixed-function pipeline), in one place.
//
// Per RGB channel, for a surface point with unit normal n, unit view vector v and lights i:
//
//   I = p_e + p_a G_a + sum_i att_i spot_i ( I_sa,i p_a + vis_i ( I_sd,i p_d max(0, n.l_i) + I_sp,i p_s spec_i ) )
//
//   spec_i = max(0, r_i.v)^f   (Phong; r_i = 2 (n.l_i) n - l_i, the mirror direction of l_i)
//          = max(0, n.h_i)^f   (Blinn; h_i = normalize(l_i + v), what OpenGL computes)
//   and spec_i = 0 where n.l_i <= 0 (a light behind the surface makes no highlight; OpenGL's f_i).
//   vis_i  = the share of light i that reaches the point (shadows; 1 without a LightVisibility).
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
// Environment reflection (with an EnvironmentMap, shading/environment_map.h), for a material of
// reflectivity rho not black: the local colour L = the sum above meets the environment's
// radiance E seen in the mirror direction,
//
//   E   = env_prefiltered(r, reflection_roughness)    r = 2 (n.v_e) n - v_e, the mirror direction
//                                                     (the environment's intensity included)
//   w   = rho, or with fresnel = true Schlick's rho + (1 - rho)(1 - max(0, n.v_e))^5 (F0 = rho)
//   I   = L (1 - w) + E w        reflection_mode = "mix"
//       = L + E w                "add" (the MTL spec's illum 3: Ks times the reflection)
//       = L (1 - w) + L E w      "multiply"                      (three.js's combine operations)
//
// per channel. v_e is the true direction to the eye (normalize(eye - p), or the view direction
// for an orthographic camera) whatever local_viewer says: a mirror shows what the camera ray
// meets, as OpenGL's GL_REFLECTION_MAP texture generation reflects the eye-space position
// (OpenGL 2.1 spec, section 2.11.4, "Generating Texture Coordinates"). A bsdf = "mirror"
// material with no reflectivity (black and no texture) reflects with rho = p_s, as the path
// tracer's mirror does. The four terms are returned already weighted (times 1 - w, or 1 for
// "add") and the reflection is a fifth term, so the terms still add up to the colour. A zero
// normal reflects nothing. Without an EnvironmentMap nothing is reflected.
//
// Flat, Gouraud and Phong shading differ only in where the rasterizer calls evaluate(): per
// vertex, per triangle or per sample, each through the one shading step of raster/shade.h.
#pragma once

#include <utility>
#include <vector>

#include "core/color.h"
#include "scene/scene.h"

namespace senca {

class EnvironmentMap;  // shading/environment_map.h

// The maps of materials that mirror their own environment (Material::reflection_environment):
// each such Environment with the EnvironmentMap made of it, used in place of the scene's.
using MaterialEnvironments = std::vector<std::pair<const Environment*, const EnvironmentMap*>>;

// The four parts of the notes' "ambientna + difuzna + zrcalna" slide, plus emission, and the
// reflected environment. Where a material reflects, the four are the local parts as the pixel
// shows them (times the local weight, 1 - w in "mix" and "multiply").
struct LightingTerms {
    Color emission;    // p_e
    Color ambient;     // p_a G_a + sum_i att_i spot_i I_sa,i p_a
    Color diffuse;     // sum_i att_i spot_i I_sd,i p_d max(0, n.l_i)
    Color specular;    // sum_i att_i spot_i I_sp,i p_s spec_i
    Color reflection{};  // E w ("mix", "add") or L E w ("multiply"); 0 where nothing is mirrored
    Color sum() const { return emission + ambient + diffuse + specular + reflection; }
};

// The lighting equation is written once for one point and for a SIMD register's worth of points
// (shading/lighting_lanes.h, the rasterizer's: types whose width depends on the build's target
// stay out of this header, so its surface is the same whatever the flags).
template <class F>
struct Vec3Of;
template <class F>
struct LightingTermsOf;

// How much of light i reaches a point: 1 lit, 0 in its shadow, between them at a soft shadow edge.
// A shadowed point keeps the light's ambient part (ambient light is not blocked) and loses its
// diffuse and specular parts in that proportion. The rasterizer's shadow maps answer this
// (raster/shadow_maps.h); without an answer every point sees every light.
class LightVisibility {
public:
    virtual ~LightVisibility() = default;
    // False: light i is not tested (it casts no shadows) and is fully visible everywhere.
    virtual bool casts_shadows(size_t light) const = 0;
    // The visible share of light i at world point p with unit normal n (the surface's side
    // facing the viewer, as given to evaluate).
    virtual float visibility(size_t light, const Vec3& p, const Vec3& n) const = 0;
};

class LightingModel {
public:
    // Lights and settings from the scene; the viewer from its camera. A visibility and an
    // environment (what reflective materials mirror), if given, must outlive the model, as must
    // the maps of materials with their own environment (a material whose environment is not in
    // the table mirrors the scene's).
    explicit LightingModel(const Scene& scene, const LightVisibility* visibility = nullptr,
                           const EnvironmentMap* environment = nullptr, MaterialEnvironments material_environments = {});
    LightingModel(const std::vector<Light>& lights, const ShadingSettings& settings, const Camera& camera,
                  const LightVisibility* visibility = nullptr, const EnvironmentMap* environment = nullptr,
                  MaterialEnvironments material_environments = {});

    // The terms at world-space point p with unit normal n (the zero vector lights nothing but
    // ambient and emission). The normal is used as given: two-sided lighting flips it first.
    LightingTerms evaluate(const Vec3& p, const Vec3& n, const Material& material) const;

    // The colour the pixel gets: the sum, clamped to [0, 1] in the classic mode.
    Color shade(const Vec3& p, const Vec3& n, const Material& material) const { return finish(evaluate(p, n, material)); }
    Color finish(const LightingTerms& terms) const { return clamp_ ? clamp01(terms.sum()) : terms.sum(); }
    bool clamps() const { return clamp_; }

private:
    friend struct LightingLanes;  // shading/lighting_lanes.h
    // The lighting equation, written once for both.
    template <class F>
    LightingTermsOf<F> evaluate_of(const Vec3Of<F>& p, const Vec3Of<F>& n, const Material& material) const;
    // The environment reflection joined to the local terms t (see the header comment).
    template <class F>
    void reflect_environment(LightingTermsOf<F>& t, const Vec3Of<F>& p, const Vec3Of<F>& n, const Material& m) const;

    struct PreparedLight {
        Light light;
        float cos_cutoff;  // the cone test's threshold; only for spots
        bool is_spot;
        // The penumbra's ramp t = c * penumbra_scale + penumbra_offset (scale 0, offset 1: none).
        float penumbra_scale, penumbra_offset;
    };
    std::vector<PreparedLight> lights_;
    const LightVisibility* visibility_;
    Color global_ambient_;
    SpecularModel specular_;
    bool local_viewer_;
    bool clamp_;
    Vec3 eye_;            // the viewer, for a local viewer
    Vec3 toward_viewer_;  // v for a viewer at infinity: eye space +z, in world space
    const EnvironmentMap* environment_;
    MaterialEnvironments material_environments_;
    // The map material m mirrors: its own environment's, else the scene's.
    const EnvironmentMap* environment_of(const Material& m) const;
    bool orthographic_;  // the camera's: the reflected view vector is toward_viewer_ everywhere
};

// The colour a material mirrors the environment with (rho above): its reflectivity, or for a
// mirror given none, its specular colour.
Color reflectivity_of(const Material& material);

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
