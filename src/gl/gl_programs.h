// The GL backend's shader programs: each a variant of one surface rendering method, assembled
// from the GLSL library (gl/glsl_library.h) with #defines, compiled once and cached.
//
//   flat     vertex shader passes world positions and normals; a geometry shader lights each
//            triangle once, at its centroid with the face normal (or at the provoking vertex, the
//            last, with its normal), front and back; the fragment picks the side it sees
//   Gouraud  the vertex shader lights every vertex (with n, and with -n for a two-sided back);
//            the colours (clamped per vertex in the classic mode) are interpolated
//   Phong    the fragment shader lights every sample with the interpolated, normalised normal
//
// Every fragment shader then fogs by the interpolated world position. Outputs: location 0 the
// colour, and with passes 1..4 the ambient, diffuse, specular and emission terms.
#pragma once

#include <map>
#include <string>
#include <tuple>

#include "scene/scene.h"

namespace senca::gl {

struct ProgramVariant {
    ShadingMethod method = ShadingMethod::Phong;
    bool screen_interpolation = false;  // noperspective varyings
    bool provoking_vertex = false;      // flat = "provoking-vertex"
    bool passes = false;
    // The material's formulas and the scene's features, compiled in (glsl_library.cpp).
    int bsdf = 0;        // GlslBsdf
    int reflection = 0;  // 0 none, 1 mix, 2 add, 3 multiply
    bool fresnel = false;
    bool environment_map = false;
    bool shadows = false;
    // A textured material's node functions and senca_material_at (gl/gl_textures.h): its key, and
    // the source, which is not part of the key (equal keys, equal source).
    std::string textures_key;
    bool perturbs_normal = false;  // the material has a normal or a bump map
    bool masked = false;           // the material has an alpha mask: fragments off its surface are discarded
    const std::string* textures_source = nullptr;
    std::string material_name;  // for messages; not part of the key
    auto key() const {
        return std::tie(method, screen_interpolation, provoking_vertex, passes, bsdf, reflection, fresnel, environment_map,
                        shadows, textures_key, perturbs_normal, masked);
    }
    bool operator<(const ProgramVariant& o) const { return key() < o.key(); }
    bool operator==(const ProgramVariant& o) const { return key() == o.key(); }
};

// The variant of `base` (the scene's settings) for a material: its bsdf family and reflection.
ProgramVariant material_variant(ProgramVariant base, const Material& material);

struct ProgramSources {
    std::string vertex, geometry, fragment;  // geometry empty where none
};

ProgramSources program_sources(const ProgramVariant& variant);

// The fullscreen pass that draws the environment where nothing else will be: the sky along each
// sample's camera ray (shading/environment_map.h CameraRays), zero in the passes.
ProgramSources background_sources(bool passes, bool environment_map);

// The depth pass of a shadow map view; with a masked material's texture source, only where its
// surface exists.
ProgramSources shadow_depth_sources(const std::string* masked_textures_source = nullptr);

// The fullscreen pass that adds one sample's images into the running sums.
ProgramSources accumulate_sources(int images);

// Compiles and links; a failure is a RenderError of one line naming `what` and the driver's first
// message.
unsigned compile_program(const ProgramSources& sources, const std::string& what);

// A compute program, likewise (the function-level tests evaluate the GLSL library with one).
unsigned compile_compute_program(const std::string& source, const std::string& what);

// The prologue of every program: the version, the variant's #defines and the GLSL library
// (declarations and lighting; fragment shaders add fog).
std::string program_header(const ProgramVariant& variant);

// Programs by variant, made on first use; deleted with the cache (the context must be current).
class ProgramCache {
public:
    ~ProgramCache();
    unsigned get(const ProgramVariant& variant);

private:
    std::map<ProgramVariant, unsigned> programs_;
};

}  // namespace senca::gl
