// Texture-node graphs as GLSL 4.50: the second walk over the graph the CPU evaluates (node.h).
//
// A material's parameter nodes (diffuse, bump, ...) become one block of GLSL declarations:
//   - SencaShadingPoint, the GLSL twin of ShadingPoint (texture/lookup.h);
//   - one function per node kind the graph uses (senca_noise, senca_fbm, senca_checker, ...), the
//     formulas of noise.cpp, solid.cpp and procedural.cpp line for line, with the same filtering
//     over the footprint; Perlin's permutation is a const array;
//   - one function `vec3 senca_node_<id>(SencaShadingPoint p)` per node, calling its inputs'
//     functions, with the node's parameters as literals (exact: every float is written so that it
//     reads back as the same float);
//   - per root, `vec3 senca_texture_<name>(SencaShadingPoint p)` and
//     `float senca_texture_<name>_scalar(SencaShadingPoint p)` (evaluate and evaluate_scalar).
// Nodes that are structurally equal (same kind, parameters and inputs) become one function, and
// the program's key is a canonical text of the graph's structure: equal keys, equal source, so a
// backend compiles one program per key. Images are not part of the key, only their sampler
// state and transform: each becomes a sampler2D uniform (GlslImageBinding) that the backend
// binds per material.
//
// Images. The backend uploads every level of the node's MipPyramid as a float RGBA texture
// (level k as mip level k, its rows in memory order, row 0 first, so GL's t = 0 is the image's
// top row; GL_TEXTURE_MAX_LEVEL = levels - 1; not glGenerateMipmap, whose reduction at odd sizes
// differs from the pyramid's), no sRGB format (texels are linear already), and sets the sampler
// from ImageSampler: wrap u and v (GL_REPEAT, GL_CLAMP_TO_EDGE, GL_MIRRORED_REPEAT), filter
// nearest (min and mag GL_NEAREST), bilinear (GL_LINEAR) or trilinear (min
// GL_LINEAR_MIPMAP_LINEAR, mag GL_LINEAR), no anisotropy, no lod bias. The shader applies the
// UvAffine to uv and to both derivatives, moves the coordinate by whole wrap periods and flips v
// as ImageTexture does (t = 1 - v, or v with flip_v), then trilinear reads
// textureGrad(image, st, dst/dx, dst/dy): OpenGL's level of detail from explicit derivatives,
// rho = max(|(w, h) * dst/dx|, |(w, h) * dst/dy|), lambda = log2 rho clamped to the levels, is the
// formula ImageTexture::level_of_detail computes (OpenGL 4.6 eq. 8.7-8.8, isotropic), though an
// implementation may approximate it; GlslImageLod::Computed evaluates it in the shader instead
// and reads textureLod(image, st, lambda). Nearest and bilinear read textureLod(image, st, 0),
// the base level. Hardware filtering weights have fewer
// bits than the CPU's floats (commonly 8 fractional bits), so GPU and CPU images of a texture
// agree to about 1/256 of the texel contrast, not bit for bit.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "texture/node.h"

namespace senca {

// A graph that cannot be written as GLSL: it holds a Custom node (a node class defined outside
// src/texture/, which has no description), or a root name is not a GLSL identifier.
class GlslEmitError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// One parameter of a material: its name (a GLSL identifier: letters, digits, '_'; "diffuse") and
// its node.
struct GlslTextureRoot {
    std::string name;
    const TextureNode* node = nullptr;
};

// A sampler2D uniform of the program and the texture the backend binds to it.
struct GlslImageBinding {
    std::string uniform;      // "senca_image_0", declared `layout(binding = unit) uniform sampler2D`
    int unit = 0;             // its texture unit (GlslEmitOptions::first_image_unit + index)
    ImageTexture texture;     // texture.pyramid(): the levels to upload; texture.sampler(): wrap and filter
    // The colour space the file's 8-bit codes were decoded from when loaded (texels are linear
    // either way); unknown for pyramids built in memory (MipPyramid::decoded_from).
    std::optional<TextureColorSpace> color_space;
};

// How a trilinear image picks its mip level in GLSL.
enum class GlslImageLod {
    // textureGrad with the footprint's derivatives: the implementation computes rho and log2,
    // which OpenGL lets it approximate (llvmpipe's level is off by up to a few hundredths, which
    // moves colours by ~1e-2 where neighbouring levels differ); the hardware's own path.
    Gradients,
    // The level computed in the shader by ImageTexture::level_of_detail's formula (textureSize,
    // textureQueryLevels) and read by textureLod: the CPU's level wherever the shader runs.
    Computed,
};

struct GlslEmitOptions {
    int first_image_unit = 0;  // image uniform i is bound to unit first_image_unit + i
    GlslImageLod image_lod = GlslImageLod::Gradients;
};

struct GlslTextureProgram {
    // GLSL 4.50 declarations and functions, without #version and without main(): to be pasted
    // into a shader after its #version line (texture_glsl_fragment_shader, texture_glsl_compute_shader).
    std::string source;
    // The canonical text of the graph's structure (kinds, parameters, inputs, image sampler state,
    // root names) and its 64-bit FNV-1a hash: equal keys mean equal source.
    std::string key;
    uint64_t key_hash = 0;
    std::vector<GlslImageBinding> images;  // in unit order
    struct Entry {
        std::string name;             // the root's name
        std::string function;         // "senca_texture_<name>": vec3 (SencaShadingPoint)
        std::string scalar_function;  // "senca_texture_<name>_scalar": float (SencaShadingPoint)
        int node = 0;                 // the root's senca_node_<id>
    };
    std::vector<Entry> entries;  // in the order of the roots
    int node_count = 0;          // distinct node functions
};

// The GLSL of a material's parameter nodes, composed into one program. Throws GlslEmitError.
GlslTextureProgram emit_texture_glsl(std::span<const GlslTextureRoot> roots, const GlslEmitOptions& options = {});
// One node as the program's only entry, named `name`.
GlslTextureProgram emit_texture_glsl(const TextureNode& root, std::string_view name = "texture",
                                     const GlslEmitOptions& options = {});

// A complete fragment shader (#version 450) around the program: from the interpolated uv and
// object-space position it builds the shading point as the rasterizer does (derivatives by
// dFdx/dFdy, the object footprint the longer of the position's two differences) and writes the
// sum of every entry's colour. Used to validate the program; a sketch of what a backend's shader does.
std::string texture_glsl_fragment_shader(const GlslTextureProgram& program);

// The entry point of the function-level GPU-vs-CPU check: a compute shader (#version 450,
// local size 64) that evaluates entry `entry` (a root name) at N points and writes N colours.
//   layout(std430, binding = 0) readonly buffer: float[N * kGlslShadingPointFloats], the points
//                                                 as pack_glsl_shading_points lays them out;
//   layout(std430, binding = 1) writeonly buffer: vec4[N], (r, g, b, scalar) per point;
//   layout(location = 0) uniform uint senca_point_count: N.
// Dispatch ceil(N / 64) groups; the image units are the program's. Compare with
// TextureNode::evaluate and evaluate_scalar at the same points. Throws GlslEmitError for an unknown entry.
std::string texture_glsl_compute_shader(const GlslTextureProgram& program, std::string_view entry);

// A shading point as floats: uv (2), duv_dx (2), duv_dy (2), object_position (3), object_footprint (1),
// vertex_color (3).
inline constexpr int kGlslShadingPointFloats = 13;
std::vector<float> pack_glsl_shading_points(std::span<const ShadingPoint> points);

// A float as GLSL source that reads back as exactly the same float ("0.5", "8.0", "1e-06").
std::string glsl_float(float value);

}  // namespace senca
