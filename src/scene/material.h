// Materials: the notes' "lastnosti snovi" (ambient, diffuse, specular colour, shininess, emission).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/math.h"

namespace senca {

class TextureNode;  // texture/node.h
struct Environment;  // scene/environment.h

// Material parameters that vary over the surface: each node, where set, gives the parameter's
// value at a shading point in place of the constant (a colour for the colours, the mean of its
// channels for the numbers). shading/surface.h applies them, for every backend.
struct MaterialTextures {
    std::shared_ptr<const TextureNode> ambient, diffuse, specular, shininess, emission, roughness, metallic;
    // Shading-normal maps (shading/surface.h, perturbed_normal): a tangent-space normal map
    // (colour c, normal 2c - 1; x and y scaled by normal_scale, glTF's normalTexture.scale) and a
    // height field (the mean of its channels, times bump_scale world units; Blinn 1978).
    std::shared_ptr<const TextureNode> normal, bump;
    float normal_scale = 1.0f;
    float bump_scale = 1.0f;
    // Displacement (scene/displacement.h): heights that move the tessellated surface itself, read
    // once per vertex when the scene is loaded, so the renderers never evaluate this node.
    std::shared_ptr<const TextureNode> displacement;
    // The share of the environment a surface mirrors (shading/environment_map.h); a colour.
    std::shared_ptr<const TextureNode> reflectivity;
    // Opacity (alpha) for cut-outs, a scalar (evaluate_scalar). Read only by the presence test
    // (shading/surface.h, surface_present) of a masked material, never by material_at, so it is
    // not part of empty(): a material with an opacity node alone shades as an untextured one.
    std::shared_ptr<const TextureNode> opacity;
    bool empty() const {
        return !ambient && !diffuse && !specular && !shininess && !emission && !roughness && !metallic && !normal && !bump &&
               !reflectivity;
    }
    bool perturbs_normal() const { return normal || bump; }
};

// How the material reflects light, in both backends (docs/scene-format.md, [[material]] bsdf).
// Auto is the classic model: in the rasterizer the notes' (and OpenGL's) unnormalised Phong or
// Blinn specular, in the path tracer Lambert with p_d or the energy-conserving Phong lobe when
// p_s is not black. The others are BRDFs f, and the rasterizer draws pi f I cos(theta_i) per
// light (the classic Lambert term p_d I n.l is pi times Lambert's f = p_d / pi), so a raster
// image and a direct-lighting trace of the same scene differ by that pi alone. The rasterizer
// draws Mirror and Glass with the classic model; a Mirror also reflects the environment with its
// specular colour when it has no reflectivity of its own (shading/lighting.h).
enum class ScatteringModel { Auto, Lambert, Phong, Mirror, Glass, Conductor, Plastic, OrenNayar, MetallicRoughness };

enum class ReflectionMode { Mix, Add, Multiply };

// An image held inside a model file (assimp's embedded textures: FBX and others) in place of an
// image file: the file's encoded bytes (PNG, JPEG; width 0), or width x height 8-bit RGBA texels
// (row 0 the image's top), decoded as an image file of the same codes would be.
struct EmbeddedImage {
    std::vector<unsigned char> bytes;  // encoded, or 4 a texel (r, g, b, a)
    int width = 0, height = 0;         // 0 for encoded bytes
    std::string type;                  // what the file says encoded bytes are ("png", "jpg", "tga"), or empty
};

// A texture map an MTL file names, kept as a reference: the path and the options, not the image.
// The shading step binds these to loaded textures (src/texture); until then the renderers draw
// the material's constant colours and ignore the maps. The options are the MTL spec's
// (Wavefront, "MTL material format", Alias 1995), as tinyobjloader parses them.
struct TextureReference {
    std::string path;        // the image file, resolved against the MTL file's folder (exists when loaded);
                             // for an embedded image its name in messages ("embedded texture *0")
    std::shared_ptr<const EmbeddedImage> embedded;  // the image itself where the model file holds it
    Vec2 scale{1, 1};        // -s u v w: the texture lookup is at (u, v) * scale + offset (w unused)
    Vec2 offset{0, 0};       // -o u v w
    bool clamp = false;      // -clamp on: (u, v) outside [0, 1] take the edge texel; off (default): repeat
    float bump_multiplier = 1.0f;  // -bm: scales the bump map's heights (bump maps only)
    char channel = 'm';      // -imfchan r|g|b|m|l|z: the channel a scalar map reads (bump default 'l')
    bool sphere = false;     // -type sphere: a spherical reflection map (refl); otherwise a uv map
    std::string source;      // the MTL file and line that named it, for messages
    int line = 0;
};

// The maps of a material, each optional (MTL statement in brackets).
struct MaterialMaps {
    std::optional<TextureReference> ambient;       // map_Ka: multiplies p_a
    std::optional<TextureReference> diffuse;       // map_Kd: multiplies p_d
    std::optional<TextureReference> specular;      // map_Ks: multiplies p_s
    std::optional<TextureReference> shininess;     // map_Ns: scalar, multiplies f
    std::optional<TextureReference> emission;      // map_Ke: multiplies p_e
    std::optional<TextureReference> opacity;       // map_d: scalar, multiplies the opacity
    std::optional<TextureReference> bump;          // bump, map_bump: scalar heights
    std::optional<TextureReference> displacement;  // disp: scalar heights that move the surface
    std::optional<TextureReference> normal;        // norm: tangent-space normals (scene/tangents.h)
    std::optional<TextureReference> reflection;    // refl: the environment seen in a mirror

    bool empty() const {
        return !ambient && !diffuse && !specular && !shininess && !emission && !opacity && !bump && !displacement &&
               !normal && !reflection;
    }
};

struct Material {
    std::string name = "default";
    Color ambient{0.2f, 0.2f, 0.2f};   // p_a   (OpenGL's GL_AMBIENT default)
    Color diffuse{0.8f, 0.8f, 0.8f};   // p_d   (GL_DIFFUSE default)
    Color specular{0.0f, 0.0f, 0.0f};  // p_s   (GL_SPECULAR default)
    float shininess = 0.0f;            // f     (GL_SHININESS default)
    Color emission{0.0f, 0.0f, 0.0f};  // p_e   (GL_EMISSION default)
    float opacity = 1.0f;              // MTL d, glTF's base colour alpha; alpha where textures.opacity is unset
    // Cut-out transparency (glTF 2.0 alphaMode MASK): with a cutoff in [0, 1] a surface point
    // exists only where its alpha (textures.opacity, else opacity) >= alpha_cutoff; elsewhere light
    // and view rays pass through it. Negative: no mask, every point is opaque (shading/surface.h).
    float alpha_cutoff = -1.0f;
    // The path tracer's reflectance model and its parameters.
    ScatteringModel bsdf = ScatteringModel::Auto;
    float roughness = 0.5f;  // conductor, plastic, metallic-roughness: GGX alpha = roughness^2 (glTF's
                             // convention); oren-nayar: sigma, the facet slope deviation in radians
    float metallic = 0.0f;   // metallic-roughness: glTF's metalness, 0 dielectric to 1 metal
    float ior = 1.5f;        // glass: index of refraction (inside over outside)
    // Displacement mapping (scene/displacement.h): the mesh of this material is subdivided and
    // every vertex moved along its normal by displacement_scale times the height there.
    float displacement_scale = 1.0f;
    int tessellation_level = -1;          // uniform subdivision levels (each splits a triangle in 4); -1: from edge_pixels
    float tessellation_edge_pixels = 0;   // or: subdivide until edges are at most this long on screen
    // Environment reflection (shading/environment_map.h).
    Color reflectivity{0, 0, 0};
    // How the reflected environment E joins the local colour L (three.js's combine operations):
    // Mix: L (1 - r) + E r; Add: L + E r (MTL illum 3: Ks times the reflection); Multiply: L (1 - r) + L E r.
    ReflectionMode reflection_mode = ReflectionMode::Mix;
    bool fresnel = false;  // weight the reflectivity by Schlick's Fresnel term
    float reflection_roughness = 0.0f;  // blur of the reflected environment, 0 = a sharp mirror
    // What this material mirrors in place of the scene's [environment] (MTL refl: a sphere map or
    // six cube faces, converted to an equirectangular map); null: the scene's.
    std::shared_ptr<const Environment> reflection_environment;
    MaterialTextures textures;  // parameters given as texture nodes (scene files; more sources to come)
    MaterialMaps maps;       // texture maps from an MTL file; references only for now (see above)
};

}  // namespace senca
