#include "gl/gl_textures.h"

#include <epoxy/gl.h>

#include "core/error.h"
#include "shading/surface.h"

namespace senca::gl {

namespace {

GLint gl_wrap(WrapMode mode) {
    switch (mode) {
        case WrapMode::Repeat: return GL_REPEAT;
        case WrapMode::Clamp: return GL_CLAMP_TO_EDGE;
        case WrapMode::Mirror: return GL_MIRRORED_REPEAT;
    }
    return GL_REPEAT;
}

// The pyramid's levels as mip levels (not glGenerateMipmap: its reduction at odd sizes is not
// the pyramid's), float RGBA, rows in memory order, the sampler's wrap and filter
// (texture/glsl_emitter.h says why each).
unsigned upload(const ImageTexture& texture) {
    const MipPyramid& pyramid = texture.pyramid();
    GLuint id = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &id);
    glTextureStorage2D(id, pyramid.levels(), GL_RGBA32F, pyramid.width(), pyramid.height());
    for (int k = 0; k < pyramid.levels(); ++k) {
        const TextureLevel& level = pyramid.level(k);
        glTextureSubImage2D(id, k, 0, 0, level.width, level.height, GL_RGBA, GL_FLOAT, level.texels.data());
    }
    glTextureParameteri(id, GL_TEXTURE_MAX_LEVEL, pyramid.levels() - 1);
    const ImageSampler& s = texture.sampler();
    glTextureParameteri(id, GL_TEXTURE_WRAP_S, gl_wrap(s.wrap_u));
    glTextureParameteri(id, GL_TEXTURE_WRAP_T, gl_wrap(s.wrap_v));
    const GLint min = s.filter == TextureFilter::Nearest    ? GL_NEAREST
                      : s.filter == TextureFilter::Bilinear ? GL_LINEAR
                                                            : GL_LINEAR_MIPMAP_LINEAR;
    glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, min);
    glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, s.filter == TextureFilter::Nearest ? GL_NEAREST : GL_LINEAR);
    return id;
}

}  // namespace

GlMaterialTextures::~GlMaterialTextures() {
    if (!textures.empty()) glDeleteTextures(GLsizei(textures.size()), textures.data());
}

bool has_parameter_textures(const Material& m) {
    const senca::MaterialTextures& t = m.textures;
    return t.ambient || t.diffuse || t.specular || t.shininess || t.emission || t.roughness || t.metallic || t.reflectivity ||
           t.normal || t.bump || alpha_masked(m);
}

std::unique_ptr<GlMaterialTextures> make_material_textures(const Material& material) {
    std::unique_ptr<GlMaterialTextures> result = material_glsl(material);
    for (const GlslImageBinding& image : result->images) result->textures.push_back(upload(image.texture));
    return result;
}

std::unique_ptr<GlMaterialTextures> material_glsl(const Material& material) {
    const senca::MaterialTextures& t = material.textures;
    std::vector<GlslTextureRoot> roots;
    auto root = [&](const char* name, const std::shared_ptr<const TextureNode>& node) {
        if (node) roots.push_back({name, node.get()});
    };
    root("ambient", t.ambient);
    root("diffuse", t.diffuse);
    root("specular", t.specular);
    root("emission", t.emission);
    root("shininess", t.shininess);
    root("roughness", t.roughness);
    root("metallic", t.metallic);
    root("reflectivity", t.reflectivity);
    root("normal", t.normal);
    root("bump", t.bump);
    if (alpha_masked(material)) root("opacity", t.opacity);
    GlslEmitOptions options;
    options.first_image_unit = kFirstMaterialImageUnit;
    // The CPU's level of detail, computed in the shader: the same mip level wherever it runs.
    options.image_lod = GlslImageLod::Computed;
    GlslTextureProgram program;
    try {
        program = emit_texture_glsl(roots, options);
    } catch (const GlslEmitError& e) {
        throw RenderError("--backend gl: the textures of material '" + material.name + "' cannot be drawn: " + e.what());
    }
    auto result = std::make_unique<GlMaterialTextures>();
    result->images = program.images;

    // shading/surface.h material_at, parameter by parameter, then what gpu_scene.cpp derives from
    // the parameters once per material (shading/reflectance.h), again where they vary.
    std::string s = program.source;
    s += "\nvoid senca_material_at(inout SencaMaterial m, SencaShadingPoint p) {\n";
    if (t.ambient) s += "    m.ambient.rgb = senca_texture_ambient(p);\n";
    if (t.diffuse) s += "    m.diffuse.rgb = senca_texture_diffuse(p);\n";
    if (t.specular) s += "    m.specular.rgb = senca_texture_specular(p);\n";
    if (t.emission) s += "    m.emission.rgb = senca_texture_emission(p);\n";
    if (t.shininess) s += "    m.ambient.w = max(0.0, senca_texture_shininess_scalar(p));\n";
    s += "    float roughness = " + std::string(t.roughness ? "clamp(senca_texture_roughness_scalar(p), 0.0, 1.0)" : "m.emission.w") + ";\n";
    s += "    float metallic = " + std::string(t.metallic ? "clamp(senca_texture_metallic_scalar(p), 0.0, 1.0)" : "m.reflection.w") + ";\n";
    if (t.reflectivity) s += "    m.reflectivity.rgb = clamp(senca_texture_reflectivity(p), 0.0, 1.0);\n";
    // reflectivity_of: a mirror with no reflectivity of its own mirrors with its specular colour.
    const bool black = !(material.reflectivity.x > 0 || material.reflectivity.y > 0 || material.reflectivity.z > 0);
    if (material.bsdf == ScatteringModel::Mirror && black && !t.reflectivity && t.specular)
        s += "    m.reflectivity.rgb = m.specular.rgb;\n";
    if (t.roughness || t.metallic || t.diffuse || t.specular) s += "    senca_derive_parameters(m, roughness, metallic);\n";
    s += "}\n";

    // shading/surface.h perturbed_normal in a frame: the normal map, then the bump map's central
    // differences (a step of the lookup's footprint, at least 1e-4).
    s += "\nvec3 senca_perturbed_normal(SencaShadingPoint p, vec3 n, vec3 tangent, float handedness, vec3 dp_du, vec3 dp_dv) {\n";
    if (t.normal) {
        s += "    vec3 c = senca_texture_normal(p);\n";
        s += "    float scale = " + glsl_float(t.normal_scale) + ";\n";
        s += R"(    vec3 m = vec3((2.0 * c.x - 1.0) * scale, (2.0 * c.y - 1.0) * scale, 2.0 * c.z - 1.0);
    vec3 bitangent = cross(n, tangent) * handedness;
    vec3 mapped = tangent * m.x + bitangent * m.y + n * m.z;
    float mapped_length = length(mapped);
    if (mapped_length > 0.0 && !isinf(mapped_length)) n = normalize(mapped);
)";
    }
    if (t.bump) {
        s += "    float bump_scale = " + glsl_float(t.bump_scale) + ";\n";
        s += R"(    vec3 area = cross(dp_du, dp_dv);
    float area_length = length(area);
    if (area_length > 0.0 && !isinf(area_length)) {
        float footprint = max(max(abs(p.duv_dx.x), abs(p.duv_dx.y)), max(abs(p.duv_dy.x), abs(p.duv_dy.y)));
        float step = max(1e-4, footprint);
        float h_u = (bump_scale * senca_texture_bump_scalar(senca_shifted(p, vec2(step, 0.0), dp_du, dp_dv)) -
                     bump_scale * senca_texture_bump_scalar(senca_shifted(p, vec2(-step, 0.0), dp_du, dp_dv))) / (2.0 * step);
        float h_v = (bump_scale * senca_texture_bump_scalar(senca_shifted(p, vec2(0.0, step), dp_du, dp_dv)) -
                     bump_scale * senca_texture_bump_scalar(senca_shifted(p, vec2(0.0, -step), dp_du, dp_dv))) / (2.0 * step);
        float side = dot(area, n) < 0.0 ? -1.0 : 1.0;
        vec3 d = (cross(n, dp_dv) * h_u + cross(dp_du, n) * h_v) * (side / area_length);
        vec3 bumped = n + d;
        float bumped_length = length(bumped);
        if (bumped_length > 0.0 && !isinf(bumped_length)) n = normalize(bumped);
    }
)";
    }
    s += "    return n;\n}\n";

    // shading/surface.h surface_present: alpha (the opacity node's scalar, else the constant) at
    // least the cutoff; always for a material without a mask.
    s += "\nbool senca_present(SencaShadingPoint p) {\n";
    if (alpha_masked(material)) {
        const std::string alpha = t.opacity ? "senca_texture_opacity_scalar(p)" : glsl_float(material.opacity);
        s += "    return " + alpha + " >= " + glsl_float(material.alpha_cutoff) + ";\n";
    } else {
        s += "    return true;\n";
    }
    s += "}\n";
    result->source = s;
    result->masked = alpha_masked(material);
    result->perturbs_normal = t.normal || t.bump;
    result->key = program.key;
    return result;
}

void bind_material_textures(const GlMaterialTextures& textures) {
    for (size_t i = 0; i < textures.images.size(); ++i)
        glBindTextureUnit(GLuint(textures.images[i].unit), textures.textures[i]);
}

}  // namespace senca::gl
