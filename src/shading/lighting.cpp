#include "shading/lighting.h"

namespace senca {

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

LightingTerms LightingModel::evaluate(const Vec3& p, const Vec3& n, const Material& m) const {
    LightingTerms t;
    t.emission = m.emission;
    t.ambient = m.ambient * global_ambient_;
    Vec3 v = local_viewer_ ? normalize(eye_ - p) : toward_viewer_;

    for (const PreparedLight& prepared : lights_) {
        const Light& light = prepared.light;
        Vec3 l;  // unit vector from the surface toward the light
        float att = 1.0f;
        if (light.type == LightType::Directional) {
            l = -light.direction;
        } else {
            Vec3 to_light = light.position - p;
            float d = length(to_light);
            l = d > 0.0f ? to_light * (1.0f / d) : Vec3{};
            att = attenuation(light, d);
        }
        float spot = prepared.is_spot ? spot_factor(light, prepared.cos_cutoff, l) : 1.0f;
        float scale = att * spot;
        if (scale == 0.0f) continue;

        t.ambient += light.ambient * m.ambient * scale;

        float n_dot_l = dot(n, l);
        if (n_dot_l <= 0.0f) continue;  // Lambert's max(0, .) and OpenGL's f_i = 0
        t.diffuse += light.diffuse * m.diffuse * (scale * n_dot_l);

        float cos_spec;
        if (specular_ == SpecularModel::Blinn) {
            cos_spec = dot(n, normalize(l + v));
        } else {
            Vec3 r = n * (2.0f * n_dot_l) - l;
            cos_spec = dot(r, v);
        }
        float spec = power(std::max(0.0f, cos_spec), m.shininess);
        t.specular += light.specular * m.specular * (scale * spec);
    }
    return t;
}

}  // namespace senca
