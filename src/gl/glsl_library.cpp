#include "gl/glsl_library.h"

namespace senca::gl {

const std::string_view kGlslDeclarations = R"glsl(
const float SENCA_PI = 3.14159265358979323846;

// The program's specialisation (gl/gl_programs.h ProgramVariant): what a material and the scene
// use is compiled in, the rest left out (a GPU runs both sides of a divergent branch, and
// llvmpipe every side of every branch).
#ifndef SENCA_BSDF
#define SENCA_BSDF 0          // gl/glsl_library.h GlslBsdf
#endif
#ifndef SENCA_REFLECTION
#define SENCA_REFLECTION 0    // 0 none, 1 mix, 2 add, 3 multiply
#endif
#ifndef SENCA_FRESNEL
#define SENCA_FRESNEL 0
#endif
#ifndef SENCA_ENVIRONMENT_MAP
#define SENCA_ENVIRONMENT_MAP 0  // 0: a constant sky
#endif
#ifndef SENCA_SHADOWS
#define SENCA_SHADOWS 0       // some light has a shadow map
#endif

// A light (gl/gpu_scene.h GpuLight): position.w is the type (0 directional, 1 point, 2 spot),
// attenuation = (k_c, k_l, k_q, cos cutoff), spot = (exponent, 0 no cone / 1 cone / 2 cone with a
// penumbra, the penumbra ramp's scale and offset), direction.w the light's shadow map (-1: none).
struct SencaLight {
    vec4 position;
    vec4 direction;
    vec4 ambient;
    vec4 diffuse;
    vec4 specular;
    vec4 attenuation;
    vec4 spot;
};
layout(std430, binding = 0) readonly buffer SencaLightBuffer { SencaLight senca_lights[]; };

// A material (gl/gpu_scene.h GpuMaterial): ambient.w shininess, diffuse.w the bsdf code,
// specular.w GGX alpha, coat_f0 and base the microfacet coat and base (w: Oren-Nayar's A and B).
struct SencaMaterial {
    vec4 ambient;
    vec4 diffuse;
    vec4 specular;
    vec4 emission;
    vec4 coat_f0;
    vec4 base;
    vec4 reflectivity;  // rho, w: the reflection roughness
    vec4 reflection;    // x: 0 none, 1 mix, 2 add, 3 multiply; y: Fresnel
};
layout(std430, binding = 1) readonly buffer SencaMaterialBuffer { SencaMaterial senca_materials[]; };

uniform int u_light_count;        // the lights in the buffer (it holds at least one entry)
uniform int u_material;           // this draw's material
uniform vec3 u_global_ambient;    // G_a
uniform vec3 u_eye;               // the camera position (a local viewer)
uniform vec3 u_toward_viewer;     // v for a viewer at infinity: eye space +z in world space
uniform bool u_local_viewer;
uniform bool u_blinn;             // specular = "blinn"
uniform bool u_clamp;             // the classic mode's clamp to [0, 1]
uniform bool u_two_sided;
uniform bool u_orthographic;      // the camera's: the reflected view vector is u_toward_viewer
uniform vec3 u_environment_color; // a constant sky: the [environment] colour, else the background
)glsl";

const std::string_view kGlslLighting = R"glsl(
// shading/lanes.h power: x^e by repeated squaring for whole e in [0, 128], else pow; x^0 = 1.
float senca_power(float x, float e) {
    if (e >= 0.0 && e <= 128.0 && e == float(int(e))) {
        uint n = uint(e);
        float result = 1.0, base = x;
        while (n != 0u) {
            if ((n & 1u) != 0u) result *= base;
            base *= base;
            n >>= 1u;
        }
        return result;
    }
    return pow(x, e);
}

// shading/reflectance.h, formula by formula.
float senca_schlick_weight(float cos_theta) {
    float m = 1.0 - clamp(cos_theta, 0.0, 1.0);
    float m2 = m * m;
    return m2 * m2 * m;
}
float senca_ggx_d(float cos_m, float sin2_m, float alpha) {
    float a2 = alpha * alpha;
    float t = a2 * cos_m * cos_m + sin2_m;
    return a2 / (SENCA_PI * t * t);
}
float senca_ggx_lambda(float cos_w, float alpha) {
    float c2 = cos_w * cos_w;
    float x = alpha * alpha * max(1.0 - c2, 0.0) / c2;
    float lambda = x / (2.0 * (sqrt(1.0 + x) + 1.0));
    return c2 > 0.0 ? lambda : uintBitsToFloat(0x7F800000u);
}
float senca_ggx_g2(float cos_a, float cos_b, float alpha) {
    float lo = min(cos_a, cos_b), hi = max(cos_a, cos_b);
    return 1.0 / (1.0 + (senca_ggx_lambda(lo, alpha) + senca_ggx_lambda(hi, alpha)));
}
float senca_oren_nayar_factor(float n_dot_l, float n_dot_v, float l_dot_v, float a, float b) {
    float s = max(l_dot_v - n_dot_l * n_dot_v, 0.0);
    float t = max(n_dot_l, n_dot_v);
    return a + b * (t > 0.0 ? s / t : 0.0);
}
float senca_phong_lobe(float cos_alpha, float exponent) {
    float n = max(0.0, exponent);
    return (n + 2.0) * (0.5 / SENCA_PI) * senca_power(max(cos_alpha, 0.0), n);
}

// What gpu_scene.cpp computes once per material from roughness, metallic, p_d and p_s
// (shading/reflectance.h roughness_to_alpha, oren_nayar_coefficients, microfacet_parameters),
// for a material whose parameters vary over the surface (texture nodes).
void senca_derive_parameters(inout SencaMaterial m, float roughness, float metallic) {
    m.specular.w = clamp(roughness * roughness, 1e-3, 1.0);
    float s2 = roughness * roughness;
    m.coat_f0.w = 1.0 - 0.5 * s2 / (s2 + 0.33);
    m.base.w = 0.45 * s2 / (s2 + 0.09);
    int kind = int(m.reflection.z);
    if (kind == 0) {
        m.coat_f0.rgb = m.specular.rgb;
        m.base.rgb = vec3(0.0);
    } else if (kind == 1) {
        m.coat_f0.rgb = vec3(0.04) * (1.0 - metallic) + m.diffuse.rgb * metallic;
        m.base.rgb = m.diffuse.rgb * (1.0 - metallic);
    } else {
        m.coat_f0.rgb = m.specular.rgb;
        m.base.rgb = m.diffuse.rgb;
    }
}

// shading/lighting.h LightingTerms.
struct SencaTerms {
    vec3 emission;
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    vec3 reflection;
};

// The visible share of light i at p (normal n): the shadow maps' answer, 1 where a light casts
// none (each program defines it: gl/gl_programs.cpp).
float senca_visibility(int light, vec3 p, vec3 n);
// The environment reflection joined to the terms (below).
void senca_reflect_environment(inout SencaTerms t, vec3 p, vec3 n, SencaMaterial m);

// shading/lighting.cpp LightingModel::evaluate_of: the terms at world point p with unit normal n
// (or zero), used as given.
SencaTerms senca_evaluate(vec3 p, vec3 n, SencaMaterial m) {
    SencaTerms t;
    t.emission = m.emission.rgb;
    t.ambient = m.ambient.rgb * u_global_ambient;
    t.diffuse = vec3(0.0);
    t.specular = vec3(0.0);
    t.reflection = vec3(0.0);
    vec3 v = u_local_viewer ? normalize(u_eye - p) : u_toward_viewer;
    float shininess = m.ambient.w;
    float alpha = m.specular.w;
    for (int i = 0; i < u_light_count; ++i) {
        SencaLight light = senca_lights[i];
        vec3 l;
        float att = 1.0;
        if (light.position.w == 0.0) {
            l = -light.direction.xyz;
        } else {
            vec3 to_light = light.position.xyz - p;
            float d = sqrt(dot(to_light, to_light));
            l = to_light * (d > 0.0 ? 1.0 / d : 0.0);
            att = 1.0 / (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
        }
        float spot = 1.0;
        if (light.spot.y != 0.0) {
            float cos_angle = -dot(l, light.direction.xyz);
            spot = cos_angle >= light.attenuation.w ? senca_power(max(cos_angle, 0.0), light.spot.x) : 0.0;
            if (light.spot.y == 2.0) {
                float ramp = clamp(cos_angle * light.spot.z + light.spot.w, 0.0, 1.0);
                spot = spot * (ramp * ramp);
            }
        }
        float scale = att * spot;
        if (scale == 0.0) continue;
        t.ambient += light.ambient.rgb * m.ambient.rgb * scale;
        float n_dot_l = dot(n, l);
        if (!(n_dot_l > 0.0)) continue;
        float direct_scale = scale;
#if SENCA_SHADOWS
        if (light.direction.w >= 0.0) {
            float visible = senca_visibility(i, p, n);
            if (!(visible > 0.0)) continue;
            direct_scale = scale * visible;
        }
#endif
        float lit_scale = direct_scale * n_dot_l;
#if SENCA_BSDF == 0
        {
            t.diffuse += light.diffuse.rgb * m.diffuse.rgb * lit_scale;
            float cos_spec;
            if (u_blinn) {
                cos_spec = dot(n, normalize(l + v));
            } else {
                vec3 r = n * (2.0 * n_dot_l) - l;
                cos_spec = dot(r, v);
            }
            float spec = senca_power(max(cos_spec, 0.0), shininess);
            t.specular += light.specular.rgb * m.specular.rgb * (direct_scale * spec);
        }
#else
        float n_dot_v = max(dot(n, v), 1e-4);
#if SENCA_BSDF == 1
        t.diffuse += light.diffuse.rgb * m.diffuse.rgb * lit_scale;
#elif SENCA_BSDF == 2
        float factor = senca_oren_nayar_factor(n_dot_l, n_dot_v, dot(l, v), m.coat_f0.w, m.base.w);
        t.diffuse += light.diffuse.rgb * m.diffuse.rgb * (lit_scale * factor);
#elif SENCA_BSDF == 3
        t.diffuse += light.diffuse.rgb * m.diffuse.rgb * lit_scale;
        vec3 r = n * (2.0 * n_dot_l) - l;
        float lobe = SENCA_PI * senca_phong_lobe(dot(r, v), shininess);
        t.specular += light.specular.rgb * m.specular.rgb * (lit_scale * lobe);
#else
        {
            vec3 sum = l + v;
            float sum_length = sqrt(dot(sum, sum));
            vec3 h = sum * (sum_length > 0.0 ? 1.0 / sum_length : 0.0);
            float n_dot_h = dot(n, h);
            vec3 nxh = cross(n, h);
            float d = n_dot_h > 0.0 ? senca_ggx_d(n_dot_h, dot(nxh, nxh), alpha) : 0.0;
            float g2 = senca_ggx_g2(n_dot_l, n_dot_v, alpha);
            float cos_oh = min(0.5 * sum_length, 1.0);
            float w = senca_schlick_weight(cos_oh);
            float common_factor = lit_scale * (SENCA_PI * 0.25) * d * g2 / (n_dot_l * n_dot_v);
            vec3 f0 = m.coat_f0.rgb;
            vec3 fresnel = f0 + (1.0 - f0) * w;
            t.specular += fresnel * (light.specular.rgb * common_factor);
            vec3 base = m.base.rgb;
            if (base.x > 0.0 || base.y > 0.0 || base.z > 0.0) {
                float w_lo = senca_schlick_weight(min(n_dot_l, n_dot_v));
                float w_hi = senca_schlick_weight(max(n_dot_l, n_dot_v));
                vec3 transmitted = (1.0 - (f0 + (1.0 - f0) * w_lo)) * (1.0 - (f0 + (1.0 - f0) * w_hi));
                t.diffuse += transmitted * (light.diffuse.rgb * base * lit_scale);
            }
        }
#endif
#endif
    }
    senca_reflect_environment(t, p, n, m);
    return t;
}

// shading/environment_map.h EnvironmentMap: the equirectangular map's levels (level 0 the map,
// 1..6 prefiltered on the CPU for roughness k / 6), bilinear between texel centres, wrapping in
// u and clamped in v, times the intensity; or a constant sky (u_environment_color, intensity
// included) where there is no map.
uniform float u_environment_scale;     // the intensity
uniform float u_environment_rotation;  // radians about +y
layout(binding = 9) uniform sampler2D u_environment_level0;
layout(binding = 10) uniform sampler2D u_environment_level1;
layout(binding = 11) uniform sampler2D u_environment_level2;
layout(binding = 12) uniform sampler2D u_environment_level3;
layout(binding = 13) uniform sampler2D u_environment_level4;
layout(binding = 14) uniform sampler2D u_environment_level5;
layout(binding = 15) uniform sampler2D u_environment_level6;

vec3 senca_environment_texel(int k, ivec2 at) {
    switch (k) {
        case 0: return texelFetch(u_environment_level0, at, 0).rgb;
        case 1: return texelFetch(u_environment_level1, at, 0).rgb;
        case 2: return texelFetch(u_environment_level2, at, 0).rgb;
        case 3: return texelFetch(u_environment_level3, at, 0).rgb;
        case 4: return texelFetch(u_environment_level4, at, 0).rgb;
        case 5: return texelFetch(u_environment_level5, at, 0).rgb;
        default: return texelFetch(u_environment_level6, at, 0).rgb;
    }
}
ivec2 senca_environment_size(int k) {
    switch (k) {
        case 0: return textureSize(u_environment_level0, 0);
        case 1: return textureSize(u_environment_level1, 0);
        case 2: return textureSize(u_environment_level2, 0);
        case 3: return textureSize(u_environment_level3, 0);
        case 4: return textureSize(u_environment_level4, 0);
        case 5: return textureSize(u_environment_level5, 0);
        default: return textureSize(u_environment_level6, 0);
    }
}

// atan2(y, x) to about 1e-7 radians. GLSL's atan and acos may be far coarser (llvmpipe's are off
// by about 1e-4), which moves an environment lookup by a visible fraction of a texel: the odd
// polynomial of Abramowitz and Stegun 4.4.49 on [0, 1] (|error| <= 2e-8), with x <-> 1/x and
// the quadrants by symmetry.
float senca_atan2(float y, float x) {
    float ax = abs(x), ay = abs(y);
    float lo = min(ax, ay), hi = max(ax, ay);
    if (hi == 0.0) return 0.0;
    float t = lo / hi, t2 = t * t;
    float p = ((((((( 0.0028662257 * t2 - 0.0161657367) * t2 + 0.0429096138) * t2 - 0.0752896400) * t2
                 + 0.1065626393) * t2 - 0.1420889944) * t2 + 0.1999355085) * t2 - 0.3333314528) * t2 + 1.0;
    float a = t * p;
    if (ay > ax) a = 0.5 * SENCA_PI - a;
    if (x < 0.0) a = SENCA_PI - a;
    return y < 0.0 ? -a : a;
}

// scene/environment.h: R_y(-rotation) d, then u = 0.5 + atan2(x, -z) / (2 pi), v = acos(y) / pi
// (acos(y) = atan2(sqrt((1 - y)(1 + y)), y)).
vec3 senca_environment_lookup(int k, vec3 d) {
    float c = cos(-u_environment_rotation), s = sin(-u_environment_rotation);
    vec3 m = vec3(c * d.x + s * d.z, d.y, -s * d.x + c * d.z);
    float y = clamp(m.y, -1.0, 1.0);
    vec2 uv = vec2(0.5 + senca_atan2(m.x, -m.z) * (0.5 / SENCA_PI), senca_atan2(sqrt((1.0 - y) * (1.0 + y)), y) / SENCA_PI);
    ivec2 size = senca_environment_size(k);
    float fs_ = uv.x * float(size.x) - 0.5, ft_ = uv.y * float(size.y) - 0.5;
    float fs = floor(fs_), ft = floor(ft_);
    float ax = fs_ - fs, ay = ft_ - ft;
    // (GLSL leaves % of a negative operand undefined: wrap by floor instead.)
    int xi = int(fs);
    int x0 = xi - size.x * int(floor(float(xi) / float(size.x))), x1 = x0 + 1 == size.x ? 0 : x0 + 1;
    int y0 = clamp(int(ft), 0, size.y - 1), y1 = clamp(int(ft) + 1, 0, size.y - 1);
    vec3 t00 = senca_environment_texel(k, ivec2(x0, y0)), t10 = senca_environment_texel(k, ivec2(x1, y0));
    vec3 t01 = senca_environment_texel(k, ivec2(x0, y1)), t11 = senca_environment_texel(k, ivec2(x1, y1));
    vec3 top = t00 + (t10 - t00) * ax, bottom = t01 + (t11 - t01) * ax;
    return (top + (bottom - top) * ay) * u_environment_scale;
}

// The radiance from direction d (the background), and prefiltered for a roughness (mirrors).
vec3 senca_environment_radiance(vec3 d) {
#if SENCA_ENVIRONMENT_MAP
    return senca_environment_lookup(0, d);
#else
    return u_environment_color;
#endif
}
vec3 senca_environment(vec3 r, float roughness) {
#if !SENCA_ENVIRONMENT_MAP
    return u_environment_color;
#endif
    float t = clamp(roughness, 0.0, 1.0) * 6.0;
    int k = min(int(t), 5);
    float f = t - float(k);
    vec3 a = senca_environment_lookup(k, r);
    if (f == 0.0) return a;
    vec3 b = senca_environment_lookup(k + 1, r);
    return a + (b - a) * f;
}

// LightingModel::reflect_environment: the environment reflection joined to the local terms.
void senca_reflect_environment(inout SencaTerms t, vec3 p, vec3 n, SencaMaterial m) {
#if SENCA_REFLECTION != 0
    const int mode = SENCA_REFLECTION;
    vec3 rho = m.reflectivity.rgb;
    vec3 v = u_orthographic ? u_toward_viewer : normalize(u_eye - p);
    float n_dot_v = dot(n, v);
    vec3 r = n * (2.0 * n_dot_v) - v;
    vec3 e = senca_environment(r, m.reflectivity.w);
    float has_normal = dot(n, n) > 0.0 ? 1.0 : 0.0;
#if SENCA_FRESNEL
    vec3 w = (rho + (1.0 - rho) * senca_schlick_weight(n_dot_v)) * has_normal;
#else
    vec3 w = rho * has_normal;
#endif
    if (mode == 2) {
        t.reflection = e * w;
        return;
    }
    vec3 local = t.emission + t.ambient + t.diffuse + t.specular;
    t.reflection = mode == 1 ? e * w : local * (e * w);
    vec3 keep = 1.0 - w;
    t.emission *= keep;
    t.ambient *= keep;
    t.diffuse *= keep;
    t.specular *= keep;
#endif
}

// LightingModel::finish: the sum, clamped to [0, 1] in the classic mode.
vec3 senca_finish(SencaTerms t) {
    vec3 c = t.emission + t.ambient + t.diffuse + t.specular + t.reflection;
    return u_clamp ? clamp(c, 0.0, 1.0) : c;
}
)glsl";

const std::string_view kGlslFog = R"glsl(
// shading/fog.h FogModel: mode 0 none, 1 linear, 2 exp, 3 exp2, 4 height.
uniform int u_fog_mode;
uniform bool u_fog_radial;
uniform vec3 u_fog_color;
uniform vec4 u_fog;          // start, end, density, falloff
uniform float u_fog_height;
uniform vec3 u_camera_forward;

float senca_fog_factor(vec3 p) {
    if (u_fog_mode == 4) {
        float length_to_eye = length(p - u_eye);
        float x = u_fog.w * (p.y - u_eye.y);
        // (1 - e^(-x)) / x; GLSL has no expm1, so its series near 0 (error below x^3 / 24).
        float mean_density = abs(x) < 1e-2 ? 1.0 - 0.5 * x + x * x / 6.0 : -(exp(-x) - 1.0) / x;
        float tau = u_fog.z * length_to_eye * exp(-u_fog.w * (u_eye.y - u_fog_height)) * mean_density;
        return clamp(exp(-tau), 0.0, 1.0);
    }
    vec3 d = p - u_eye;
    float z = u_fog_radial ? length(d) : abs(dot(d, u_camera_forward));
    float f = 1.0;
    if (u_fog_mode == 1) f = (u_fog.y - z) / (u_fog.y - u_fog.x);
    else if (u_fog_mode == 2) f = exp(-u_fog.z * z);
    else if (u_fog_mode == 3) { float dz = u_fog.z * z; f = exp(-dz * dz); }
    return clamp(f, 0.0, 1.0);
}

vec3 senca_apply_fog(vec3 lit, vec3 p) {
    if (u_fog_mode == 0) return lit;
    float f = senca_fog_factor(p);
    return lit * f + u_fog_color * (1.0 - f);
}
)glsl";

const std::string_view kGlslShadows = R"glsl(
// A shadow map view (gl/gl_shadows.h GpuShadowView): the light's frame and map; origin.w 1 for a
// perspective map, right.w the half extent, up.w the near plane, forward.w the size in texels.
struct SencaShadowView {
    vec4 origin;
    vec4 right;
    vec4 up;
    vec4 forward;
};
layout(std430, binding = 7) readonly buffer SencaShadowViews { SencaShadowView senca_shadow_views[]; };
layout(binding = 8) uniform sampler2DArray u_shadow_maps;  // one layer per view, keys in .r
uniform vec3 u_shadow;  // bias, normal offset (in texels), filter

vec3 senca_to_light(SencaShadowView v, vec3 p) {
    vec3 q = p - v.origin.xyz;
    return vec3(dot(q, v.right.xyz), dot(q, v.up.xyz), dot(q, v.forward.xyz));
}

float senca_shadow_lit(int layer, int size, int x, int y, float key) {
    if (x < 0 || y < 0 || x >= size || y >= size) return 1.0;
    return key <= texelFetch(u_shadow_maps, ivec3(x, y, layer), 0).r ? 1.0 : 0.0;
}

// ShadowMaps::visibility: the view of the point (a cube's face of the major axis), the normal
// offset and depth bias in texels of the map at the point, then percentage-closer filtering.
float senca_visibility(int light, vec3 p, vec3 n) {
    SencaLight l = senca_lights[light];
    int layer = int(l.direction.w);
    if (layer < 0) return 1.0;
    if (int(l.ambient.w) == 6) {
        vec3 d = p - l.position.xyz;
        vec3 a = abs(d);
        if (a.x >= a.y && a.x >= a.z) layer += d.x >= 0.0 ? 0 : 1;
        else if (a.y >= a.z) layer += d.y >= 0.0 ? 2 : 3;
        else layer += d.z >= 0.0 ? 4 : 5;
    }
    SencaShadowView v = senca_shadow_views[layer];
    bool perspective = v.origin.w != 0.0;
    float half_extent = v.right.w, near = v.up.w;
    int size = int(v.forward.w);
    vec3 local = senca_to_light(v, p);
    if (perspective && !(local.z > near)) return 1.0;
    float texel = 2.0 * half_extent * (perspective ? local.z : 1.0) / float(size);
    vec3 offset_local = senca_to_light(v, p + n * (u_shadow.y * texel));
    if (perspective && !(offset_local.z > near)) return 1.0;
    float x = offset_local.x, y = offset_local.y;
    if (perspective) {
        x /= offset_local.z;
        y /= offset_local.z;
    }
    float half_size = 0.5 * float(size);
    float s = (x / half_extent + 1.0) * half_size, t = (1.0 - y / half_extent) * half_size;
    float reference = offset_local.z - u_shadow.x * texel;
    if (perspective && !(reference > 0.0)) return 1.0;
    float key = perspective ? -1.0 / reference : reference;
    int k = int(u_shadow.z);
    if (k == 0) return senca_shadow_lit(layer, size, int(floor(s)), int(floor(t)), key);
    float u = s - 0.5 - 0.5 * float(k - 1), w = t - 0.5 - 0.5 * float(k - 1);
    int x0 = int(floor(u)), y0 = int(floor(w));
    float fx = u - float(x0), fy = w - float(y0);
    float sum = 0.0;
    for (int j = 0; j <= k; ++j) {
        float wy = j == 0 ? 1.0 - fy : (j == k ? fy : 1.0);
        float row = 0.0;
        for (int i = 0; i <= k; ++i) {
            float wx = i == 0 ? 1.0 - fx : (i == k ? fx : 1.0);
            row += wx * senca_shadow_lit(layer, size, x0 + i, y0 + j, key);
        }
        sum += wy * row;
    }
    return sum / float(k * k);
}
)glsl";

const std::string_view kGlslShadowDepthVertex = R"glsl(
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec2 a_texcoord;
uniform vec3 u_origin, u_right, u_up, u_forward;
uniform bool u_perspective;
uniform float u_half_extent, u_near;
// An orthographic map's key d is linear on the map and in clip space alike, so it survives
// clipping; a perspective map's 1/d is gl_FragCoord.w in the fragment shader (w = d), which a
// varying could not be at the new vertices a near-plane clip makes.
noperspective out float v_value;
// A cut-out's texture coordinate and point at the texel centre: perspective-correct in the
// light's view, so the point of the triangle the texel sees (raster/shadow_maps.cpp CutOut).
out vec2 v_texcoord;
out vec3 v_world;
void main() {
    vec3 q = a_position - u_origin;
    vec3 local = vec3(dot(q, u_right), dot(q, u_up), dot(q, u_forward));
    v_texcoord = a_texcoord;
    v_world = a_position;
    // Window x = s and y = t of raster/shadow_maps.cpp to_map: y_ndc = -y / e (t grows downward).
    if (u_perspective) {
        // w = d; clip z = d - 2 near: z_ndc >= -1 exactly where d >= near (the near plane).
        gl_Position = vec4(local.x / u_half_extent, -local.y / u_half_extent, local.z - 2.0 * u_near, local.z);
        v_value = 1.0 / local.z;
    } else {
        gl_Position = vec4(local.x / u_half_extent, -local.y / u_half_extent, 0.0, 1.0);
        v_value = local.z;
    }
}
)glsl";

const std::string_view kGlslShadowDepthFragment = R"glsl(
uniform bool u_perspective;
noperspective in float v_value;
in vec2 v_texcoord;
in vec3 v_world;
layout(location = 0) out float o_key;  // the nearer key stays: MIN blending
void main() {
#ifdef SENCA_MASKED
    // A cut-out casts a shadow only where its surface exists, point-sampled at the texel's point.
    vec2 uv = senca_triangle_textured[u_first_triangle + gl_PrimitiveID] != 0u ? v_texcoord : vec2(0.0);
    if (!senca_present(senca_point_sample(uv, v_world))) discard;
#endif
    o_key = u_perspective ? -gl_FragCoord.w : v_value;
}
)glsl";

}  // namespace senca::gl
