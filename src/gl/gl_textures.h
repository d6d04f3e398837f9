// Textured materials in the GL backend: a material's parameter nodes (Material::textures) as
// GLSL (texture/glsl_emitter.h: one function per node kind, composed per material), the
// function that sets the material's parameters at a point from them, the twin of
// shading/surface.h material_at, and the images the program samples, uploaded with their mip
// pyramids. Materials whose graphs are equal share a program (their key).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "scene/material.h"
#include "texture/glsl_emitter.h"

namespace senca::gl {

// The first texture unit of a material's images (below: the shadow maps, the environment).
inline constexpr int kFirstMaterialImageUnit = 16;

struct MaterialTextures {
    std::string key;     // the program's part of the cache key: equal keys, equal source
    std::string source;  // the node functions and `void senca_material_at(inout SencaMaterial, SencaShadingPoint)`
    std::vector<GlslImageBinding> images;
    std::vector<unsigned> textures;  // one GL texture per image, in unit order
    ~MaterialTextures();
};

// Whether the GL backend draws this material's textures (its parameter nodes; normal, bump and
// opacity maps are not drawn yet).
bool has_parameter_textures(const Material& material);

// The GLSL and the uploaded images of a textured material (the context must be current).
// Throws RenderError naming the material when its graph cannot be written as GLSL.
std::unique_ptr<MaterialTextures> make_material_textures(const Material& material);

// Binds a material's images to their units.
void bind_material_textures(const MaterialTextures& textures);

}  // namespace senca::gl
