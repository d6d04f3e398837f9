// senca_gl_reference: a senca scene drawn by Mesa's OpenGL through OSMesa (off-screen, the
// llvmpipe driver): the peer senca is checked against (conformance) and timed against
// (benchmarks). Test and bench code; not part of the library.
//
//   senca_gl_reference SCENE -o OUT.png [--glsl] [--size WxH] [--shading M] [--specular S] [--repeat N]
//
// The scene is read by senca's own loader (senca::load_scene), so the world-space mesh,
// normals, materials, lights and camera are the very numbers senca renders. Two modes:
//
//   fixed-function (default)  OpenGL 1.x lighting, evaluated per vertex by Mesa's own
//       fixed-function code: the reference for senca's method = "gouraud" (GL_SMOOTH) and
//       flat = "provoking-vertex" (GL_FLAT), specular = "blinn" (OpenGL has no r.v).
//   --glsl  a GLSL 1.30 program with senca's equation per pixel (reference_shaders.h): the
//       reference for method = "phong", either specular term.
//
// What cannot be mapped is refused with exit status 2 and a one-line reason, never
// approximated silently: samples > 1 (not done: OpenGL's MSAA shades once per pixel unless
// sample shading is on, and its 4x positions are senca's mirrored in y), flat = "centroid"
// (OpenGL has no per-triangle lighting); in the fixed-function mode interpolation =
// "screen", specular = "phong", more than GL_MAX_LIGHTS (8 in Mesa) lights and shininess
// above 128 (GL_SHININESS's range); fog without GL_NV_fog_distance (see the fog setup).
//
// Known differences that remain (measured against senca, 1 sample, linear encoding):
// - float rounding: about 0.3% of pixels differ by 1/255, rarely 2/255;
// - fixed-function exp and radial fog in triangles with vertices behind the eye: Mesa
//   interpolates a per-vertex distance that is not affine there (see the fog setup);
// - radial fog elsewhere: a chord of the distance inside each triangle, at most 1/255 so far;
// - --glsl with interpolation = "screen" (noperspective varyings) in triangles that are
//   clipped. OpenGL clips noperspective varyings so that they stay linear in screen space
//   over the whole triangle; senca gives the vertices it makes by clipping (at the near
//   plane and beyond its 8192-pixel guard band) perspective-correct values. And llvmpipe's
//   clipper (draw_pipe_clip.c, interp()) computes the screen-space t from x/w whenever the
//   clip-space x of the edge's ends differ: 0/0, NaN, drawn black, where both ends lie on
//   one x plane (a polygon clipped at a corner of the view), and inaccurate where the two
//   x/w are close; scenes/interpolation.toml's floor comes out wrong by up to 226/255
//   where a brute-force screen-linear evaluation agrees with senca. So this mode is a
//   reference only for triangles that stay inside the view (a note says so on stderr).
//
// Output: .png/.ppm are the raw bytes of an RGBA8 framebuffer (GL_UNSIGNED_BYTE), i.e.
// senca's encoding = "linear" (the scene's encoding is ignored: OpenGL's default
// framebuffer is linear; compare with scenes that say "linear"). .exr reads a GL_FLOAT
// framebuffer instead, to compare with senca's linear float EXR.
//
// Threads: llvmpipe rasterizes with LP_NUM_THREADS threads (default: one per core), read
// from the environment when the context is created; e.g. LP_NUM_THREADS=2 to match
// senca --threads 2. LP_NUM_THREADS=0 draws on the calling thread only.
//
// --repeat N renders one warm-up frame, then N frames (clear, draw, glFinish) and prints
// load_ms= (scene, context, buffers, shaders) and render_ms_median= on stderr, as senca does.
#define GL_GLEXT_PROTOTYPES 1  // libOSMesa exports the GL 2+ entry points itself
#include <GL/osmesa.h>
#include <GL/glext.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/error.h"
#include "core/image.h"
#include "core/image_file.h"
#include "reference_shaders.h"
#include "scene/scene_loader.h"
#include "shading/lighting.h"

namespace senca::reference {
namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(float), "Vec3 arrays are handed to OpenGL as packed floats");

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

struct Options {
    std::string input, output, size, shading, specular;
    bool glsl = false;
    int repeat = 0;
};

// A scene the reference cannot draw as senca would: exit status 2, like bad input.
[[noreturn]] void refuse(const std::string& why) { throw InputError(why); }

// The same overrides as `senca render`, with the same meaning.
void apply_options(Scene& scene, const Options& options) {
    if (!options.size.empty()) {
        std::smatch m;
        if (!std::regex_match(options.size, m, std::regex(R"((\d{1,6})x(\d{1,6}))")))
            throw InputError("--size: expected WIDTHxHEIGHT, e.g. 800x600, got '" + options.size + "'");
        int w = std::stoi(m[1]), h = std::stoi(m[2]);
        if (w < 1 || h < 1 || w > 16384 || h > 16384 || double(w) * h > 64e6)
            throw InputError("--size: " + options.size + " is out of range (1..16384 per side, at most 64 Mpixels)");
        scene.output.width = w;
        scene.output.height = h;
        if (scene.camera_framed) frame_camera(scene);  // senca re-frames for the new aspect ratio too
    }
    if (options.shading == "flat") scene.shading.method = ShadingMethod::Flat;
    if (options.shading == "gouraud") scene.shading.method = ShadingMethod::Gouraud;
    if (options.shading == "phong") scene.shading.method = ShadingMethod::Phong;
    if (options.specular == "phong") scene.shading.specular = SpecularModel::Phong;
    if (options.specular == "blinn") scene.shading.specular = SpecularModel::Blinn;
}

// The checks that need no GL context.
void check_scene(const Scene& scene, bool glsl) {
    const ShadingSettings& s = scene.shading;
    if (scene.output.samples != 1)
        refuse("samples = " + std::to_string(scene.output.samples) +
               ": the reference draws 1 sample per pixel (OpenGL's MSAA shades once per pixel where senca "
               "shades every sample, at other positions)");
    if (!scene.mesh.has_normals() && scene.mesh.vertex_count() > 0) refuse("the mesh has no vertex normals");
    if (scene.shadows.enabled)
        for (const Light& light : scene.lights)
            if (light.casts_shadows)
                refuse("shadows: OpenGL's lighting has no shadow maps of its own; set [shadows] enabled = false "
                       "(or shadows = false on every [[light]])");
    if (glsl) {
        if (s.method != ShadingMethod::Phong)
            refuse("--glsl shades per pixel: it is the reference for method = \"phong\" (add --shading phong, or "
                   "drop --glsl for gouraud and flat)");
        if (scene.lights.size() > size_t(kMaxShaderLights))
            refuse(std::to_string(scene.lights.size()) + " lights: the --glsl program takes at most " +
                   std::to_string(kMaxShaderLights));
        return;
    }
    for (const Light& light : scene.lights)
        if (light.has_penumbra())
            refuse("inner_cutoff: fixed-function OpenGL's spot has a hard edge (and an exponent); use --glsl, "
                   "which draws glTF's smooth penumbra");
    if (s.method == ShadingMethod::Phong)
        refuse("method = \"phong\": fixed-function OpenGL lights vertices only; use --glsl for per-pixel lighting");
    if (s.method == ShadingMethod::Flat && s.flat == FlatSource::Centroid)
        refuse("flat = \"centroid\": OpenGL's GL_FLAT repeats the provoking vertex's colour and cannot light a "
               "triangle at its centroid with its face normal; use flat = \"provoking-vertex\"");
    if (s.specular == SpecularModel::Phong)
        refuse("specular = \"phong\": fixed-function OpenGL computes Blinn's n.h only; use specular = \"blinn\" "
               "(or --glsl, which does both)");
    if (s.interpolation == Interpolation::Screen)
        refuse("interpolation = \"screen\": fixed-function OpenGL interpolates perspective-correctly only; "
               "use --glsl (noperspective varyings)");
    for (const Material& m : scene.materials)
        if (m.shininess > 128.0f) {
            char value[32];
            std::snprintf(value, sizeof value, "%g", double(m.shininess));
            refuse("material '" + m.name + "': shininess " + value +
                   " is above GL_SHININESS's range [0, 128] (--glsl has no limit)");
        }
}

bool has_extension(const char* name) {
    GLint count = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &count);
    for (GLint i = 0; i < count; ++i)
        if (std::strcmp(reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i))), name) == 0) return true;
    return false;
}

void check_gl(const char* what) {
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        char code[16];
        std::snprintf(code, sizeof code, "0x%04x", unsigned(e));
        throw RenderError(std::string("OpenGL error ") + code + " after " + what);
    }
}

// Column-major for glLoadMatrixf: senca's Mat4 is row-major, so its transpose's rows.
std::vector<float> column_major(const Mat4& m) {
    Mat4 t = m.transposed();
    return {&t.m[0][0], &t.m[0][0] + 16};
}

// Consecutive triangles with one material: one draw call each, in the mesh's order, so the
// depth test meets triangles in senca's submission order (GL_LESS keeps the first of equals).
struct MaterialRun {
    uint32_t first_triangle, triangle_count, material;
};

std::vector<MaterialRun> material_runs(const Mesh& mesh) {
    std::vector<MaterialRun> runs;
    for (uint32_t t = 0; t < mesh.triangle_count(); ++t) {
        if (runs.empty() || runs.back().material != mesh.material_ids[t])
            runs.push_back({t, 0, mesh.material_ids[t]});
        ++runs.back().triangle_count;
    }
    return runs;
}

void draw_run(const MaterialRun& run) {
    glDrawElements(GL_TRIANGLES, GLsizei(run.triangle_count * 3), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(uintptr_t(run.first_triangle) * 3 * sizeof(uint32_t)));
}

// ---- Fixed-function mode ----

void rgba(const Color& c, float out[4]) {
    out[0] = c.x;
    out[1] = c.y;
    out[2] = c.z;
    out[3] = 1.0f;
}

void set_material_fixed(const Material& m) {
    // Both faces: senca lights back faces (two_sided) with the same material.
    float v[4];
    rgba(m.ambient, v);
    glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, v);
    rgba(m.diffuse, v);  // its alpha is the vertex alpha; senca draws opaque
    glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, v);
    rgba(m.specular, v);
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, v);
    rgba(m.emission, v);
    glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, v);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, m.shininess);  // checked <= 128
}

void setup_fixed_function(const Scene& scene, const Mat4& projection, const Mat4& view) {
    const ShadingSettings& s = scene.shading;
    GLint max_lights = 0;
    glGetIntegerv(GL_MAX_LIGHTS, &max_lights);
    if (scene.lights.size() > size_t(max_lights))
        refuse(std::to_string(scene.lights.size()) + " lights: fixed-function OpenGL has GL_MAX_LIGHTS = " +
               std::to_string(max_lights) + " (use --glsl for up to " + std::to_string(kMaxShaderLights) + ")");

    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(column_major(projection).data());
    // The modelview is the view matrix alone: the mesh is already in world space. Lights are
    // specified under it, so OpenGL stores them in eye space exactly where senca has them.
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(column_major(view).data());

    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const Light& light = scene.lights[i];
        const GLenum id = GLenum(GL_LIGHT0 + i);
        glEnable(id);
        float v[4];
        rgba(light.ambient, v);
        glLightfv(id, GL_AMBIENT, v);
        rgba(light.diffuse, v);
        glLightfv(id, GL_DIFFUSE, v);
        rgba(light.specular, v);
        glLightfv(id, GL_SPECULAR, v);
        if (light.type == LightType::Directional) {
            // w = 0: a direction toward the light, transformed as a vector; no attenuation.
            const float position[4] = {-light.direction.x, -light.direction.y, -light.direction.z, 0.0f};
            glLightfv(id, GL_POSITION, position);
        } else {
            const float position[4] = {light.position.x, light.position.y, light.position.z, 1.0f};
            glLightfv(id, GL_POSITION, position);
            glLightf(id, GL_CONSTANT_ATTENUATION, light.constant_attenuation);
            glLightf(id, GL_LINEAR_ATTENUATION, light.linear_attenuation);
            glLightf(id, GL_QUADRATIC_ATTENUATION, light.quadratic_attenuation);
        }
        if (light.type == LightType::Spot) {
            // Same cone: OpenGL's spot_i = max(0, -l.s)^exponent where -l.s >= cos cutoff
            // (Mesa tests cos cutoff < -l.s; the two differ only exactly on the cone).
            const float direction[3] = {light.direction.x, light.direction.y, light.direction.z};
            glLightfv(id, GL_SPOT_DIRECTION, direction);  // transformed by the modelview's 3x3
            glLightf(id, GL_SPOT_CUTOFF, light.cutoff_degrees);
            glLightf(id, GL_SPOT_EXPONENT, light.exponent);
        } else {
            glLightf(id, GL_SPOT_CUTOFF, 180.0f);  // not a spot (senca stores 180 as well)
        }
    }
    float ambient[4];
    rgba(s.global_ambient, ambient);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    // Local viewer: v = unit(eye - p); else OpenGL's v = (0, 0, 1) in eye space, which is
    // senca's -forward in world space.
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, s.local_viewer ? GL_TRUE : GL_FALSE);
    // Two-sided: back faces (clockwise on screen) lit with -n, as senca flips the normal.
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, s.two_sided ? GL_TRUE : GL_FALSE);
    // Specular summed before fog, as senca adds it into the lit colour.
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SINGLE_COLOR);
    glEnable(GL_LIGHTING);
    // senca's normals are unit and the modelview is rigid, so this only removes the float
    // rounding of the view matrix's rotation (a relative change of ~1e-7); enabled so that
    // OpenGL's n is unit whatever that rounding does. senca itself uses the normal as stored.
    glEnable(GL_NORMALIZE);
    // GL_FLAT repeats the last vertex's colour (GL_LAST_VERTEX_CONVENTION, the default),
    // senca's flat = "provoking-vertex" lights indices[3t + 2]; GL_SMOOTH is Gouraud, with
    // colours interpolated perspective-correctly as senca's interpolation = "perspective".
    glShadeModel(s.method == ShadingMethod::Flat ? GL_FLAT : GL_SMOOTH);
    glProvokingVertex(GL_LAST_VERTEX_CONVENTION);
    // Classic mode: OpenGL clamps each vertex's colour to [0, 1] (GL_CLAMP_VERTEX_COLOR,
    // true by default), as senca clamps at the vertex. Unclamped: colours are interpolated
    // and fogged as they are and clamped when the RGBA8 framebuffer stores them, which is
    // when senca's encode_8bit clamps.
    if (!s.clamp) glClampColor(GL_CLAMP_VERTEX_COLOR, GL_FALSE);

    // Fog. Mesa computes the fog distance per vertex (GL_FRAGMENT_DEPTH: from the eye-space
    // position) and the factor per fragment from the interpolated distance; senca measures
    // the distance of every sample. Planar: the eye-space z is affine across a triangle, so
    // interpolating it is exact, but OpenGL's usual |z_eye| (Mesa's default,
    // GL_EYE_PLANE_ABSOLUTE_NV) is not affine across a triangle with vertices behind the eye
    // (a large floor through the near plane: |z| of the vertices interpolated is far too
    // big). So where the formula allows, the signed z_eye (GL_EYE_PLANE; negative in front)
    // is used instead: exp2 squares it, and linear fog takes it with start and end negated,
    // f = (-end - z_eye) / (-end + start) = (end - |z_eye|) / (end - start) in front of the
    // eye. Exp fog needs |z| (exp(-density z_eye) > 1 is clamped to "no fog"), so it keeps
    // the absolute distance and with it that artifact. Radial fog: the distance is not affine,
    // OpenGL interpolates the vertices' distances (a chord), senca measures every sample's, so
    // it differs slightly inside large triangles, and much in triangles through the eye plane.
    const Fog& fog = scene.fog;
    if (fog.mode == FogMode::Height)
        refuse("mode = \"height\" fog: OpenGL's fog has no height falloff; use --glsl, which integrates it per pixel");
    if (fog.mode != FogMode::None) {
        const bool radial = fog.distance == FogDistance::Radial;
        const bool signed_plane = !radial && fog.mode != FogMode::Exp;
        if (!has_extension("GL_NV_fog_distance")) {
            if (radial) refuse("distance = \"radial\" fog needs GL_NV_fog_distance, which this OpenGL lacks");
            if (signed_plane)
                refuse("planar fog needs GL_NV_fog_distance (GL_EYE_PLANE) to be exact, which this OpenGL lacks");
        } else {
            glFogi(GL_FOG_DISTANCE_MODE_NV,
                   radial ? GL_EYE_RADIAL_NV : signed_plane ? GL_EYE_PLANE : GL_EYE_PLANE_ABSOLUTE_NV);
        }
        glEnable(GL_FOG);
        glFogi(GL_FOG_MODE, fog.mode == FogMode::Linear ? GL_LINEAR : fog.mode == FogMode::Exp ? GL_EXP : GL_EXP2);
        glFogf(GL_FOG_START, signed_plane ? -fog.start : fog.start);
        glFogf(GL_FOG_END, signed_plane ? -fog.end : fog.end);
        glFogf(GL_FOG_DENSITY, fog.density);
        float color[4];
        rgba(fog.color, color);
        glFogfv(GL_FOG_COLOR, color);
        glFogi(GL_FOG_COORD_SRC, GL_FRAGMENT_DEPTH);
        glHint(GL_FOG_HINT, GL_NICEST);  // per-fragment factors (Mesa computes them so anyway)
    }
    check_gl("the fixed-function setup");
}

// ---- GLSL mode ----

GLuint compile(GLenum type, const std::string& source) {
    GLuint shader = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096] = {};
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        throw RenderError(std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                          " shader does not compile: " + log);
    }
    return shader;
}

class ShaderProgram {
public:
    explicit ShaderProgram(bool noperspective) {
        const std::string prelude = "#version 130\n#define kMaxLights " + std::to_string(kMaxShaderLights) +
                                    "\n#define INTERP " + (noperspective ? "noperspective" : "") + "\n";
        GLuint vs = compile(GL_VERTEX_SHADER, prelude + kVertexShader);
        GLuint fs = compile(GL_FRAGMENT_SHADER, prelude + kFragmentShader);
        program_ = glCreateProgram();
        glAttachShader(program_, vs);
        glAttachShader(program_, fs);
        glBindAttribLocation(program_, kPosition, "a_position");
        glBindAttribLocation(program_, kNormal, "a_normal");
        glLinkProgram(program_);
        GLint ok = 0;
        glGetProgramiv(program_, GL_LINK_STATUS, &ok);
        if (!ok) {
            char log[4096] = {};
            glGetProgramInfoLog(program_, sizeof log, nullptr, log);
            throw RenderError(std::string("shader program does not link: ") + log);
        }
        glDeleteShader(vs);
        glDeleteShader(fs);
        glUseProgram(program_);
    }

    static constexpr GLuint kPosition = 0, kNormal = 1;

    GLint at(const char* name) const { return glGetUniformLocation(program_, name); }
    void set(const char* name, const Vec3& v) const { glUniform3f(at(name), v.x, v.y, v.z); }
    void set(const char* name, float v) const { glUniform1f(at(name), v); }
    void set(const char* name, int v) const { glUniform1i(at(name), v); }
    void set(const char* name, bool v) const { glUniform1i(at(name), v ? 1 : 0); }

private:
    GLuint program_ = 0;
};

void setup_glsl(const Scene& scene, const Mat4& view_projection, const ShaderProgram& program) {
    const ShadingSettings& s = scene.shading;
    glUniformMatrix4fv(program.at("u_view_projection"), 1, GL_TRUE, &view_projection.m[0][0]);  // row-major

    const size_t n = scene.lights.size();
    std::vector<float> position(4 * n), cos_cutoff(n), exponent(n), penumbra_scale(n), penumbra_offset(n);
    std::vector<Vec3> ambient(n), diffuse(n), specular(n), attenuation(n), direction(n);
    for (size_t i = 0; i < n; ++i) {
        const Light& light = scene.lights[i];
        bool directional = light.type == LightType::Directional;
        Vec3 p = directional ? -light.direction : light.position;
        position[4 * i + 0] = p.x;
        position[4 * i + 1] = p.y;
        position[4 * i + 2] = p.z;
        position[4 * i + 3] = directional ? 0.0f : 1.0f;
        ambient[i] = light.ambient;
        diffuse[i] = light.diffuse;
        specular[i] = light.specular;
        attenuation[i] = {light.constant_attenuation, light.linear_attenuation, light.quadratic_attenuation};
        direction[i] = light.direction;
        // senca's LightingModel: a spot is a spot light with a cutoff below 180, its threshold
        // cos(radians(cutoff)) in float.
        bool is_spot = light.type == LightType::Spot && light.cutoff_degrees < 180.0f;
        cos_cutoff[i] = is_spot ? std::cos(radians(light.cutoff_degrees)) : -2.0f;
        exponent[i] = light.exponent;
        // The penumbra's ramp as senca prepares it (scale 0, offset 1: none).
        const PenumbraRamp ramp = penumbra_ramp(light);
        penumbra_scale[i] = ramp.scale;
        penumbra_offset[i] = ramp.offset;
    }
    if (n > 0) {
        GLsizei count = GLsizei(n);
        glUniform4fv(program.at("u_light_position"), count, position.data());
        glUniform3fv(program.at("u_light_ambient"), count, &ambient[0].x);
        glUniform3fv(program.at("u_light_diffuse"), count, &diffuse[0].x);
        glUniform3fv(program.at("u_light_specular"), count, &specular[0].x);
        glUniform3fv(program.at("u_light_attenuation"), count, &attenuation[0].x);
        glUniform3fv(program.at("u_spot_direction"), count, &direction[0].x);
        glUniform1fv(program.at("u_spot_cos_cutoff"), count, cos_cutoff.data());
        glUniform1fv(program.at("u_spot_exponent"), count, exponent.data());
        glUniform1fv(program.at("u_spot_penumbra_scale"), count, penumbra_scale.data());
        glUniform1fv(program.at("u_spot_penumbra_offset"), count, penumbra_offset.data());
    }
    program.set("u_light_count", int(n));
    program.set("u_global_ambient", s.global_ambient);
    program.set("u_eye", scene.camera.position);
    program.set("u_forward", scene.camera.forward());
    program.set("u_local_viewer", s.local_viewer);
    program.set("u_two_sided", s.two_sided);
    program.set("u_blinn", s.specular == SpecularModel::Blinn);
    program.set("u_clamp", s.clamp);

    const Fog& fog = scene.fog;
    int mode = fog.mode == FogMode::Linear ? 1
               : fog.mode == FogMode::Exp  ? 2
               : fog.mode == FogMode::Exp2 ? 3
               : fog.mode == FogMode::Height ? 4
                                             : 0;
    program.set("u_fog_mode", mode);
    program.set("u_fog_radial", fog.distance == FogDistance::Radial);
    program.set("u_fog_start", fog.start);
    program.set("u_fog_end", fog.end);
    program.set("u_fog_density", fog.density);
    program.set("u_fog_height", fog.height);
    program.set("u_fog_falloff", fog.falloff);
    program.set("u_fog_color", fog.color);
    check_gl("the GLSL setup");
}

void set_material_glsl(const ShaderProgram& program, const Material& m) {
    program.set("u_material_emission", m.emission);
    program.set("u_material_ambient", m.ambient);
    program.set("u_material_diffuse", m.diffuse);
    program.set("u_material_specular", m.specular);
    program.set("u_material_shininess", m.shininess);
}

// ---- The program ----

int run(int argc, char** argv) {
    Options options;
    CLI::App app{"senca_gl_reference: a senca scene drawn by Mesa's OpenGL (OSMesa, llvmpipe)"};
    app.add_option("input", options.input, "scene file (.toml) or mesh (.obj)")->required();
    app.add_option("-o,--output", options.output, "output image: .png or .ppm (RGBA8 framebuffer), .exr (float)")
        ->required();
    app.add_flag("--glsl", options.glsl, "per-pixel lighting by a GLSL program (method = phong)");
    app.add_option("--size", options.size, "image size WxH, e.g. 1920x1080");
    app.add_option("--shading", options.shading, "surface rendering method (overrides the scene)")
        ->check(CLI::IsMember({"flat", "gouraud", "phong"}));
    app.add_option("--specular", options.specular, "specular term (overrides the scene)")
        ->check(CLI::IsMember({"phong", "blinn"}));
    app.add_option("--repeat", options.repeat, "after a warm-up frame render N frames; print render_ms_median")
        ->check(CLI::Range(1, 100000));
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "senca_gl_reference: %s\n", e.what());
        return 2;
    }

    const ImageFormat format = check_output_path(options.output);
    const bool float_buffer = format == ImageFormat::Exr;
    auto load_start = Clock::now();
    Scene scene = load_scene(options.input);
    apply_options(scene, options);
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "senca_gl_reference: warning: %s\n", w.c_str());
    check_scene(scene, options.glsl);
    if (options.glsl && scene.shading.interpolation == Interpolation::Screen)
        std::fprintf(stderr, "senca_gl_reference: note: noperspective varyings are unreliable in triangles llvmpipe "
                             "clips (see the comment at the top of osmesa_reference.cpp)\n");
    if (scene.output.encoding != OutputEncoding::Linear)
        std::fprintf(stderr, "senca_gl_reference: note: the scene says encoding = \"srgb\"; the reference writes the "
                             "framebuffer's linear values (compare with senca's encoding = \"linear\")\n");
    const int width = scene.output.width, height = scene.output.height;
    // The bytes are written through senca's write_image: b / 255 must re-encode to b.
    for (int b = 0; b < 256; ++b)
        if (encode_8bit(float(b) / 255.0f, OutputEncoding::Linear) != b)
            throw RenderError("8-bit value " + std::to_string(b) + " does not survive the round trip through float");

    // llvmpipe allocates large buffers every frame; without these glibc returns them to the
    // kernel (mmap/trim) and every frame page-faults them in again. Set before the context.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);

    // RGBA, 24-bit depth (cleared to 1, GL_LESS), no stencil or accumulation buffer.
    OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!context) throw RenderError("OSMesaCreateContextExt failed");
    struct ContextGuard {
        OSMesaContext c;
        ~ContextGuard() { OSMesaDestroyContext(c); }
    } guard{context};
    std::vector<uint8_t> bytes;
    std::vector<float> floats;
    void* buffer;
    if (float_buffer) {
        floats.assign(size_t(width) * height * 4, 0.0f);
        buffer = floats.data();
    } else {
        bytes.assign(size_t(width) * height * 4, 0);
        buffer = bytes.data();
    }
    if (!OSMesaMakeCurrent(context, buffer, float_buffer ? GL_FLOAT : GL_UNSIGNED_BYTE, width, height))
        throw RenderError("OSMesaMakeCurrent failed for " + std::to_string(width) + "x" + std::to_string(height));

    const Camera& camera = scene.camera;
    const Mat4 projection = camera.projection_matrix(float(width) / float(height));
    const Mat4 view = camera.view();
    const Mat4 view_projection = projection * view;  // senca's product, for the GLSL vertex shader

    // Common state: the whole image, depth test as senca's (GL_LESS, cleared to 1), no dither.
    glViewport(0, 0, width, height);
    glDisable(GL_DITHER);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glClearDepth(1.0);
    const Color& bg = scene.output.background;
    glClearColor(bg.x, bg.y, bg.z, 1.0f);
    // Culling by winding on screen, counter-clockwise = front: senca's "front".
    glFrontFace(GL_CCW);
    if (scene.shading.cull != Culling::None) {
        glEnable(GL_CULL_FACE);
        glCullFace(scene.shading.cull == Culling::Back ? GL_BACK : GL_FRONT);
    }

    // The mesh in buffer objects, uploaded once (senca too keeps its mesh between frames).
    const Mesh& mesh = scene.mesh;
    GLuint buffers[3];
    glGenBuffers(3, buffers);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.positions.size() * sizeof(Vec3)), mesh.positions.data(),
                 GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.normals.size() * sizeof(Vec3)), mesh.normals.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)), mesh.indices.data(),
                 GL_STATIC_DRAW);
    check_gl("uploading the mesh");

    std::optional<ShaderProgram> program;  // the GLSL mode only
    if (options.glsl) {
        program.emplace(scene.shading.interpolation == Interpolation::Screen);
        glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
        glVertexAttribPointer(ShaderProgram::kPosition, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        glEnableVertexAttribArray(ShaderProgram::kPosition);
        glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
        glVertexAttribPointer(ShaderProgram::kNormal, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        glEnableVertexAttribArray(ShaderProgram::kNormal);
        setup_glsl(scene, view_projection, *program);
    } else {
        glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
        glVertexPointer(3, GL_FLOAT, 0, nullptr);
        glEnableClientState(GL_VERTEX_ARRAY);
        glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
        glNormalPointer(GL_FLOAT, 0, nullptr);
        glEnableClientState(GL_NORMAL_ARRAY);
        setup_fixed_function(scene, projection, view);
    }
    const std::vector<MaterialRun> runs = material_runs(mesh);
    double load_ms = ms_since(load_start);

    auto frame = [&] {
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        for (const MaterialRun& run : runs) {
            const Material& m = scene.materials[run.material];
            if (options.glsl)
                set_material_glsl(*program, m);
            else
                set_material_fixed(m);
            draw_run(run);
        }
        glFinish();  // OSMesa's framebuffer is complete in `buffer` after this
    };
    frame();  // the image, and the warm-up frame of --repeat
    check_gl("drawing");
    if (options.repeat > 0) {
        std::vector<double> times;
        for (int i = 0; i < options.repeat; ++i) {
            auto start = Clock::now();
            frame();
            times.push_back(ms_since(start));
        }
        std::sort(times.begin(), times.end());
        size_t n = times.size();
        double median = n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
        std::fprintf(stderr, "load_ms=%.3f\nrender_ms_median=%.3f\n", load_ms, median);
    }

    // OpenGL's row 0 is the bottom one (OSMESA_Y_UP); senca's is the top.
    Image image(width, height);
    for (int y = 0; y < height; ++y) {
        size_t row = size_t(height - 1 - y) * size_t(width) * 4;
        for (int x = 0; x < width; ++x) {
            size_t at = row + size_t(x) * 4;
            if (float_buffer)
                image.at(x, y) = {floats[at], floats[at + 1], floats[at + 2]};
            else  // b / 255 re-encodes to b exactly (checked above)
                image.at(x, y) = {bytes[at] / 255.0f, bytes[at + 1] / 255.0f, bytes[at + 2] / 255.0f};
        }
    }
    glDeleteBuffers(3, buffers);
    write_image(options.output, image, OutputEncoding::Linear);
    return 0;
}

}  // namespace
}  // namespace senca::reference

int main(int argc, char** argv) {
    try {
        return senca::reference::run(argc, argv);
    } catch (const senca::InputError& e) {
        std::fprintf(stderr, "senca_gl_reference: %s\n", e.what());
        return 2;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "senca_gl_reference: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "senca_gl_reference: %s\n", e.what());
        return 1;
    }
}
