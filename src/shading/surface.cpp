#include "shading/surface.h"

#include <algorithm>

#include "texture/node.h"

namespace senca {

Material material_at(const Material& material, const ShadingPoint& point) {
    Material m = material;
    const MaterialTextures& t = material.textures;
    if (t.ambient) m.ambient = t.ambient->evaluate(point);
    if (t.diffuse) m.diffuse = t.diffuse->evaluate(point);
    if (t.specular) m.specular = t.specular->evaluate(point);
    if (t.emission) m.emission = t.emission->evaluate(point);
    if (t.shininess) m.shininess = std::max(0.0f, t.shininess->evaluate_scalar(point));
    if (t.roughness) m.roughness = std::clamp(t.roughness->evaluate_scalar(point), 0.0f, 1.0f);
    if (t.metallic) m.metallic = std::clamp(t.metallic->evaluate_scalar(point), 0.0f, 1.0f);
    return m;
}

}  // namespace senca
