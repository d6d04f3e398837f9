#include "shading/lighting.h"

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

}  // namespace

float attenuation(const Light& light, float distance) {
    if (light.type == LightType::Directional) return 1.0f;
    return 1.0f / (light.constant_attenuation + light.linear_attenuation * distance +
                   light.quadratic_attenuation * distance * distance);
}

float spot_factor(const Light& light, float cos_cutoff, const Vec3& l) {
    if (light.type != LightType::Spot || light.cutoff_degrees >= 180.0f) return 1.0f;
    float cos_angle = dot(-l, light.direction);  // -l is the direction from the light to the point
    if (cos_angle < cos_cutoff) return 0.0f;     // outside the cone
    return power(std::max(0.0f, cos_angle), light.exponent);
}

LightingModel::LightingModel(const Scene& scene) : LightingModel(scene.lights, scene.shading, scene.camera) {}

LightingModel::LightingModel(const std::vector<Light>& lights, const ShadingSettings& settings, const Camera& camera)
    : global_ambient_(settings.global_ambient),
      specular_(settings.specular),
      local_viewer_(settings.local_viewer),
      clamp_(settings.clamp),
      eye_(camera.position),
      toward_viewer_(-camera.forward()) {
    for (const Light& light : lights) {
        bool is_spot = light.type == LightType::Spot && light.cutoff_degrees < 180.0f;
        lights_.push_back({light, std::cos(radians(light.cutoff_degrees)), is_spot});
    }
}

template <class F>
LightingTermsOf<F> LightingModel::evaluate_of(const Vec3Of<F>& p, const Vec3Of<F>& n, const Material& m) const {
    const F zero = splat(0.0f, p.x), one = splat(1.0f, p.x);
    LightingTermsOf<F> t;
    t.emission = splat3(m.emission, zero);
    t.ambient = splat3(m.ambient * global_ambient_, zero);
    t.diffuse = t.specular = splat3(Vec3{}, zero);
    const Vec3Of<F> v = local_viewer_ ? normalize(splat3(eye_, zero) - p) : splat3(toward_viewer_, zero);

    for (const PreparedLight& prepared : lights_) {
        const Light& light = prepared.light;
        Vec3Of<F> l;  // unit vector from the surface toward the light
        F att = one;
        if (light.type == LightType::Directional) {
            l = splat3(-light.direction, zero);
        } else {
            Vec3Of<F> to_light = splat3(light.position, zero) - p;
            F d = square_root(dot(to_light, to_light));
            l = to_light * select(d > 0.0f, 1.0f / d, zero);
            att = 1.0f / (light.constant_attenuation + light.linear_attenuation * d + light.quadratic_attenuation * d * d);
        }
        F spot = one;
        if (prepared.is_spot) {
            F cos_angle = -dot(l, splat3(light.direction, zero));  // from the light to the point, against the axis
            spot = select(cos_angle >= prepared.cos_cutoff, power(max_of(cos_angle, zero), light.exponent), zero);
        }
        const F scale = att * spot;
        if (!any(scale != 0.0f)) continue;

        add_to(t.ambient, times(light.ambient * m.ambient, scale));

        const F n_dot_l = dot(n, l);
        const Mask<F> lit = n_dot_l > 0.0f;  // Lambert's max(0, .) and OpenGL's f_i
        if (!any(lit)) continue;
        add_to(t.diffuse, times(light.diffuse * m.diffuse, select(lit, scale * n_dot_l, zero)));

        F cos_spec;
        if (specular_ == SpecularModel::Blinn) {
            cos_spec = dot(n, normalize(l + v));
        } else {
            Vec3Of<F> r = n * (2.0f * n_dot_l) - l;
            cos_spec = dot(r, v);
        }
        F spec = power(max_of(cos_spec, zero), m.shininess);
        add_to(t.specular, times(light.specular * m.specular, select(lit, scale * spec, zero)));
    }
    return t;
}

LightingTerms LightingModel::evaluate(const Vec3& p, const Vec3& n, const Material& m) const {
    LightingTermsOf<float> t = evaluate_of<float>({p.x, p.y, p.z}, {n.x, n.y, n.z}, m);
    return {to_vec3(t.emission), to_vec3(t.ambient), to_vec3(t.diffuse), to_vec3(t.specular)};
}

LightingTermsOf<FloatLanes> LightingModel::evaluate(const Vec3Of<FloatLanes>& p, const Vec3Of<FloatLanes>& n,
                                                    const Material& m) const {
    return evaluate_of<FloatLanes>(p, n, m);
}

}  // namespace senca
