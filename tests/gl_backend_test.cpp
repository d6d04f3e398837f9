// The GL backend (src/gl/) against the C++ it repeats.
//
//   Functions  a compute shader evaluates the GLSL lighting model (gl/glsl_library.cpp) and fog
//              on a grid of points, normals, lights, materials (every bsdf, shininess 1..128)
//              and settings, and the results are compared with LightingModel::evaluate and
//              FogModel::factor_at (shading/). Tolerance: 2e-4 of max(1, |value|) per term;
//              both sides are float, the GPU's sqrt, exp and pow (non-integer exponents) are
//              not correctly rounded (GLSL 4.50 section 4.7.1 allows 3 ulp for sqrt, (3 + 2|x|)
//              ulp for exp), and the errors of a sum of up to six lights add up.
//   Images     every scene of scenes/ without the features the backend does not draw yet, by
//              `raster` and `gl` at one sample per pixel in each method: at least 99 % of the
//              pixels within 2/255 in every channel (8-bit, the scene's encoding), and every
//              pixel beyond that within one pixel of a silhouette (a coverage edge of either
//              image; the background is set to pure green, which no case draws, to find them)
//              or of a step of 32/255 or more in the raster image (a spot cone's rim: there the
//              lighting model is discontinuous and one ulp of a cosine decides), or within 3
//              pixels of a shadow's edge (the boundary of where shadows change the raster
//              image): the GPU draws the shadow maps with GL's fill rule, the CPU with inclusive
//              edges, so a texel on a triangle's edge may differ and the filtered share with it.
//              The GPU interpolates attributes in float by its own plane equations, the CPU by
//              edge functions on snapped vertices: they differ in the last bits inside a
//              triangle and by a pixel's coverage on its edges.
//
// SENCA_GL_TEST_KEEP=DIR writes both images of every case there.
// Without an OpenGL 4.5 context the tests skip, except in CI (CI set), where they fail.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "core/error.h"
#include "core/image.h"
#include "core/image_file.h"
#include "core/tone_map.h"
#include "gl/gl_context.h"
#include "gl/gl_programs.h"
#include "gl/gl_renderer.h"
#include "gl/gl_textures.h"
#include "gl/glsl_library.h"
#include "gl/gpu_scene.h"
#include "raster/rasterizer.h"
#include "render/renderer.h"
#include "render/scene_overrides.h"
#include "scene/primitives.h"
#include "scene/scene_loader.h"
#include "scene/vertex_colors.h"
#include "shading/environment_map.h"
#include "shading/fog.h"
#include "shading/lighting.h"
#include "test_support.h"

using namespace senca;

namespace {

using test::Agreement;
using test::compare_images;

std::vector<std::string> scene_files();  // scenes/*.toml, sorted

// ---- Function level --------------------------------------------------------------------------

struct Probe {
    Vec3 p, n;
    int material;
};

constexpr const char* kProbeShader = R"glsl(
layout(local_size_x = 64) in;
struct SencaProbe { vec4 p; vec4 n; };  // n.w: the material
layout(std430, binding = 2) readonly buffer Probes { SencaProbe probes[]; };
layout(std430, binding = 3) writeonly buffer Results { vec4 results[]; };  // 6 per probe
uniform int u_probes;
void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_probes) return;
    SencaProbe probe = probes[i];
    SencaTerms t = senca_evaluate(probe.p.xyz, probe.n.xyz, senca_materials[int(probe.n.w)]);
    results[6 * i + 0] = vec4(t.emission, 0.0);
    results[6 * i + 1] = vec4(t.ambient, 0.0);
    results[6 * i + 2] = vec4(t.diffuse, 0.0);
    results[6 * i + 3] = vec4(t.specular, 0.0);
    results[6 * i + 4] = vec4(senca_finish(t), 0.0);
    results[6 * i + 5] = vec4(senca_fog_factor(probe.p.xyz), 0.0, 0.0, 0.0);
}
)glsl";

// The scene the functions are probed in: every light type and every bsdf.
Scene probe_scene() {
    Scene scene;
    scene.camera.position = {0.3f, 1.5f, 6.0f};
    scene.camera.look_at = {0, 0, 0};
    scene.shading.global_ambient = {0.1f, 0.12f, 0.15f};
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = normalize(Vec3{-0.4f, -1.0f, -0.3f});
    sun.diffuse = {0.9f, 0.8f, 0.7f};
    sun.specular = {1, 1, 1};
    sun.ambient = {0.05f, 0.05f, 0.05f};
    Light lamp;
    lamp.type = LightType::Point;
    lamp.position = {1.5f, 2.0f, 1.0f};
    lamp.diffuse = {0.6f, 0.7f, 1.0f};
    lamp.constant_attenuation = 0.5f, lamp.linear_attenuation = 0.2f, lamp.quadratic_attenuation = 0.05f;
    Light spot;
    spot.type = LightType::Spot;
    spot.position = {-1.0f, 3.0f, 0.5f};
    spot.direction = normalize(Vec3{0.3f, -1.0f, -0.1f});
    spot.cutoff_degrees = 35.0f;
    spot.exponent = 12.0f;
    spot.diffuse = {1.0f, 0.9f, 0.6f};
    Light soft = spot;
    soft.position = {1.0f, 2.5f, -0.5f};
    soft.direction = normalize(Vec3{-0.2f, -1.0f, 0.2f});
    soft.exponent = 0.0f;
    soft.inner_cutoff_degrees = 20.0f;
    soft.cutoff_degrees = 40.0f;
    scene.lights = {sun, lamp, spot, soft};
    const ScatteringModel models[] = {ScatteringModel::Auto,      ScatteringModel::Lambert,  ScatteringModel::OrenNayar,
                                      ScatteringModel::Phong,     ScatteringModel::Conductor, ScatteringModel::Plastic,
                                      ScatteringModel::MetallicRoughness};
    const float shininess[] = {1, 5, 17.5f, 32, 77, 128};
    for (ScatteringModel model : models)
        for (float f : shininess) {
            Material m;
            m.bsdf = model;
            m.ambient = {0.2f, 0.15f, 0.1f};
            m.diffuse = {0.7f, 0.5f, 0.3f};
            m.specular = {0.6f, 0.6f, 0.5f};
            m.emission = {0.02f, 0.0f, 0.01f};
            m.shininess = f;
            m.roughness = 0.1f + f / 160.0f;
            m.metallic = f / 128.0f;
            scene.materials.push_back(m);
        }
    // Mirrors of the constant sky: each combine mode, with and without Fresnel, and a bsdf mirror.
    const ReflectionMode modes[] = {ReflectionMode::Mix, ReflectionMode::Add, ReflectionMode::Multiply};
    for (int k = 0; k < 6; ++k) {
        Material m;
        m.diffuse = {0.4f, 0.5f, 0.6f};
        m.specular = {0.5f, 0.5f, 0.5f};
        m.shininess = 20;
        m.reflectivity = {0.3f, 0.5f, 0.7f};
        m.reflection_mode = modes[k % 3];
        m.fresnel = k >= 3;
        scene.materials.push_back(m);
    }
    Material mirror;
    mirror.bsdf = ScatteringModel::Mirror;
    mirror.specular = {0.9f, 0.85f, 0.8f};
    scene.materials.push_back(mirror);
    scene.output.background = {0.3f, 0.6f, 0.9f};
    scene.fog.color = {0.5f, 0.6f, 0.7f};
    scene.fog.start = 1, scene.fog.end = 12, scene.fog.density = 0.15f;
    scene.fog.height = 0.5f, scene.fog.falloff = 0.8f;
    return scene;
}

std::vector<Probe> probes_for(const Scene& scene) {
    std::vector<Probe> probes;
    int material = 0;
    for (int ix = -3; ix <= 3; ++ix)
        for (int iz = -3; iz <= 3; ++iz)
            for (int k = 0; k < 6; ++k) {
                const Vec3 p{0.7f * ix, 0.3f * float(k % 3) - 0.3f, 0.7f * iz};
                const float a = 0.9f * float(k) + 0.3f * float(ix), b = 0.5f * float(iz);
                const Vec3 n = normalize(Vec3{std::cos(a) * std::sin(b + 1.2f), std::cos(b + 1.2f), std::sin(a) * std::sin(b + 1.2f)});
                probes.push_back({p, n, material});
                material = (material + 1) % int(scene.materials.size());
            }
    probes.push_back({{0, 0, 0}, {0, 0, 0}, 0});  // a zero normal lights only ambient and emission
    return probes;
}

float worst_relative(const Color& gpu, const Color& cpu) {
    float worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(gpu[c] - cpu[c]) / std::max(1.0f, std::abs(cpu[c])));
    return worst;
}

// Evaluates the GLSL library at the probes in every combination of settings and checks it against
// LightingModel and FogModel.
TEST(GlFunctions, LightingAndFogMatchTheCpp) {
    REQUIRE_GL_CONTEXT(context);
    Scene scene = probe_scene();
    const std::vector<Probe> probes = probes_for(scene);
    // One program per material variant, as the renderer compiles them (gl/gl_programs.h).
    std::map<gl::ProgramVariant, GLuint> programs;
    std::vector<gl::ProgramVariant> probe_variant;
    for (const Probe& pr : probes) {
        const gl::ProgramVariant variant = gl::material_variant(gl::ProgramVariant{}, scene.materials[size_t(pr.material)]);
        probe_variant.push_back(variant);
        if (programs.count(variant)) continue;
        std::string text = gl::program_header(variant) + std::string(gl::kGlslFog) + kProbeShader;
        text.erase(text.find("#define SENCA_PHONG 1\n"), std::string("#define SENCA_PHONG 1\n").size());
        programs[variant] = gl::compile_compute_program(text, "the function probe");
    }
    std::vector<float> probe_data;
    for (const Probe& pr : probes) probe_data.insert(probe_data.end(), {pr.p.x, pr.p.y, pr.p.z, 0, pr.n.x, pr.n.y, pr.n.z, float(pr.material)});
    GLuint buffers[4];
    glCreateBuffers(4, buffers);
    glNamedBufferData(buffers[2], GLsizeiptr(probe_data.size() * sizeof(float)), probe_data.data(), GL_STATIC_DRAW);
    glNamedBufferData(buffers[3], GLsizeiptr(probes.size() * 6 * 16), nullptr, GL_DYNAMIC_READ);
    for (int b = 0; b < 4; ++b) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, GLuint(b), buffers[b]);

    float worst_term = 0, worst_fog = 0;
    int cases = 0;
    for (int settings = 0; settings < 16; ++settings) {
        scene.shading.specular = settings & 1 ? SpecularModel::Blinn : SpecularModel::Phong;
        scene.shading.local_viewer = settings & 2;
        scene.shading.clamp = settings & 4;
        scene.fog.mode = (settings >> 2) % 4 == 0 ? FogMode::Linear
                         : (settings >> 2) % 4 == 1 ? FogMode::Exp
                         : (settings >> 2) % 4 == 2 ? FogMode::Exp2
                                                    : FogMode::Height;
        scene.fog.distance = settings & 8 ? FogDistance::Radial : FogDistance::Planar;
        const std::vector<gl::GpuLight> lights = gl::gpu_lights(scene);
        const std::vector<gl::GpuMaterial> materials = gl::gpu_materials(scene);
        glNamedBufferData(buffers[0], GLsizeiptr(lights.size() * sizeof(gl::GpuLight)), lights.data(), GL_STATIC_DRAW);
        glNamedBufferData(buffers[1], GLsizeiptr(materials.size() * sizeof(gl::GpuMaterial)), materials.data(), GL_STATIC_DRAW);
        std::vector<float> out(probes.size() * 24);
        for (const auto& [variant, program] : programs) {
            auto set_int = [&](const char* name, int v) { glProgramUniform1i(program, glGetUniformLocation(program, name), v); };
            auto set_vec3 = [&](const char* name, Vec3 v) { glProgramUniform3f(program, glGetUniformLocation(program, name), v.x, v.y, v.z); };
            set_int("u_probes", int(probes.size()));
            set_int("u_light_count", int(lights.size()));
            set_vec3("u_global_ambient", scene.shading.global_ambient);
            set_vec3("u_eye", scene.camera.position);
            set_vec3("u_toward_viewer", -scene.camera.forward());
            set_vec3("u_camera_forward", scene.camera.forward());
            set_int("u_local_viewer", scene.shading.local_viewer);
            set_int("u_blinn", scene.shading.specular == SpecularModel::Blinn);
            set_int("u_clamp", scene.shading.clamp);
            set_int("u_orthographic", 0);
            set_vec3("u_environment_color", scene.output.background);
            const int mode = scene.fog.mode == FogMode::Linear ? 1 : scene.fog.mode == FogMode::Exp ? 2 : scene.fog.mode == FogMode::Exp2 ? 3 : 4;
            set_int("u_fog_mode", mode);
            set_int("u_fog_radial", scene.fog.distance == FogDistance::Radial);
            glProgramUniform4f(program, glGetUniformLocation(program, "u_fog"), scene.fog.start, scene.fog.end, scene.fog.density,
                               scene.fog.falloff);
            glProgramUniform1f(program, glGetUniformLocation(program, "u_fog_height"), scene.fog.height);
            glUseProgram(program);
            glDispatchCompute(GLuint((probes.size() + 63) / 64), 1, 1);
            glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
            std::vector<float> variant_out(probes.size() * 24);
            glGetNamedBufferSubData(buffers[3], 0, GLsizeiptr(variant_out.size() * sizeof(float)), variant_out.data());
            for (size_t i = 0; i < probes.size(); ++i)
                if (probe_variant[i] == variant) std::copy_n(&variant_out[24 * i], 24, &out[24 * i]);
        }
        const EnvironmentMap sky(scene.output.background);
        const LightingModel lighting(scene, nullptr, &sky);
        const FogModel fog(scene.fog, scene.camera);
        for (size_t i = 0; i < probes.size(); ++i) {
            const Probe& pr = probes[i];
            const Material& m = scene.materials[size_t(pr.material)];
            const LightingTerms t = lighting.evaluate(pr.p, pr.n, m);
            auto gpu = [&](int k) { return Color{out[24 * i + 4 * k], out[24 * i + 4 * k + 1], out[24 * i + 4 * k + 2]}; };
            const Color cpu[5] = {t.emission, t.ambient, t.diffuse, t.specular, lighting.finish(t)};
            for (int k = 0; k < 5; ++k) {
                const float e = worst_relative(gpu(k), cpu[k]);
                worst_term = std::max(worst_term, e);
                EXPECT_LE(e, 2e-4f) << "settings " << settings << " probe " << i << " term " << k << " bsdf "
                                    << int(m.bsdf) << " shininess " << m.shininess << ": gpu " << gpu(k).x << " "
                                    << gpu(k).y << " " << gpu(k).z << ", cpu " << cpu[k].x << " " << cpu[k].y << " "
                                    << cpu[k].z;
            }
            const float fog_error = std::abs(out[24 * i + 20] - fog.factor_at(pr.p));
            worst_fog = std::max(worst_fog, fog_error);
            EXPECT_LE(fog_error, 2e-5f) << "settings " << settings << " probe " << i;
            ++cases;
        }
    }
    std::printf("gl functions: %d probes, worst term error %.3g (relative), worst fog factor error %.3g\n", cases,
                worst_term, worst_fog);
    glDeleteBuffers(4, buffers);
    for (const auto& [variant, program] : programs) glDeleteProgram(program);
}

// The environment lookups (shading/environment_map.h): a map of sharp random texels, turned and
// scaled, looked up along directions all over the sphere at roughness 0 .. 1 on the GPU and by
// EnvironmentMap::prefiltered. A lookup point off by e texels moves a value by e times the
// contrast of neighbouring texels (here up to 1): the bound 1e-4 allows e = 1e-4 texels (the
// GLSL library's own atan2 keeps it near 1e-5; GLSL's atan on llvmpipe would be 2e-3).
TEST(GlFunctions, EnvironmentLookupsMatchTheCpp) {
    REQUIRE_GL_CONTEXT(context);
    Scene scene;
    Environment environment;
    environment.image = Image(96, 48);
    uint32_t state = 12345;
    for (Color& c : environment.image.pixels)
        for (int k = 0; k < 3; ++k) {
            state = state * 1664525u + 1013904223u;
            c[k] = float(state >> 8) / float(1 << 24);
        }
    environment.intensity = 1.7f;
    environment.rotation_degrees = 33.0f;
    scene.environment = environment;
    const EnvironmentMap map(*scene.environment);
    gl::GlRenderer renderer(scene, context);  // uploads nothing for an empty mesh but makes the programs' textures
    gl::ProgramVariant variant;
    variant.environment_map = true;
    const std::string source = gl::program_header(variant) + R"glsl(
layout(local_size_x = 64) in;
layout(std430, binding = 2) readonly buffer Directions { vec4 directions[]; };  // w: roughness
layout(std430, binding = 3) writeonly buffer Results { vec4 results[]; };
uniform int u_count;
void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_count) return;
    results[i] = vec4(senca_environment(directions[i].xyz, directions[i].w), 0.0);
}
)glsl";
    std::string text = source;
    text.erase(text.find("#define SENCA_PHONG 1\n"), std::string("#define SENCA_PHONG 1\n").size());
    const GLuint program = gl::compile_compute_program(text, "the environment probe");
    std::vector<float> directions;
    std::vector<Vec3> dirs;
    std::vector<float> roughness;
    for (int i = 0; i < 4000; ++i) {
        const float z = 1.0f - 2.0f * (float(i) + 0.5f) / 4000.0f, phi = 2.39996323f * float(i);
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        const Vec3 d{r * std::cos(phi), z, r * std::sin(phi)};
        const float rough = float(i % 8) / 7.0f;
        dirs.push_back(d);
        roughness.push_back(rough);
        directions.insert(directions.end(), {d.x, d.y, d.z, rough});
    }
    GLuint buffers[2];
    glCreateBuffers(2, buffers);
    glNamedBufferData(buffers[0], GLsizeiptr(directions.size() * sizeof(float)), directions.data(), GL_STATIC_DRAW);
    glNamedBufferData(buffers[1], GLsizeiptr(dirs.size() * 16), nullptr, GL_DYNAMIC_READ);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, buffers[0]);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, buffers[1]);
    RenderOutput ignored = renderer.render(RenderOptions{});  // binds the environment's levels
    glProgramUniform1i(program, glGetUniformLocation(program, "u_count"), int(dirs.size()));
    glProgramUniform1f(program, glGetUniformLocation(program, "u_environment_scale"), environment.intensity);
    glProgramUniform1f(program, glGetUniformLocation(program, "u_environment_rotation"), radians(environment.rotation_degrees));
    glUseProgram(program);
    glDispatchCompute(GLuint((dirs.size() + 63) / 64), 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<float> out(dirs.size() * 4);
    glGetNamedBufferSubData(buffers[1], 0, GLsizeiptr(out.size() * sizeof(float)), out.data());
    float worst = 0;
    for (size_t i = 0; i < dirs.size(); ++i) {
        const Color cpu = map.prefiltered(dirs[i], roughness[i]);
        for (int k = 0; k < 3; ++k) {
            const float e = std::abs(out[4 * i + size_t(k)] - cpu[k]) / environment.intensity;
            worst = std::max(worst, e);
            EXPECT_LE(e, 1e-4f) << "direction " << i << " roughness " << roughness[i];
        }
    }
    std::printf("gl environment: %zu lookups, worst difference %.3g (of texel contrast up to 1)\n", dirs.size(), worst);
    glDeleteBuffers(2, buffers);
    glDeleteProgram(program);
}

// ---- Image level -----------------------------------------------------------------------------
// The comparison is test::compare_images (tests/test_support.h), which
// tests/gl_conformance_test.cpp uses on the conformance matrix too.

class GlScenes : public ::testing::TestWithParam<std::string> {};

TEST_P(GlScenes, AgreeWithTheRasterizer) {
    REQUIRE_GL_CONTEXT(context);
    Scene scene = load_scene(test::source_dir() + "/scenes/" + GetParam());
    SceneOverrides size;
    size.width = 240;
    size.height = int(std::lround(240.0 * scene.output.height / scene.output.width));
    size.samples = 1;
    apply_overrides(scene, size);
    scene.output.background = {0, 1, 0};
    const Scene loaded = scene;
    for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
        scene = loaded;
        scene.shading.method = method;
        RenderOutput cpu = Rasterizer(scene).render(RenderOptions{});
        gl::GlRenderer renderer(scene, context);
        RenderOutput gpu = renderer.render(RenderOptions{});
        Scene without_shadows = scene;
        without_shadows.shadows.enabled = false;
        const RenderOutput unshadowed = Rasterizer(without_shadows).render(RenderOptions{});
        const Agreement r = compare_images(cpu.color, gpu.color, scene, &unshadowed.color);
        std::printf("gl image: %s %s psnr=%.1f dB within2=%.3f%% max=%d beyond-edges=%d covered=%.1f%%\n",
                    GetParam().c_str(), method_name(method), r.psnr, 100 * r.within, r.max_difference, r.beyond_edges,
                    100 * r.covered);
        if (const char* keep = std::getenv("SENCA_GL_TEST_KEEP")) {
            const std::string stem = std::string(keep) + "/" + GetParam().substr(0, GetParam().size() - 5) + "-" + method_name(method);
            write_image(stem + "-raster.png", cpu.color, scene.output.encoding);
            write_image(stem + "-gl.png", gpu.color, scene.output.encoding);
        }
        EXPECT_GE(r.within, 0.99) << method_name(method);
        EXPECT_EQ(r.beyond_edges, 0) << method_name(method) << r.listed_examples();
        EXPECT_GT(r.covered, 0.01) << method_name(method);
    }
}

std::vector<std::string> scene_files() {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(test::source_dir() + "/scenes"))
        if (entry.path().extension() == ".toml") names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

INSTANTIATE_TEST_SUITE_P(Scenes, GlScenes, ::testing::ValuesIn(scene_files()), [](const auto& info) {
    std::string name = info.param.substr(0, info.param.size() - 5);
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
});

}  // namespace

namespace {

// ---- The generated shaders, validated by the reference compiler ------------------------------

// Every program variant's stages through glslangValidator (Debian's glslang-tools), the Khronos
// reference front end: a shader that only one driver accepts fails here.
TEST(GlShaders, EveryVariantValidates) {
    if (test::run_command("command -v glslangValidator").exit_code != 0) {
        if (std::getenv("CI")) FAIL() << "glslangValidator is missing (scripts/install-deps.sh installs glslang-tools)";
        GTEST_SKIP() << "glslangValidator is missing";
    }
    const std::string dir = test::scratch_dir();
    std::vector<std::string> paths;
    auto add = [&](const std::string& name, const std::string& text) { paths.push_back(test::write_file(dir, name, text)); };
    // Each method with each toggle, then each material family and reflection with and without an
    // environment map and shadows.
    std::vector<gl::ProgramVariant> variants;
    for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
        for (int flags = 0; flags < 8; ++flags) {
            gl::ProgramVariant v;
            v.method = method;
            v.screen_interpolation = flags & 1;
            v.passes = flags & 2;
            v.provoking_vertex = flags & 4;
            if (v.provoking_vertex && method != ShadingMethod::Flat) continue;
            variants.push_back(v);
        }
        for (int bsdf = 0; bsdf <= 4; ++bsdf)
            for (int reflection = 0; reflection <= 3; ++reflection)
                for (int scene_flags = 0; scene_flags < 4; ++scene_flags) {
                    gl::ProgramVariant v;
                    v.method = method;
                    v.bsdf = bsdf;
                    v.reflection = reflection;
                    v.fresnel = reflection == 3;
                    v.environment_map = scene_flags & 1;
                    v.shadows = scene_flags & 2;
                    variants.push_back(v);
                }
    }
    for (size_t i = 0; i < variants.size(); ++i) {
        const gl::ProgramSources sources = gl::program_sources(variants[i]);
        const std::string stem = "variant-" + std::to_string(i);
        add(stem + ".vert", sources.vertex);
        add(stem + ".frag", sources.fragment);
        if (!sources.geometry.empty()) add(stem + ".geom", sources.geometry);
    }
    // Every material of every scene in scenes/ with its texture nodes, in each method, as the
    // renderer would compile it (and a cut-out's shadow-map program).
    int scene_programs = 0;
    for (const std::string& name : scene_files()) {
        const Scene scene = load_scene(test::source_dir() + "/scenes/" + name);
        for (const Material& material : scene.materials) {
            if (!gl::has_parameter_textures(material)) continue;
            const std::unique_ptr<gl::GlMaterialTextures> textures = gl::material_glsl(material);
            for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
                gl::ProgramVariant v;
                v.method = method;
                v = gl::material_variant(v, material);
                v.textures_key = textures->key;
                v.textures_source = &textures->source;
                v.perturbs_normal = textures->perturbs_normal && method != ShadingMethod::Gouraud;
                v.masked = textures->masked;
                v.shadows = true;
                v.environment_map = bool(scene.environment);
                const gl::ProgramSources sources = gl::program_sources(v);
                const std::string stem = "scene-" + std::to_string(scene_programs++);
                add(stem + ".vert", sources.vertex);
                add(stem + ".frag", sources.fragment);
                if (!sources.geometry.empty()) add(stem + ".geom", sources.geometry);
            }
            if (textures->masked) {
                const gl::ProgramSources depth = gl::shadow_depth_sources(&textures->source);
                add("scene-" + std::to_string(scene_programs++) + "-depth.frag", depth.fragment);
            }
        }
    }
    EXPECT_GE(scene_programs, 20);
    for (int images : {1, 7}) {
        const gl::ProgramSources sum = gl::accumulate_sources(images);
        add("sum-" + std::to_string(images) + ".vert", sum.vertex);
        add("sum-" + std::to_string(images) + ".frag", sum.fragment);
    }
    for (int flags = 0; flags < 4; ++flags)
        add("background-" + std::to_string(flags) + ".frag", gl::background_sources(flags & 1, flags & 2).fragment);
    const gl::ProgramSources depth = gl::shadow_depth_sources();
    add("shadow-depth.vert", depth.vertex);
    add("shadow-depth.frag", depth.fragment);
    // glslangValidator compiles each file of one invocation on its own (no -l: no linking).
    std::string command = "glslangValidator";
    for (const std::string& path : paths) command += " '" + path + "'";
    const test::CommandResult r = test::run_command(command);
    EXPECT_EQ(r.exit_code, 0) << r.output.substr(0, 4000);
    const int validated = int(paths.size());
    EXPECT_GE(validated, 300);
    std::printf("glslangValidator: %d shader stages valid\n", validated);
}

}  // namespace

namespace {

// Supersampling draws the rasterizer's sample pattern (the frame once per sample, shifted), and
// the passes are the same terms: both against the rasterizer, with the image test's criterion.
TEST(GlImages, SamplesAndPassesAgreeWithTheRasterizer) {
    REQUIRE_GL_CONTEXT(context);
    Scene scene = load_scene(test::source_dir() + "/scenes/demo.toml");
    SceneOverrides size;
    size.width = 192, size.height = 108;
    apply_overrides(scene, size);
    scene.shadows.enabled = false;
    scene.output.background = {0, 1, 0};
    for (int samples : {1, 4, 16})
        for (ShadingMethod method : {ShadingMethod::Gouraud, ShadingMethod::Phong}) {
            scene.output.samples = samples;
            scene.shading.method = method;
            RenderOptions options;
            options.passes = true;
            const RenderOutput cpu = Rasterizer(scene).render(options);
            gl::GlRenderer renderer(scene, context);
            const RenderOutput gpu = renderer.render(options);
            const Image RenderOutput::*images[] = {&RenderOutput::color,    &RenderOutput::ambient,
                                                   &RenderOutput::diffuse,  &RenderOutput::specular,
                                                   &RenderOutput::emission, &RenderOutput::reflection,
                                                   &RenderOutput::background};
            const char* names[] = {"color", "ambient", "diffuse", "specular", "emission", "reflection", "background"};
            for (int i = 0; i < 7; ++i) {
                Image a = cpu.*images[i], b = gpu.*images[i];
                if (i > 0 && i < 6) {
                    // The passes have no background: give both the test's green where nothing is drawn.
                    for (size_t p = 0; p < a.pixels.size(); ++p)
                        if (cpu.color.pixels[p].x == 0 && cpu.color.pixels[p].y == 1 && cpu.color.pixels[p].z == 0) {
                            a.pixels[p] = {0, 1, 0};
                            b.pixels[p] = gpu.color.pixels[p].x == 0 && gpu.color.pixels[p].y == 1 ? Color{0, 1, 0} : b.pixels[p];
                        }
                }
                const Agreement r = compare_images(a, b, scene);
                std::printf("gl samples: demo %s %d samples %s psnr=%.1f dB within2=%.3f%% max=%d\n", method_name(method),
                            samples, names[i], r.psnr, 100 * r.within, r.max_difference);
                EXPECT_GE(r.within, 0.99) << names[i] << " at " << samples << " samples";
                EXPECT_EQ(r.beyond_edges, 0) << names[i] << " at " << samples << " samples" << r.listed_examples();
            }
        }
}

// A material's own environment (MTL refl: scene/material.h) is mirrored in place of the scene's,
// in every method; two mirror spheres side by side, one with its own map (red above the horizon,
// blue below) and one reflecting the scene's (green above, yellow below), against the rasterizer.
TEST(GlImages, MaterialsOwnEnvironmentsAreMirrored) {
    REQUIRE_GL_CONTEXT(context);
    auto two_colours = [](Color above, Color below) {
        Environment e;
        e.image = Image(64, 32);
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 64; ++x) e.image.at(x, y) = y < 16 ? above : below;
        return e;
    };
    Scene scene;
    scene.output.width = 240;
    scene.output.height = 120;
    scene.output.samples = 1;
    scene.output.background = {0, 1, 0};
    scene.camera.position = {0, 0, 6};
    scene.camera.look_at = {0, 0, 0};
    scene.camera.fov_y_degrees = 30;
    scene.shading.global_ambient = Color(0.0f);
    scene.environment = two_colours({0, 0.8f, 0}, {0.8f, 0.8f, 0});
    Material own, shared;
    own.name = "own";
    shared.name = "shared";
    for (Material* m : {&own, &shared}) {
        m->ambient = m->diffuse = Color(0.05f);
        m->specular = Color(0.0f);
        m->reflectivity = Color(1.0f);
    }
    own.reflection_environment = std::make_shared<const Environment>(two_colours({0.8f, 0, 0}, {0, 0, 0.8f}));
    scene.materials = {own, shared};
    Mesh left = make_icosphere(4), right = make_icosphere(4);
    transform_mesh(left, Mat4::translate({-1.2f, 0, 0}));
    transform_mesh(right, Mat4::translate({1.2f, 0, 0}));
    left.material_ids.assign(left.triangle_count(), 0);
    right.material_ids.assign(right.triangle_count(), 1);
    append_mesh(left, right);
    scene.mesh = left;
    const Scene loaded = scene;
    for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
        scene = loaded;
        scene.shading.method = method;
        const RenderOutput cpu = Rasterizer(scene).render(RenderOptions{});
        gl::GlRenderer renderer(scene, context);
        const RenderOutput gpu = renderer.render(RenderOptions{});
        const Agreement r = compare_images(cpu.color, gpu.color, scene);
        std::printf("gl image: own environments %s psnr=%.1f dB within2=%.3f%% max=%d beyond-edges=%d\n",
                    method_name(method), r.psnr, 100 * r.within, r.max_difference, r.beyond_edges);
        EXPECT_GE(r.within, 0.99) << method_name(method);
        EXPECT_EQ(r.beyond_edges, 0) << method_name(method) << r.listed_examples();
        // Each sphere shows its own environment: red and blue on the left, green and yellow on the
        // right (where the lower half reflects what lies below the horizon).
        int red_left = 0, blue_left = 0, red_right = 0, green_right = 0;
        for (int y = 0; y < 120; ++y)
            for (int x = 0; x < 240; ++x) {
                const Color c = gpu.color.at(x, y);
                const bool left_half = x < 120;
                if (c.x > 0.5f && c.y < 0.2f && c.z < 0.2f) (left_half ? red_left : red_right)++;
                if (left_half && c.z > 0.5f && c.x < 0.2f && c.y < 0.2f) blue_left++;
                if (!left_half && c.y > 0.5f && c.y < 0.95f && c.x < 0.2f && c.z < 0.2f && y > 20 && y < 100 && x > 150 && x < 210) green_right++;
            }
        EXPECT_GT(red_left, 500) << method_name(method);
        EXPECT_GT(blue_left, 500) << method_name(method);
        EXPECT_EQ(red_right, 0) << method_name(method);
        EXPECT_GT(green_right, 500) << method_name(method);
    }
}

// Screen-linear Gouraud (interpolation = "screen") evaluates a fragment's triangle's vertices again
// with its own screen weights: the normal and bump maps tilt their normals there as in the
// vertex shader (the hammered sphere of scenes/textures.toml is bump-mapped), in one image with
// the rasterizer's.
TEST(GlImages, ScreenInterpolatedGouraudTiltsTheVertexNormals) {
    REQUIRE_GL_CONTEXT(context);
    Scene scene = load_scene(test::source_dir() + "/scenes/textures.toml");
    SceneOverrides size;
    size.width = 240, size.height = 180, size.samples = 1;
    apply_overrides(scene, size);
    scene.output.background = {0, 1, 0};
    scene.shading.method = ShadingMethod::Gouraud;
    scene.shading.interpolation = Interpolation::Screen;
    const RenderOutput cpu = Rasterizer(scene).render(RenderOptions{});
    gl::GlRenderer renderer(scene, context);
    const RenderOutput gpu = renderer.render(RenderOptions{});
    Scene without_shadows = scene;
    without_shadows.shadows.enabled = false;
    const RenderOutput unshadowed = Rasterizer(without_shadows).render(RenderOptions{});
    const Agreement r = compare_images(cpu.color, gpu.color, scene, &unshadowed.color);
    std::printf("gl image: textures.toml screen-linear Gouraud psnr=%.1f dB within2=%.3f%% max=%d beyond-edges=%d\n", r.psnr,
                100 * r.within, r.max_difference, r.beyond_edges);
    EXPECT_GE(r.within, 0.99);
    EXPECT_EQ(r.beyond_edges, 0) << r.listed_examples();
}

// Lights and materials are read at every frame: an edit between two frames is drawn by the next.
TEST(GlImages, ChangesBetweenFramesAreDrawn) {
    REQUIRE_GL_CONTEXT(context);
    Scene scene = load_scene(test::source_dir() + "/scenes/demo.toml");
    SceneOverrides size;
    size.width = 160, size.height = 90, size.samples = 1;
    apply_overrides(scene, size);
    scene.shadows.enabled = false;
    gl::GlRenderer renderer(scene, context);
    const RenderOutput before = renderer.render(RenderOptions{});
    scene.lights[0].diffuse = scene.lights[0].diffuse * 0.25f;
    scene.materials[0].diffuse = {0.1f, 0.9f, 0.2f};
    scene.camera.position = scene.camera.position + Vec3{0.3f, 0.2f, 0.0f};
    const RenderOutput after = renderer.render(RenderOptions{});
    gl::GlRenderer fresh(scene, context);
    const RenderOutput expected = fresh.render(RenderOptions{});
    ASSERT_EQ(after.color.pixels.size(), expected.color.pixels.size());
    size_t changed = 0;
    for (size_t i = 0; i < after.color.pixels.size(); ++i) {
        for (int c = 0; c < 3; ++c) ASSERT_EQ(after.color.pixels[i][c], expected.color.pixels[i][c]) << "pixel " << i;
        changed += !(after.color.pixels[i].x == before.color.pixels[i].x && after.color.pixels[i].y == before.color.pixels[i].y);
    }
    EXPECT_GT(changed, after.color.pixels.size() / 4);
}

// Vertex colours (scene/vertex_colors.h) are a vertex attribute: the demo scene with a colour
// per vertex made of its position (every material, the textured ones too, gets its coloured
// variant), drawn by raster and gl in each method, the flat one at the centroid and at the
// provoking vertex, and with screen-linear interpolation: the image test's criterion.
TEST(GlImages, VertexColoursAgreeWithTheRasterizer) {
    REQUIRE_GL_CONTEXT(context);
    Scene scene = load_scene(test::source_dir() + "/scenes/demo.toml");
    SceneOverrides size;
    size.width = 192, size.height = 108, size.samples = 1;
    apply_overrides(scene, size);
    scene.shadows.enabled = false;
    scene.output.background = {0, 1, 0};
    scene.fog.mode = FogMode::None;
    const size_t materials = scene.materials.size();
    for (const Vec3& p : scene.mesh.positions)
        scene.mesh.colors.push_back({0.5f + 0.5f * std::sin(2.0f * p.x), 0.5f + 0.5f * std::cos(3.0f * p.y),
                                     0.5f + 0.5f * std::sin(1.5f * p.z + 1.0f)});
    apply_vertex_colors(scene.mesh, scene.materials);
    ASSERT_GT(scene.materials.size(), materials);
    struct Case {
        const char* name;
        ShadingMethod method;
        FlatSource flat;
        Interpolation interpolation;
    };
    for (const Case& c : {Case{"flat", ShadingMethod::Flat, FlatSource::Centroid, Interpolation::Perspective},
                          Case{"flat provoking-vertex", ShadingMethod::Flat, FlatSource::ProvokingVertex, Interpolation::Perspective},
                          Case{"gouraud", ShadingMethod::Gouraud, FlatSource::Centroid, Interpolation::Perspective},
                          Case{"phong", ShadingMethod::Phong, FlatSource::Centroid, Interpolation::Perspective},
                          Case{"gouraud screen", ShadingMethod::Gouraud, FlatSource::Centroid, Interpolation::Screen},
                          Case{"phong screen", ShadingMethod::Phong, FlatSource::Centroid, Interpolation::Screen}}) {
        scene.shading.method = c.method;
        scene.shading.flat = c.flat;
        scene.shading.interpolation = c.interpolation;
        const Image cpu = Rasterizer(scene).render(RenderOptions{}).color;
        const Image gpu = gl::GlRenderer(scene, context).render(RenderOptions{}).color;
        const Agreement r = compare_images(cpu, gpu, scene);
        std::printf("gl vertex colours: demo %s psnr=%.1f dB within2=%.3f%% max=%d\n", c.name, r.psnr, 100 * r.within,
                    r.max_difference);
        EXPECT_GE(r.within, 0.99) << c.name;
        EXPECT_EQ(r.beyond_edges, 0) << c.name << r.listed_examples();
    }
    // And the colours count: without them the image differs.
    Scene plain = load_scene(test::source_dir() + "/scenes/demo.toml");
    apply_overrides(plain, size);
    plain.shadows.enabled = false;
    plain.output.background = {0, 1, 0};
    plain.fog.mode = FogMode::None;
    plain.shading.method = ShadingMethod::Phong;
    const Agreement colours = compare_images(gl::GlRenderer(scene, context).render(RenderOptions{}).color,
                                             gl::GlRenderer(plain, context).render(RenderOptions{}).color, plain);
    EXPECT_LT(colours.within, 0.5);
}

// ---- The command line -----------------------------------------------------------------------

std::string quote(const std::string& s) { return "'" + s + "'"; }

TEST(GlCommand, RendersComparesAndReports) {
    REQUIRE_GL_CONTEXT(context);
    const std::string dir = test::scratch_dir();
    const std::string demo = quote(test::source_dir() + "/scenes/demo.toml");
    test::CommandResult r = test::run_senca_on_gl("render " + demo + " --backend gl --size 160x90 --repeat 3 --passes -o " +
                                            quote(dir + "/gl.png"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* key : {"load_ms=", "upload_ms=", "render_ms_median=", "gpu_ms_median="})
        EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
    for (const char* name : {"gl.png", "gl-ambient.png", "gl-diffuse.png", "gl-specular.png", "gl-emission.png",
                             "gl-reflection.png", "gl-background.png"})
        EXPECT_TRUE(test::file_exists(dir + "/" + name)) << name;

    r = test::run_senca_on_gl("compare " + demo + " --backends raster,gl --size 160x90 --quiet -o " + quote(dir + "/both.png"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(test::file_exists(dir + "/both.png"));

    r = test::run_senca_on_gl("info --gl");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* key : {"platform:", "vendor:", "renderer:", "version:    4."})
        EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
}

TEST(GlCommand, RefusesWhatItCannotDo) {
    const std::string dir = test::scratch_dir();
    const std::string demo = quote(test::source_dir() + "/scenes/demo.toml");
    // An EGL device that does not exist: one line, exit 1, no file.
    test::CommandResult r = test::run_senca_on_gl("render " + demo + " --backend gl --gpu 63 --quiet -o " + quote(dir + "/x.png"));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("senca: --gpu 63"), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(test::file_exists(dir + "/x.png"));
    // --gpu belongs to the GL backend.
    r = test::run_senca("render " + demo + " --gpu 0 --quiet -o " + quote(dir + "/y.png"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("--gpu: chooses the device of --backend gl only"), std::string::npos) << r.output;
    EXPECT_FALSE(test::file_exists(dir + "/y.png"));
}

}  // namespace
