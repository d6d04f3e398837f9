#include "shading/surface.h"

#include <algorithm>
#include <cmath>

#include "texture/node.h"

namespace senca {

void material_at(const Material& material, const ShadingPoint& point, Material& m) {
    const MaterialTextures& t = material.textures;
    if (t.ambient) m.ambient = evaluate_node(*t.ambient, point);
    if (t.diffuse) m.diffuse = evaluate_node(*t.diffuse, point);
    if (t.specular) m.specular = evaluate_node(*t.specular, point);
    if (t.emission) m.emission = evaluate_node(*t.emission, point);
    if (t.shininess) m.shininess = std::max(0.0f, evaluate_node_scalar(*t.shininess, point));
    if (t.roughness) m.roughness = std::clamp(evaluate_node_scalar(*t.roughness, point), 0.0f, 1.0f);
    if (t.metallic) m.metallic = std::clamp(evaluate_node_scalar(*t.metallic, point), 0.0f, 1.0f);
    if (t.reflectivity) m.reflectivity = clamp01(evaluate_node(*t.reflectivity, point));  // a share: [0, 1]
}

Material material_at(const Material& material, const ShadingPoint& point) {
    Material m = material;
    material_at(material, point, m);
    return m;
}

float alpha_at(const Material& material, const ShadingPoint& point) {
    return material.textures.opacity ? evaluate_node_scalar(*material.textures.opacity, point) : material.opacity;
}

bool surface_present(const Material& material, const ShadingPoint& point) {
    return !alpha_masked(material) || alpha_at(material, point) >= material.alpha_cutoff;
}

void position_derivatives(const Vec3& p0, const Vec3& p1, const Vec3& p2, Vec2 uv0, Vec2 uv1, Vec2 uv2, Vec3& dp_du,
                          Vec3& dp_dv) {
    // [e1 e2] = [dP/du dP/dv] [du1 du2; dv1 dv2], solved by the inverse of the 2x2 uv matrix.
    const Vec3 e1 = p1 - p0, e2 = p2 - p0;
    const float du1 = uv1.x - uv0.x, dv1 = uv1.y - uv0.y, du2 = uv2.x - uv0.x, dv2 = uv2.y - uv0.y;
    const float det = du1 * dv2 - du2 * dv1;
    if (!(std::abs(det) > 1e-20f) || !std::isfinite(det)) {
        dp_du = dp_dv = Vec3{};
        return;
    }
    const float inv = 1.0f / det;
    dp_du = (e1 * dv2 - e2 * dv1) * inv;
    dp_dv = (e2 * du1 - e1 * du2) * inv;
}

namespace {

float height_at(const MaterialTextures& t, const ShadingPoint& point) {
    return t.bump_scale * evaluate_node_scalar(*t.bump, point);
}

}  // namespace

Vec3 perturbed_normal(const Material& material, const ShadingPoint& point, const SurfaceFrame& frame) {
    const MaterialTextures& t = material.textures;
    Vec3 n = frame.normal;
    if (t.normal) {
        const Color c = evaluate_node(*t.normal, point);
        const Vec3 m{(2.0f * c.x - 1.0f) * t.normal_scale, (2.0f * c.y - 1.0f) * t.normal_scale, 2.0f * c.z - 1.0f};
        const Vec3 bitangent = cross(n, frame.tangent) * frame.handedness;
        const Vec3 mapped = frame.tangent * m.x + bitangent * m.y + n * m.z;
        if (length(mapped) > 0 && std::isfinite(length(mapped))) n = normalize(mapped);
    }
    if (t.bump) {
        const Vec3 area = cross(frame.dp_du, frame.dp_dv);
        const float area_length = length(area);
        if (area_length > 0 && std::isfinite(area_length)) {
            const TextureLookup& l = point.lookup;
            const float footprint = std::max({std::abs(l.duv_dx.x), std::abs(l.duv_dx.y), std::abs(l.duv_dy.x),
                                              std::abs(l.duv_dy.y)});
            const float step = std::max(1e-4f, footprint);
            auto shifted = [&](float du, float dv) {
                ShadingPoint p = point;
                p.lookup.uv = {l.uv.x + du, l.uv.y + dv};
                p.object_position = point.object_position + frame.dp_du * du + frame.dp_dv * dv;
                return p;
            };
            const float h_u = (height_at(t, shifted(step, 0)) - height_at(t, shifted(-step, 0))) / (2.0f * step);
            const float h_v = (height_at(t, shifted(0, step)) - height_at(t, shifted(0, -step))) / (2.0f * step);
            const float side = dot(area, n) < 0 ? -1.0f : 1.0f;
            const Vec3 d = (cross(n, frame.dp_dv) * h_u + cross(frame.dp_du, n) * h_v) * (side / area_length);
            const Vec3 bumped = n + d;
            if (length(bumped) > 0 && std::isfinite(length(bumped))) n = normalize(bumped);
        }
    }
    return n;
}

}  // namespace senca
