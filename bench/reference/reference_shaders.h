// The GLSL 1.30 program of senca_gl_reference --glsl: senca's lighting equation
// (src/shading/lighting.h) and fog (src/shading/fog.h) evaluated per pixel, i.e. Phong
// shading of OpenGL's equation, written after senca's code line by line so that any
// difference left is the GPU pipeline's (rasterization, interpolation, float maths), not
// the formula's.
#pragma once

namespace senca::reference {

// Lights the program takes (uniform arrays); senca itself has no limit.
constexpr int kMaxShaderLights = 16;

// Both shaders are preceded by "#version 130", kMaxLights and INTERP, which is empty
// (perspective-correct, senca's default) or "noperspective" (senca's interpolation = "screen").
inline constexpr const char* kVertexShader = R"(
uniform mat4 u_view_projection;  // senca's projection * view, the same float product
in vec3 a_position;              // world space: senca bakes every object into one world mesh
in vec3 a_normal;                // world space, unit
INTERP out vec3 v_position;
INTERP out vec3 v_normal;

void main() {
    v_position = a_position;
    v_normal = a_normal;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
)";

inline constexpr const char* kFragmentShader = R"(
// Lights in world space. position.w = 0: a directional light, position.xyz = -direction
// (the unit vector toward it), as glLightfv(GL_POSITION) takes it.
uniform int u_light_count;
uniform vec4 u_light_position[kMaxLights];
uniform vec3 u_light_ambient[kMaxLights];
uniform vec3 u_light_diffuse[kMaxLights];
uniform vec3 u_light_specular[kMaxLights];
uniform vec3 u_light_attenuation[kMaxLights];  // k_c, k_l, k_q
uniform vec3 u_spot_direction[kMaxLights];     // unit, the way the light travels
uniform float u_spot_cos_cutoff[kMaxLights];   // -2: not a spot (OpenGL's cutoff 180)
uniform float u_spot_exponent[kMaxLights];
uniform float u_spot_penumbra_scale[kMaxLights];   // glTF's smooth cone: t = clamp(c * scale + offset)
uniform float u_spot_penumbra_offset[kMaxLights];  // scale 0, offset 1: no penumbra

uniform vec3 u_material_emission;
uniform vec3 u_material_ambient;
uniform vec3 u_material_diffuse;
uniform vec3 u_material_specular;
uniform float u_material_shininess;

uniform vec3 u_global_ambient;
uniform vec3 u_eye;            // the camera position, world space
uniform vec3 u_forward;        // unit, the way the camera looks
uniform bool u_local_viewer;
uniform bool u_two_sided;
uniform bool u_blinn;          // n.h, else Phong's r.v
uniform bool u_clamp;

uniform int u_fog_mode;        // 0 none, 1 linear, 2 exp, 3 exp2, 4 height
uniform bool u_fog_radial;     // true distance to the eye, else |z_eye|
uniform float u_fog_start;
uniform float u_fog_end;
uniform float u_fog_density;
uniform float u_fog_height;   // height fog: density e^(-falloff (y - height))
uniform float u_fog_falloff;
uniform vec3 u_fog_color;

INTERP in vec3 v_position;
INTERP in vec3 v_normal;

// std::pow(max(0, x), e) as senca calls it: 0^0 = 1, which GLSL's pow leaves undefined.
float power(float x, float e) {
    if (e == 0.0) return 1.0;
    return x > 0.0 ? pow(x, e) : 0.0;
}

// senca::normalize: the zero vector stays zero instead of NaN.
vec3 unit(vec3 a) {
    float len = length(a);
    return len > 0.0 ? a / len : vec3(0.0);
}

void main() {
    vec3 p = v_position;
    vec3 n = unit(v_normal);
    if (u_two_sided && !gl_FrontFacing) n = -n;  // glFrontFace(GL_CCW), as senca's "front"
    vec3 v = u_local_viewer ? unit(u_eye - p) : -u_forward;

    vec3 color = u_material_emission + u_material_ambient * u_global_ambient;
    for (int i = 0; i < u_light_count; ++i) {
        vec3 l;
        float att = 1.0;
        if (u_light_position[i].w == 0.0) {
            l = u_light_position[i].xyz;
        } else {
            vec3 to_light = u_light_position[i].xyz - p;
            float d = length(to_light);
            l = d > 0.0 ? to_light / d : vec3(0.0);
            vec3 k = u_light_attenuation[i];
            att = 1.0 / (k.x + k.y * d + k.z * d * d);
        }
        float spot = 1.0;
        if (u_spot_cos_cutoff[i] >= -1.0) {
            float cos_angle = dot(-l, u_spot_direction[i]);
            spot = cos_angle < u_spot_cos_cutoff[i] ? 0.0 : power(cos_angle, u_spot_exponent[i]);
            float t = clamp(cos_angle * u_spot_penumbra_scale[i] + u_spot_penumbra_offset[i], 0.0, 1.0);
            spot *= t * t;
        }
        float scale = att * spot;
        if (scale == 0.0) continue;

        color += u_light_ambient[i] * u_material_ambient * scale;
        float n_dot_l = dot(n, l);
        if (n_dot_l <= 0.0) continue;  // no diffuse and no highlight from behind (OpenGL's f_i)
        color += u_light_diffuse[i] * u_material_diffuse * (scale * n_dot_l);
        float cos_spec = u_blinn ? dot(n, unit(l + v)) : dot(n * (2.0 * n_dot_l) - l, v);
        color += u_light_specular[i] * u_material_specular * (scale * power(cos_spec, u_material_shininess));
    }
    if (u_clamp) color = clamp(color, 0.0, 1.0);

    if (u_fog_mode != 0) {
        vec3 d = p - u_eye;
        float z = u_fog_radial ? length(d) : abs(dot(d, u_forward));
        float f;
        if (u_fog_mode == 1) {
            f = (u_fog_end - z) / (u_fog_end - u_fog_start);
        } else if (u_fog_mode == 2) {
            f = exp(-u_fog_density * z);
        } else if (u_fog_mode == 3) {
            float dz = u_fog_density * z;
            f = exp(-dz * dz);
        } else {
            // Height fog (src/shading/fog.h): the optical depth along the ray to the eye.
            float x = u_fog_falloff * (p.y - u_eye.y);
            float mean_density = abs(x) < 1e-4 ? 1.0 - 0.5 * x : (1.0 - exp(-x)) / x;
            f = exp(-u_fog_density * length(d) * exp(-u_fog_falloff * (u_eye.y - u_fog_height)) * mean_density);
        }
        f = clamp(f, 0.0, 1.0);
        color = color * f + u_fog_color * (1.0 - f);
    }
    gl_FragColor = vec4(color, 1.0);
}
)";

}  // namespace senca::reference
