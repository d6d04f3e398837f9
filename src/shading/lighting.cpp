#include "shading/lighting.h"
#include "shading/lighting_lanes.h"
#include "shading/environment_map.h"
#include "shading/reflectance.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace senca {

namespace {

// An RGB colour times a factor per lane.
template <class F>
Vec3Of<F> times(const Color& c, F s) {
    return {c.x * s, c.y * s, c.z * s};
}
template <class F>
Vec3Of<F> splat3(const Vec3& v, F like) {
    return {splat(v.x, like), splat(v.y, like), splat(v.z, like)};
}
template <class F>
void add_to(Vec3Of<F>& a, const Vec3Of<F>& b) {
    a = a + b;
}
Vec3 to_vec3(const Vec3Of<float>& v) { return {v.x, v.y, v.z}; }

// The visible share of a light at one point or at each lane's point (lanes not in `wanted` are
// not looked up: they receive no direct light anyway).
float visibility_of(const LightVisibility& v, size_t light, const Vec3Of<float>& p, const Vec3Of<float>& n, bool) {
    return v.visibility(light, {p.x, p.y, p.z}, {n.x, n.y, n.z});
}
FloatLanes visibility_of(const LightVisibility& v, size_t light, const Vec3Of<FloatLanes>& p, const Vec3Of<FloatLanes>& n,
                         MaskLanes wanted) {
    FloatLanes result{};
    for (int i = 0; i < kLanes; ++i)
        if (wanted[i]) result[i] = v.visibility(light, {p.x[i], p.y[i], p.z[i]}, {n.x[i], n.y[i], n.z[i]});
    return result;
}

// The prefiltered environment along r, at one point or at each lane's (looked up lane by lane).
Vec3Of<float> environment_along(const EnvironmentMap& environment, const Vec3Of<float>& r, float roughness) {
    const Color c = environment.prefiltered({r.x, r.y, r.z}, roughness);
    return {c.x, c.y, c.z};
}
Vec3Of<FloatLanes> environment_along(const EnvironmentMap& environment, const Vec3Of<FloatLanes>& r, float roughness) {
    Vec3Of<FloatLanes> e{};
    for (int i = 0; i < kLanes; ++i) {
        const Color c = environment.prefiltered({r.x[i], r.y[i], r.z[i]}, roughness);
        e.x[i] = c.x, e.y[i] = c.y, e.z[i] = c.z;
    }
    return e;
}

template <class F>
Vec3Of<F> product(const Vec3Of<F>& a, const Vec3Of<F>& b) {
    return {a.x * b.x, a.y * b.y, a.z * b.z};
}

}  // namespace

Color reflectivity_of(const Material& m) {
    const bool black = !(m.reflectivity.x > 0 || m.reflectivity.y > 0 || m.reflectivity.z > 0);
    if (black && m.bsdf == ScatteringModel::Mirror && !m.textures.reflectivity) return m.specular;
    return m.reflectivity;
}

// The light factors, written once for one float and for lanes (F = FloatLanes): the public
// functions below (the path tracer's) and the lighting equation call these.
namespace {

// 1 / (k_c + k_l d + k_q d^2) of a point or spot light at distance d.
template <class F>
F distance_attenuation(const Light& light, F d) {
    return 1.0f / (light.constant_attenuation + light.linear_attenuation * d + light.quadratic_attenuation * d * d);
}

// A spot's factor at c = -l.s (the cosine of the angle to its axis): max(0, c)^exponent inside
// the cone (c >= cos_cutoff), 0 outside, times t^2 of the penumbra's ramp t = c scale + offset
// clamped to [0, 1] where the light has one.
template <class F>
F spot_cone(const Light& light, float cos_cutoff, float penumbra_scale, float penumbra_offset, F cos_angle) {
    const F zero = splat(0.0f, cos_angle), one = splat(1.0f, cos_angle);
    F spot = select(cos_angle >= cos_cutoff, power(max_of(cos_angle, zero), light.exponent), zero);
    if (light.has_penumbra()) {
        const F t = min_of(max_of(cos_angle * penumbra_scale + penumbra_offset, zero), one);
        spot = spot * (t * t);
    }
    return spot;
}

bool is_spot(const Light& light) { return light.type == LightType::Spot && light.cutoff_degrees < 180.0f; }

}  // namespace

float attenuation(const Light& light, float distance) {
    if (light.type == LightType::Directional) return 1.0f;
    return distance_attenuation(light, distance);
}

PenumbraRamp penumbra_ramp(const Light& light) {
    if (!light.has_penumbra()) return {0.0f, 1.0f};
    const float cos_outer = std::cos(radians(light.cutoff_degrees));
    const float cos_inner = std::cos(radians(light.inner_cutoff_degrees));
    // The loader keeps inner < outer; the floor guards a ramp of zero width as glTF's sample code does.
    const float scale = 1.0f / std::max(1e-4f, cos_inner - cos_outer);
    return {scale, -cos_outer * scale};
}

float spot_factor(const Light& light, float cos_cutoff, const Vec3& l) {
    if (!is_spot(light)) return 1.0f;
    const PenumbraRamp ramp = penumbra_ramp(light);
    return spot_cone(light, cos_cutoff, ramp.scale, ramp.offset, -dot(l, light.direction));
}

LightingModel::LightingModel(const Scene& scene, const LightVisibility* visibility, const EnvironmentMap* environment,
                             MaterialEnvironments material_environments)
    : LightingModel(scene.lights, scene.shading, scene.camera, visibility, environment, std::move(material_environments)) {}

LightingModel::LightingModel(const std::vector<Light>& lights, const ShadingSettings& settings, const Camera& camera,
                             const LightVisibility* visibility, const EnvironmentMap* environment,
                             MaterialEnvironments material_environments)
    : visibility_(visibility),
      global_ambient_(settings.global_ambient),
      specular_(settings.specular),
      local_viewer_(settings.local_viewer),
      clamp_(settings.clamp),
      eye_(camera.position),
      toward_viewer_(-camera.forward()),
      environment_(environment),
      material_environments_(std::move(material_environments)),
      orthographic_(camera.projection == Projection::Orthographic) {
    for (const Light& light : lights) {
        const PenumbraRamp ramp = penumbra_ramp(light);
        lights_.push_back({light, std::cos(radians(light.cutoff_degrees)), is_spot(light), ramp.scale, ramp.offset});
    }
}

template <class F>
LightingTermsOf<F> LightingModel::evaluate_of(const Vec3Of<F>& p, const Vec3Of<F>& n, const Material& m) const {
    const F zero = splat(0.0f, p.x), one = splat(1.0f, p.x);
    LightingTermsOf<F> t;
    t.emission = splat3(m.emission, zero);
    t.ambient = splat3(m.ambient * global_ambient_, zero);
    t.diffuse = t.specular = t.reflection = splat3(Vec3{}, zero);
    const Vec3Of<F> v = local_viewer_ ? normalize(splat3(eye_, zero) - p) : splat3(toward_viewer_, zero);

    // The BRDF models' parameters (reflectance.h); unused by the classic model.
    const MicrofacetParameters mf = microfacet_parameters(m);
    const OrenNayarCoefficients on = oren_nayar_coefficients(m.roughness);

    for (size_t index = 0; index < lights_.size(); ++index) {
        const PreparedLight& prepared = lights_[index];
        const Light& light = prepared.light;
        Vec3Of<F> l;  // unit vector from the surface toward the light
        F att = one;
        if (light.type == LightType::Directional) {
            l = splat3(-light.direction, zero);
        } else {
            Vec3Of<F> to_light = splat3(light.position, zero) - p;
            F d = square_root(dot(to_light, to_light));
            l = to_light * select(d > 0.0f, 1.0f / d, zero);
            att = distance_attenuation(light, d);
        }
        F spot = one;
        if (prepared.is_spot) {
            const F cos_angle = -dot(l, splat3(light.direction, zero));  // from the light to the point, against the axis
            spot = spot_cone(light, prepared.cos_cutoff, prepared.penumbra_scale, prepared.penumbra_offset, cos_angle);
        }
        const F scale = att * spot;
        if (!any(scale != 0.0f)) continue;

        add_to(t.ambient, times(light.ambient * m.ambient, scale));

        const F n_dot_l = dot(n, l);
        Mask<F> lit = n_dot_l > 0.0f;  // Lambert's max(0, .) and OpenGL's f_i
        if (!any(lit)) continue;
        // Shadows scale the direct parts only: direct_scale = att spot visibility.
        F direct_scale = scale;
        if (visibility_ && visibility_->casts_shadows(index)) {
            const F visible = visibility_of(*visibility_, index, p, n, lit & (scale != 0.0f));
            lit = lit & (visible > 0.0f);
            if (!any(lit)) continue;
            direct_scale = scale * visible;
        }
        const F lit_scale = select(lit, direct_scale * n_dot_l, zero);  // att spot vis max(0, n.l)

        if (m.bsdf == ScatteringModel::Auto || m.bsdf == ScatteringModel::Mirror || m.bsdf == ScatteringModel::Glass) {
            // The classic model.
            add_to(t.diffuse, times(light.diffuse * m.diffuse, lit_scale));
            F cos_spec;
            if (specular_ == SpecularModel::Blinn) {
                cos_spec = dot(n, normalize(l + v));
            } else {
                Vec3Of<F> r = n * (2.0f * n_dot_l) - l;
                cos_spec = dot(r, v);
            }
            F spec = power(max_of(cos_spec, zero), m.shininess);
            add_to(t.specular, times(light.specular * m.specular, select(lit, direct_scale * spec, zero)));
            continue;
        }

        // The BRDF models: pi f I att spot max(0, n.l) per term (material.h says why pi).
        // n.v is kept just above 0 so that normals interpolated past the silhouette stay lit.
        const F n_dot_v = max_of(dot(n, v), splat(1e-4f, zero));
        switch (m.bsdf) {
            case ScatteringModel::Lambert:
                add_to(t.diffuse, times(light.diffuse * m.diffuse, lit_scale));
                break;
            case ScatteringModel::OrenNayar: {
                const F factor = oren_nayar_factor_of(n_dot_l, n_dot_v, dot(l, v), on);
                add_to(t.diffuse, times(light.diffuse * m.diffuse, lit_scale * factor));
                break;
            }
            case ScatteringModel::Phong: {
                // Lafortune-Willems: pi (p_d / pi + p_s lobe(r.v)).
                add_to(t.diffuse, times(light.diffuse * m.diffuse, lit_scale));
                const Vec3Of<F> r = n * (2.0f * n_dot_l) - l;
                const F lobe = kReflectancePi * phong_lobe_of(dot(r, v), m.shininess);
                add_to(t.specular, times(light.specular * m.specular, lit_scale * lobe));
                break;
            }
            default: {
                // A GGX coat over a Lambert base (reflectance.h): conductor, plastic, metallic-roughness.
                const Vec3Of<F> sum = l + v;
                const F sum_length = square_root(dot(sum, sum));
                const Vec3Of<F> h = sum * select(sum_length > 0.0f, 1.0f / sum_length, zero);
                const F n_dot_h = dot(n, h);
                const Vec3Of<F> nxh{n.y * h.z - n.z * h.y, n.z * h.x - n.x * h.z, n.x * h.y - n.y * h.x};
                const F d = select(n_dot_h > 0.0f, ggx_d_of(n_dot_h, dot(nxh, nxh), mf.alpha), zero);
                const F g2 = ggx_g2_of(n_dot_l, n_dot_v, mf.alpha);
                const F cos_oh = min_of(0.5f * sum_length, one);  // v.h = l.h = |l + v| / 2
                // pi F D G2 / (4 n.l n.v) times n.l, per channel of F = F0 + (1 - F0) w.
                const F w = schlick_weight_of(cos_oh);
                // (Lanes where n.l <= 0 would give 0 / 0: they are selected out.)
                const F common =
                    select(lit, lit_scale * (kReflectancePi * 0.25f) * d * g2 / (n_dot_l * n_dot_v), zero);
                const Color f0 = mf.coat_f0;
                const Vec3Of<F> fresnel{f0.x + (1.0f - f0.x) * w, f0.y + (1.0f - f0.y) * w, f0.z + (1.0f - f0.z) * w};
                const Color is = light.specular;
                add_to(t.specular, Vec3Of<F>{fresnel.x * (is.x * common), fresnel.y * (is.y * common),
                                             fresnel.z * (is.z * common)});
                if (mf.base.x > 0 || mf.base.y > 0 || mf.base.z > 0) {
                    // base (1 - F(n.l)) (1 - F(n.v)), the smaller cosine first as the path tracer does.
                    const F w_lo = schlick_weight_of(min_of(n_dot_l, n_dot_v));
                    const F w_hi = schlick_weight_of(max_of(n_dot_l, n_dot_v));
                    auto transmitted = [&](float c) { return (1.0f - (c + (1.0f - c) * w_lo)) * (1.0f - (c + (1.0f - c) * w_hi)); };
                    const Color base = light.diffuse * mf.base;
                    add_to(t.diffuse, Vec3Of<F>{transmitted(f0.x) * (base.x * lit_scale),
                                                transmitted(f0.y) * (base.y * lit_scale),
                                                transmitted(f0.z) * (base.z * lit_scale)});
                }
                break;
            }
        }
    }
    reflect_environment(t, p, n, m);
    return t;
}

const EnvironmentMap* LightingModel::environment_of(const Material& m) const {
    if (m.reflection_environment)
        for (const auto& [own, map] : material_environments_)
            if (own == m.reflection_environment.get()) return map;
    return environment_;
}

template <class F>
void LightingModel::reflect_environment(LightingTermsOf<F>& t, const Vec3Of<F>& p, const Vec3Of<F>& n,
                                        const Material& m) const {
    const Color rho = reflectivity_of(m);
    const EnvironmentMap* environment = environment_of(m);
    if (!environment || !(rho.x > 0 || rho.y > 0 || rho.z > 0)) return;
    const F zero = splat(0.0f, p.x), one = splat(1.0f, p.x);
    // The true direction to the eye, and the mirror direction r = 2 (n.v) n - v of the ray.
    const Vec3Of<F> v = orthographic_ ? splat3(toward_viewer_, zero) : normalize(splat3(eye_, zero) - p);
    const F n_dot_v = dot(n, v);
    const Vec3Of<F> r = n * (2.0f * n_dot_v) - v;
    const Vec3Of<F> e = environment_along(*environment, r, m.reflection_roughness);
    // The weight w per channel: rho, or Schlick's F with F0 = rho; none where the normal is zero.
    const F has_normal = select(dot(n, n) > 0.0f, one, zero);
    Vec3Of<F> w;
    if (m.fresnel) {
        const F s = schlick_weight_of(n_dot_v);
        w = {(rho.x + (1.0f - rho.x) * s) * has_normal, (rho.y + (1.0f - rho.y) * s) * has_normal,
             (rho.z + (1.0f - rho.z) * s) * has_normal};
    } else {
        w = times(rho, has_normal);
    }
    if (m.reflection_mode == ReflectionMode::Add) {
        t.reflection = product(e, w);
        return;
    }
    const Vec3Of<F> local = t.emission + t.ambient + t.diffuse + t.specular;
    t.reflection = m.reflection_mode == ReflectionMode::Mix ? product(e, w) : product(local, product(e, w));
    const Vec3Of<F> keep{one - w.x, one - w.y, one - w.z};
    t.emission = product(t.emission, keep);
    t.ambient = product(t.ambient, keep);
    t.diffuse = product(t.diffuse, keep);
    t.specular = product(t.specular, keep);
}

LightingTerms LightingModel::evaluate(const Vec3& p, const Vec3& n, const Material& m) const {
    LightingTermsOf<float> t = evaluate_of<float>({p.x, p.y, p.z}, {n.x, n.y, n.z}, m);
    return {to_vec3(t.emission), to_vec3(t.ambient), to_vec3(t.diffuse), to_vec3(t.specular), to_vec3(t.reflection)};
}

LightingTermsOf<FloatLanes> LightingLanes::evaluate(const LightingModel& model, const Vec3Of<FloatLanes>& p,
                                                   const Vec3Of<FloatLanes>& n, const Material& m) {
    return model.evaluate_of<FloatLanes>(p, n, m);
}

}  // namespace senca
