// Materials: the notes' "lastnosti snovi" (ambient, diffuse, specular colour, shininess, emission).
#pragma once

#include <string>

#include "core/color.h"

namespace senca {

struct Material {
    std::string name = "default";
    Color ambient{0.2f, 0.2f, 0.2f};   // p_a   (OpenGL's GL_AMBIENT default)
    Color diffuse{0.8f, 0.8f, 0.8f};   // p_d   (GL_DIFFUSE default)
    Color specular{0.0f, 0.0f, 0.0f};  // p_s   (GL_SPECULAR default)
    float shininess = 0.0f;            // f     (GL_SHININESS default)
    Color emission{0.0f, 0.0f, 0.0f};  // p_e   (GL_EMISSION default)
    float opacity = 1.0f;              // MTL d; carried for later backends, the rasterizer draws opaque
};

}  // namespace senca
