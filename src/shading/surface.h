// The material at one point of a surface: where the lighting model (raster) and the BSDFs
// (trace) get their parameters, so that textures mean the same in both backends.
#pragma once

#include "scene/material.h"
#include "texture/lookup.h"

namespace senca {

// The material's constants with every textured parameter (Material::textures) replaced by its
// node's value at the point: colours as evaluated, shininess, roughness and metallic as the mean
// of the node's channels, clamped to their ranges (roughness and metallic [0, 1], shininess >= 0).
Material material_at(const Material& material, const ShadingPoint& point);

}  // namespace senca
