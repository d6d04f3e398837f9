#include "gl/gpu_scene.h"

#include <cmath>

#include "gl/glsl_library.h"
#include "shading/lighting.h"
#include "shading/reflectance.h"

namespace senca::gl {

namespace {
GpuVec4 vec4_of(const Vec3& v, float w) { return {v.x, v.y, v.z, w}; }

GlslBsdf bsdf_code(ScatteringModel model) {
    switch (model) {
        case ScatteringModel::Auto:
        case ScatteringModel::Mirror:
        case ScatteringModel::Glass: return GlslBsdf::Classic;
        case ScatteringModel::Lambert: return GlslBsdf::Lambert;
        case ScatteringModel::OrenNayar: return GlslBsdf::OrenNayar;
        case ScatteringModel::Phong: return GlslBsdf::Phong;
        default: return GlslBsdf::Microfacet;  // conductor, plastic, metallic-roughness
    }
}
}  // namespace

GpuLight gpu_light(const Light& light) {
    GpuLight g;
    const float type = light.type == LightType::Directional ? 0.0f : light.type == LightType::Point ? 1.0f : 2.0f;
    g.position = vec4_of(light.position, type);
    g.direction = vec4_of(light.direction, -1.0f);
    g.ambient = vec4_of(light.ambient, 0);
    g.diffuse = vec4_of(light.diffuse, 0);
    g.specular = vec4_of(light.specular, 0);
    g.attenuation = {light.constant_attenuation, light.linear_attenuation, light.quadratic_attenuation,
                     std::cos(radians(light.cutoff_degrees))};
    const bool is_spot = light.type == LightType::Spot && light.cutoff_degrees < 180.0f;
    const PenumbraRamp ramp = penumbra_ramp(light);
    g.spot = {light.exponent, is_spot ? (light.has_penumbra() ? 2.0f : 1.0f) : 0.0f, ramp.scale, ramp.offset};
    return g;
}

GpuMaterial gpu_material(const Material& m) {
    GpuMaterial g;
    const MicrofacetParameters mf = microfacet_parameters(m);
    const OrenNayarCoefficients on = oren_nayar_coefficients(m.roughness);
    g.ambient = vec4_of(m.ambient, m.shininess);
    g.diffuse = vec4_of(m.diffuse, float(bsdf_code(m.bsdf)));
    g.specular = vec4_of(m.specular, mf.alpha);
    g.emission = vec4_of(m.emission, m.roughness);
    g.coat_f0 = vec4_of(mf.coat_f0, on.a);
    g.base = vec4_of(mf.base, on.b);
    const Color rho = reflectivity_of(m);
    const bool reflects = rho.x > 0 || rho.y > 0 || rho.z > 0 || m.textures.reflectivity;
    g.reflectivity = vec4_of(rho, m.reflection_roughness);
    const float mode = !reflects                                     ? 0.0f
                       : m.reflection_mode == ReflectionMode::Mix    ? 1.0f
                       : m.reflection_mode == ReflectionMode::Add    ? 2.0f
                                                                     : 3.0f;
    const float kind = m.bsdf == ScatteringModel::Conductor           ? 0.0f
                       : m.bsdf == ScatteringModel::MetallicRoughness ? 1.0f
                                                                      : 2.0f;
    g.reflection = {mode, m.fresnel ? 1.0f : 0.0f, kind, m.metallic};
    return g;
}

std::vector<GpuLight> gpu_lights(const Scene& scene) {
    std::vector<GpuLight> lights;
    for (const Light& l : scene.lights) lights.push_back(gpu_light(l));
    return lights;
}

std::vector<GpuMaterial> gpu_materials(const Scene& scene) {
    std::vector<GpuMaterial> materials;
    for (const Material& m : scene.materials) materials.push_back(gpu_material(m));
    return materials;
}

}  // namespace senca::gl
