// The Scene's lights and materials as the GLSL library reads them (gl/glsl_library.cpp's
// SencaLight and SencaMaterial, std430): what is computed once per light or material (the spot's
// cosine and penumbra ramp, the microfacet parameters, Oren-Nayar's coefficients) by the C++
// functions of shading/, so the GPU repeats only the per-point arithmetic.
#pragma once

#include <vector>

#include "scene/scene.h"

namespace senca::gl {

struct GpuVec4 {
    float x = 0, y = 0, z = 0, w = 0;
};

struct GpuLight {
    GpuVec4 position;     // xyz, w: 0 directional, 1 point, 2 spot
    GpuVec4 direction;    // xyz unit, w: the shadow map (-1 none)
    GpuVec4 ambient, diffuse, specular;
    GpuVec4 attenuation;  // k_c, k_l, k_q, cos cutoff
    GpuVec4 spot;         // exponent; 0 no cone, 1 cone, 2 cone with a penumbra; ramp scale, offset
};

struct GpuMaterial {
    GpuVec4 ambient;   // p_a, w: shininess
    GpuVec4 diffuse;   // p_d, w: the bsdf code (gl/glsl_library.h GlslBsdf)
    GpuVec4 specular;  // p_s, w: GGX alpha
    GpuVec4 emission;  // p_e, w: roughness
    GpuVec4 coat_f0;   // the microfacet coat's F0, w: Oren-Nayar's A
    GpuVec4 base;      // the microfacet base, w: Oren-Nayar's B
    GpuVec4 reflectivity;  // rho (shading/lighting.h reflectivity_of), w: the reflection roughness
    GpuVec4 reflection;    // x: 0 none, 1 mix, 2 add, 3 multiply; y: 1 with Fresnel; z: the
                           // microfacet kind (0 conductor, 1 metallic-roughness, 2 plastic); w: metallic
};

static_assert(sizeof(GpuLight) == 7 * 16 && sizeof(GpuMaterial) == 8 * 16, "std430 layout of the GLSL structs");

GpuLight gpu_light(const Light& light);
GpuMaterial gpu_material(const Material& material);
std::vector<GpuLight> gpu_lights(const Scene& scene);
std::vector<GpuMaterial> gpu_materials(const Scene& scene);

}  // namespace senca::gl
