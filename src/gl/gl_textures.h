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

struct GlMaterialTextures {
    std::string key;     // the program's part of the cache key: equal keys, equal source
    // The node functions, `void senca_material_at(inout SencaMaterial, SencaShadingPoint)` and
    // `vec3 senca_perturbed_normal(SencaShadingPoint, vec3 n, vec3 tangent, float handedness,
    // vec3 dp_du, vec3 dp_dv)`.
    std::string source;
    std::vector<GlslImageBinding> images;
    std::vector<unsigned> textures;  // one GL texture per image, in unit order
    bool perturbs_normal = false;    // a normal or bump map: senca_perturbed_normal tilts the normal
    bool masked = false;             // an alpha mask: `bool senca_present(SencaShadingPoint)` says where the surface is
    ~GlMaterialTextures();
};

// Whether the material needs a program of its own: texture nodes (its parameters, normal and bump
// maps) or an alpha mask.
bool has_parameter_textures(const Material& material);

// The GLSL and the uploaded images of a textured material (the context must be current).
// Throws RenderError naming the material when its graph cannot be written as GLSL.
std::unique_ptr<GlMaterialTextures> make_material_textures(const Material& material);

// The same without a context: the GLSL and the image bindings, nothing uploaded (textures empty).
std::unique_ptr<GlMaterialTextures> material_glsl(const Material& material);

// Binds a material's images to their units.
void bind_material_textures(const GlMaterialTextures& textures);

}  // namespace senca::gl
