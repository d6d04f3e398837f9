// Materials: the notes' "lastnosti snovi" (ambient, diffuse, specular colour, shininess, emission).
#pragma once

#include <string>

#include "core/color.h"

namespace senca {

// How the path tracer scatters light at the material (the rasterizer always uses the classic
// model). Auto: Lambert with p_d, or the energy-conserving Phong lobe when p_s is not black.
enum class ScatteringModel { Auto, Lambert, Phong, Mirror, Glass, Conductor, Plastic };

struct Material {
    std::string name = "default";
    Color ambient{0.2f, 0.2f, 0.2f};   // p_a   (OpenGL's GL_AMBIENT default)
    Color diffuse{0.8f, 0.8f, 0.8f};   // p_d   (GL_DIFFUSE default)
    Color specular{0.0f, 0.0f, 0.0f};  // p_s   (GL_SPECULAR default)
    float shininess = 0.0f;            // f     (GL_SHININESS default)
    Color emission{0.0f, 0.0f, 0.0f};  // p_e   (GL_EMISSION default)
    float opacity = 1.0f;              // MTL d; carried for later backends, the rasterizer draws opaque
    // The path tracer's reflectance model and its parameters.
    ScatteringModel bsdf = ScatteringModel::Auto;
    float roughness = 0.5f;  // conductor, plastic: GGX alpha = roughness^2 (glTF's convention)
    float ior = 1.5f;        // glass: index of refraction (inside over outside)
};

}  // namespace senca
