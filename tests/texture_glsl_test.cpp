// Texture-node graphs as GLSL (texture/glsl_emitter.h): every example node and every scene's
// material nodes give GLSL that glslangValidator accepts, as a fragment and as a compute shader;
// the key is stable and tells graphs apart; and where Mesa's llvmpipe can be opened (OSMesa, a
// software OpenGL 4.5), the compute shader evaluates each example node at a few thousand points
// and the colours are compared with TextureNode::evaluate, function by function.
#include "texture/glsl_emitter.h"

#include <gtest/gtest.h>

#include <dlfcn.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "scene/scene_loader.h"
#include "test_support.h"
#include "texture/node_parser.h"

using namespace senca;
namespace fs = std::filesystem;

namespace {

TextureNodePtr parse(const std::string& text, TextureCache& cache, const std::string& file = "scene.toml") {
    const toml::table root = toml::parse(text, std::string_view(file));
    const TextureParseContext context{file, fs::path(file).parent_path(), &cache};
    return parse_texture_node(*root.get("diffuse"), "'diffuse'", context);
}

std::vector<fs::path> files_with_extension(const std::string& dir, const std::string& extension) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == extension) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

// docs/textures.md's node files: every kind, as the documentation shows them.
std::vector<fs::path> example_node_files() {
    return files_with_extension(test::source_dir() + "/docs/images/textures", ".toml");
}

// The material parameters a scene's material sets as nodes, as named roots.
std::vector<GlslTextureRoot> material_roots(const Material& m) {
    const MaterialTextures& t = m.textures;
    const std::pair<const char*, const std::shared_ptr<const TextureNode>*> parameters[] = {
        {"ambient", &t.ambient},   {"diffuse", &t.diffuse},     {"specular", &t.specular},
        {"shininess", &t.shininess}, {"emission", &t.emission}, {"roughness", &t.roughness},
        {"metallic", &t.metallic}, {"normal", &t.normal},       {"bump", &t.bump},
        {"displacement", &t.displacement}, {"reflectivity", &t.reflectivity}, {"opacity", &t.opacity}};
    std::vector<GlslTextureRoot> roots;
    for (const auto& [name, node] : parameters)
        if (*node) roots.push_back({name, node->get()});
    return roots;
}

// glslangValidator's verdict on a shader: "" when it is valid, else its output. nullopt when
// the program is missing (the test then skips, or fails where CI is set).
std::optional<std::string> glslang_errors(const std::string& source, const std::string& stage) {
    if (test::run_command("command -v glslangValidator").exit_code != 0) return std::nullopt;
    // SENCA_GLSL_KEEP=DIR keeps the shaders there, to read them.
    static const std::string dir = std::getenv("SENCA_GLSL_KEEP") ? std::getenv("SENCA_GLSL_KEEP") : test::scratch_dir();
    static int count = 0;
    const std::string path = test::write_file(dir, "shader" + std::to_string(count++) + "." + stage, source);
    const test::CommandResult r = test::run_command("glslangValidator '" + path + "'");
    return r.exit_code == 0 ? "" : r.output + "\n" + source;
}

bool require_glslang() {
    if (test::run_command("command -v glslangValidator").exit_code == 0) return true;
    if (std::getenv("CI")) ADD_FAILURE() << "glslangValidator is missing (Debian: glslang-tools, scripts/install-deps.sh)";
    return false;
}

void expect_valid(const GlslTextureProgram& program, const std::string& what) {
    const std::optional<std::string> fragment = glslang_errors(texture_glsl_fragment_shader(program), "frag");
    ASSERT_TRUE(fragment);
    EXPECT_EQ(*fragment, "") << what << " (fragment shader)";
    for (const auto& entry : program.entries) {
        const std::optional<std::string> compute = glslang_errors(texture_glsl_compute_shader(program, entry.name), "comp");
        EXPECT_EQ(compute.value_or(""), "") << what << ", entry " << entry.name << " (compute shader)";
    }
}

}  // namespace

TEST(TextureGlsl, FloatsReadBackExactly) {
    EXPECT_EQ(glsl_float(0.5f), "0.5");
    EXPECT_EQ(glsl_float(8.0f), "8.0");
    EXPECT_EQ(glsl_float(-0.0f), "-0.0");
    EXPECT_EQ(glsl_float(1e-6f), "1e-06");
    std::mt19937 random(7);
    std::uniform_int_distribution<uint32_t> bits;
    for (int i = 0; i < 100000; ++i) {
        uint32_t b = bits(random);
        float f;
        std::memcpy(&f, &b, sizeof f);
        if (!std::isfinite(f)) continue;
        const std::string text = glsl_float(f);
        EXPECT_EQ(float(std::strtod(text.c_str(), nullptr)), f) << text;
        EXPECT_NE(text.find_first_of(".e"), std::string::npos) << text;  // a float literal, not an int
    }
    EXPECT_THROW(glsl_float(std::nanf("")), GlslEmitError);
}

TEST(TextureGlsl, EveryExampleNodeIsValidGlsl) {
    if (!require_glslang()) GTEST_SKIP() << "glslangValidator not installed";
    int count = 0;
    for (const fs::path& file : example_node_files()) {
        TextureCache cache;
        const TextureNodePtr node = load_texture_node_file(file.string(), cache);
        const GlslTextureProgram program = emit_texture_glsl(*node, "example");
        expect_valid(program, file.string());
        if (!program.images.empty())
            expect_valid(emit_texture_glsl(*node, "example", {0, GlslImageLod::Computed}), file.string() + ", computed lod");
        ++count;
    }
    EXPECT_GE(count, 19);
}

TEST(TextureGlsl, EveryMaterialOfEveryShippedSceneIsValidGlsl) {
    if (!require_glslang()) GTEST_SKIP() << "glslangValidator not installed";
    int programs = 0;
    for (const fs::path& file : files_with_extension(test::source_dir() + "/scenes", ".toml")) {
        const Scene scene = load_scene(file.string());
        for (const Material& m : scene.materials) {
            const std::vector<GlslTextureRoot> roots = material_roots(m);
            if (roots.empty()) continue;
            const GlslTextureProgram program = emit_texture_glsl(roots, {2});
            for (size_t i = 0; i < program.images.size(); ++i) EXPECT_EQ(program.images[i].unit, 2 + int(i));
            expect_valid(program, file.string() + ", material " + m.name);
            ++programs;
        }
    }
    EXPECT_GE(programs, 10);  // the gallery alone has half a dozen textured materials
}

TEST(TextureGlsl, KeysAreStableAndTellGraphsApart) {
    TextureCache cache;
    const std::string marble = R"(diffuse = { texture = "marble", scale = 3, frequency = 1.5 })";
    const GlslTextureProgram a = emit_texture_glsl(*parse(marble, cache));
    const GlslTextureProgram b = emit_texture_glsl(*parse(marble, cache));  // another graph, the same structure
    EXPECT_EQ(a.key, b.key);
    EXPECT_EQ(a.key_hash, b.key_hash);
    EXPECT_EQ(a.source, b.source);
    // Another parameter, another kind, another root name: other keys.
    const GlslTextureProgram c = emit_texture_glsl(*parse(R"(diffuse = { texture = "marble", scale = 3, frequency = 1.25 })", cache));
    const GlslTextureProgram d = emit_texture_glsl(*parse(R"(diffuse = { texture = "wood", scale = 3 })", cache));
    const GlslTextureProgram e = emit_texture_glsl(*parse(marble, cache), "bump");
    for (const GlslTextureProgram* other : {&c, &d, &e}) {
        EXPECT_NE(a.key, other->key);
        EXPECT_NE(a.key_hash, other->key_hash);
    }
    // The same node twice, and two structurally equal nodes, are one function.
    const GlslTextureProgram shared = emit_texture_glsl(*parse(
        R"(diffuse = { texture = "mix", a = { texture = "fbm" }, b = { texture = "fbm" }, factor = 0.5 })", cache));
    EXPECT_EQ(shared.node_count, 5);  // the fbms' a (0) and b (1), one fbm, the factor (0.5), the mix
    // The key is readable: kinds, parameters, inputs by id.
    EXPECT_NE(a.key.find("marble vec3(3.0, 3.0, 3.0) vec3(0.0, 0.0, 0.0) senca_marble(q, 1.5, 0.5, 5, 2.0, 0.5, fw)"),
              std::string::npos)
        << a.key;
}

TEST(TextureGlsl, ImagesAreUniformsOutsideTheKey) {
    const fs::path dir = test::source_dir() + "/docs/images/textures";
    TextureCache cache;
    const auto image = [&](const std::string& file, const std::string& extra) {
        return parse("diffuse = { texture = \"image\", file = \"" + file + "\"" + extra + " }", cache,
                     (dir / "scene.toml").string());
    };
    const GlslTextureProgram a = emit_texture_glsl(*image("../demo.png", ", scale = 2"));
    const GlslTextureProgram b = emit_texture_glsl(*image("checker.png", ", scale = 2"));
    ASSERT_EQ(a.images.size(), 1u);
    EXPECT_EQ(a.images[0].uniform, "senca_image_0");
    EXPECT_EQ(a.images[0].color_space, TextureColorSpace::Srgb);
    EXPECT_EQ(a.key, b.key);  // one program for both: only the bound texture differs
    EXPECT_NE(&a.images[0].texture.pyramid(), &b.images[0].texture.pyramid());
    EXPECT_NE(a.key, emit_texture_glsl(*image("../demo.png", ", scale = 3")).key);
    EXPECT_NE(a.key, emit_texture_glsl(*image("../demo.png", ", scale = 2, wrap = \"mirror\"")).key);
    EXPECT_NE(a.key, emit_texture_glsl(*image("../demo.png", ", scale = 2, filter = \"nearest\"")).key);
    EXPECT_NE(a.source.find("textureGrad"), std::string::npos);
    // Two parameters reading the same file through the same sampler share one uniform.
    const TextureNodePtr diffuse = image("../demo.png", ""), ambient = image("../demo.png", ", scale = 2");
    const GlslTextureRoot roots[] = {{"diffuse", diffuse.get()}, {"ambient", ambient.get()}};
    const GlslTextureProgram both = emit_texture_glsl(roots);
    EXPECT_EQ(both.images.size(), 1u);
    EXPECT_EQ(both.entries.size(), 2u);
    EXPECT_EQ(both.entries[1].function, "senca_texture_ambient");
}

TEST(TextureGlsl, WhatHasNoGlslIsRefused) {
    struct Elsewhere final : TextureNode {
        Color evaluate(const ShadingPoint&) const override { return Color(0.5f); }
    };
    EXPECT_THROW(emit_texture_glsl(Elsewhere()), GlslEmitError);
    TextureCache cache;
    const TextureNodePtr node = parse("diffuse = 0.5", cache);
    EXPECT_THROW(emit_texture_glsl(*node, "two words"), GlslEmitError);
    EXPECT_THROW(emit_texture_glsl(*node, "gl__x"), GlslEmitError);
    const GlslTextureRoot twice[] = {{"a", node.get()}, {"a", node.get()}};
    EXPECT_THROW(emit_texture_glsl(twice), GlslEmitError);
    EXPECT_THROW(texture_glsl_compute_shader(emit_texture_glsl(*node), "missing"), GlslEmitError);
}

// ---- The function-level comparison, on Mesa's llvmpipe ----------------------------------

namespace {

// OpenGL 4.5 core through OSMesa (Mesa's software renderer, llvmpipe), opened at run time so
// the test builds without it and skips where it is missing. The entry points come from
// OSMesaGetProcAddress; the few enums are OpenGL's.
class Llvmpipe {
public:
    static Llvmpipe* get() {
        static Llvmpipe* instance = [] {
            auto* gl = new Llvmpipe;
            if (gl->open()) return gl;
            delete gl;
            return static_cast<Llvmpipe*>(nullptr);
        }();
        return instance;
    }

    // The compute shader's (r, g, b, scalar) at every point, or the compiler's log.
    std::vector<Vec4> run(const GlslTextureProgram& program, const std::string& entry,
                          const std::vector<ShadingPoint>& points, std::string& log) {
        const std::string source = texture_glsl_compute_shader(program, entry);
        const char* text = source.c_str();
        const unsigned shader = CreateShader(kComputeShader);
        ShaderSource(shader, 1, &text, nullptr);
        CompileShader(shader);
        int ok = 0;
        GetShaderiv(shader, kCompileStatus, &ok);
        if (!ok) {
            char buffer[4096] = {};
            GetShaderInfoLog(shader, sizeof buffer, nullptr, buffer);
            log = buffer;
            return {};
        }
        const unsigned gl_program = CreateProgram();
        AttachShader(gl_program, shader);
        LinkProgram(gl_program);
        GetProgramiv(gl_program, kLinkStatus, &ok);
        if (!ok) {
            log = "link failed";
            return {};
        }
        // The images: every level of the pyramid, row 0 first, as the emitter's header says.
        std::vector<unsigned> textures(program.images.size());
        if (!textures.empty()) GenTextures(int(textures.size()), textures.data());
        for (size_t i = 0; i < program.images.size(); ++i) {
            const GlslImageBinding& b = program.images[i];
            ActiveTexture(kTexture0 + unsigned(b.unit));
            BindTexture(kTexture2D, textures[i]);
            const MipPyramid& pyramid = b.texture.pyramid();
            for (int k = 0; k < pyramid.levels(); ++k) {
                const TextureLevel& level = pyramid.level(k);
                std::vector<float> texels;
                for (const Vec4& t : level.texels) texels.insert(texels.end(), {t.x, t.y, t.z, t.w});
                TexImage2D(kTexture2D, k, kRgba32f, level.width, level.height, 0, kRgba, kFloat, texels.data());
            }
            const ImageSampler& s = b.texture.sampler();
            const auto wrap = [](WrapMode m) { return int(m == WrapMode::Repeat ? kRepeat : m == WrapMode::Clamp ? kClampToEdge : kMirroredRepeat); };
            TexParameteri(kTexture2D, kTextureWrapS, wrap(s.wrap_u));
            TexParameteri(kTexture2D, kTextureWrapT, wrap(s.wrap_v));
            TexParameteri(kTexture2D, kTextureMaxLevel, pyramid.levels() - 1);
            TexParameteri(kTexture2D, kTextureMinFilter,
                          int(s.filter == TextureFilter::Nearest ? kNearest : s.filter == TextureFilter::Bilinear ? kLinear : kLinearMipmapLinear));
            TexParameteri(kTexture2D, kTextureMagFilter, int(s.filter == TextureFilter::Nearest ? kNearest : kLinear));
        }
        const std::vector<float> packed = pack_glsl_shading_points(points);
        unsigned buffers[2];
        GenBuffers(2, buffers);
        BindBuffer(kShaderStorageBuffer, buffers[0]);
        BufferData(kShaderStorageBuffer, long(packed.size() * sizeof(float)), packed.data(), kStaticDraw);
        BindBuffer(kShaderStorageBuffer, buffers[1]);
        BufferData(kShaderStorageBuffer, long(points.size() * 4 * sizeof(float)), nullptr, kStaticDraw);
        BindBufferBase(kShaderStorageBuffer, 0, buffers[0]);
        BindBufferBase(kShaderStorageBuffer, 1, buffers[1]);
        UseProgram(gl_program);
        Uniform1ui(0, unsigned(points.size()));
        DispatchCompute(unsigned(points.size() + 63) / 64, 1, 1);
        MemoryBarrier(kAllBarrierBits);
        std::vector<float> out(points.size() * 4);
        BindBuffer(kShaderStorageBuffer, buffers[1]);
        GetBufferSubData(kShaderStorageBuffer, 0, long(out.size() * sizeof(float)), out.data());
        DeleteBuffers(2, buffers);
        if (!textures.empty()) DeleteTextures(int(textures.size()), textures.data());
        DeleteProgram(gl_program);
        DeleteShader(shader);
        std::vector<Vec4> colors;
        for (size_t i = 0; i < points.size(); ++i) colors.push_back({out[4 * i], out[4 * i + 1], out[4 * i + 2], out[4 * i + 3]});
        return colors;
    }

private:
    static constexpr unsigned kComputeShader = 0x91B9, kCompileStatus = 0x8B81, kLinkStatus = 0x8B82,
                              kShaderStorageBuffer = 0x90D2, kStaticDraw = 0x88E4, kAllBarrierBits = 0xFFFFFFFF,
                              kTexture2D = 0x0DE1, kTexture0 = 0x84C0, kRgba32f = 0x8814, kRgba = 0x1908, kFloat = 0x1406,
                              kUnsignedByte = 0x1401, kTextureMinFilter = 0x2801, kTextureMagFilter = 0x2800,
                              kTextureWrapS = 0x2802, kTextureWrapT = 0x2803, kTextureMaxLevel = 0x813D, kNearest = 0x2600,
                              kLinear = 0x2601, kLinearMipmapLinear = 0x2703, kRepeat = 0x2901, kClampToEdge = 0x812F,
                              kMirroredRepeat = 0x8370;

    template <typename F>
    bool load(F& f, const char* name) {
        f = reinterpret_cast<F>(get_proc_(name));
        return f != nullptr;
    }

    bool open() {
        void* lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
        if (!lib) lib = dlopen("libOSMesa.so", RTLD_NOW | RTLD_LOCAL);
        if (!lib) return false;
        using Create = void* (*)(const int*, void*);
        using MakeCurrent = unsigned char (*)(void*, void*, unsigned, int, int);
        auto create = reinterpret_cast<Create>(dlsym(lib, "OSMesaCreateContextAttribs"));
        auto make_current = reinterpret_cast<MakeCurrent>(dlsym(lib, "OSMesaMakeCurrent"));
        get_proc_ = reinterpret_cast<void* (*)(const char*)>(dlsym(lib, "OSMesaGetProcAddress"));
        if (!create || !make_current || !get_proc_) return false;
        // OSMESA_FORMAT RGBA, no depth, OSMESA_PROFILE core, version 4.5.
        const int attributes[] = {0x22, int(kRgba), 0x30, 0, 0x33, 0x34, 0x36, 4, 0x37, 5, 0};
        context_ = create(attributes, nullptr);  // kept for the life of the process
        if (!context_ || !make_current(context_, framebuffer_, kUnsignedByte, 1, 1)) return false;
        return load(CreateShader, "glCreateShader") && load(ShaderSource, "glShaderSource") &&
               load(CompileShader, "glCompileShader") && load(GetShaderiv, "glGetShaderiv") &&
               load(GetShaderInfoLog, "glGetShaderInfoLog") && load(CreateProgram, "glCreateProgram") &&
               load(AttachShader, "glAttachShader") && load(LinkProgram, "glLinkProgram") &&
               load(GetProgramiv, "glGetProgramiv") && load(UseProgram, "glUseProgram") &&
               load(DeleteProgram, "glDeleteProgram") && load(DeleteShader, "glDeleteShader") &&
               load(GenBuffers, "glGenBuffers") && load(DeleteBuffers, "glDeleteBuffers") &&
               load(BindBuffer, "glBindBuffer") && load(BufferData, "glBufferData") &&
               load(BindBufferBase, "glBindBufferBase") && load(GetBufferSubData, "glGetBufferSubData") &&
               load(Uniform1ui, "glUniform1ui") && load(DispatchCompute, "glDispatchCompute") &&
               load(MemoryBarrier, "glMemoryBarrier") && load(GenTextures, "glGenTextures") &&
               load(DeleteTextures, "glDeleteTextures") && load(ActiveTexture, "glActiveTexture") &&
               load(BindTexture, "glBindTexture") && load(TexImage2D, "glTexImage2D") &&
               load(TexParameteri, "glTexParameteri");
    }

    void* (*get_proc_)(const char*) = nullptr;
    void* context_ = nullptr;
    unsigned char framebuffer_[16] = {};
    unsigned (*CreateShader)(unsigned);
    void (*ShaderSource)(unsigned, int, const char* const*, const int*);
    void (*CompileShader)(unsigned);
    void (*GetShaderiv)(unsigned, unsigned, int*);
    void (*GetShaderInfoLog)(unsigned, int, int*, char*);
    unsigned (*CreateProgram)();
    void (*AttachShader)(unsigned, unsigned);
    void (*LinkProgram)(unsigned);
    void (*GetProgramiv)(unsigned, unsigned, int*);
    void (*UseProgram)(unsigned);
    void (*DeleteProgram)(unsigned);
    void (*DeleteShader)(unsigned);
    void (*GenBuffers)(int, unsigned*);
    void (*DeleteBuffers)(int, const unsigned*);
    void (*BindBuffer)(unsigned, unsigned);
    void (*BufferData)(unsigned, long, const void*, unsigned);
    void (*BindBufferBase)(unsigned, unsigned, unsigned);
    void (*GetBufferSubData)(unsigned, long, long, void*);
    void (*Uniform1ui)(int, unsigned);
    void (*DispatchCompute)(unsigned, unsigned, unsigned);
    void (*MemoryBarrier)(unsigned);
    void (*GenTextures)(int, unsigned*);
    void (*DeleteTextures)(int, const unsigned*);
    void (*ActiveTexture)(unsigned);
    void (*BindTexture)(unsigned, unsigned);
    void (*TexImage2D)(unsigned, int, int, int, int, int, unsigned, unsigned, const void*);
    void (*TexParameteri)(unsigned, unsigned, int);
};

// Points to compare at: `senca texture`'s square of n x n pixels, filtered (a footprint of one
// pixel) and point-sampled, and points scattered over uv in [-2, 3]^2 and p in [-3, 3]^3 with
// footprints from 0 to a third of a unit (derivatives in any direction).
std::vector<ShadingPoint> comparison_points(int n) {
    std::vector<ShadingPoint> points;
    const float pixel = 1.0f / float(n);
    for (float footprint : {pixel, 0.0f})
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                ShadingPoint p;
                p.lookup.uv = {(float(x) + 0.5f) * pixel, 1.0f - (float(y) + 0.5f) * pixel};
                p.lookup.duv_dx = {footprint, 0.0f};
                p.lookup.duv_dy = {0.0f, -footprint};
                p.object_position = {p.lookup.uv.x, p.lookup.uv.y, 0.0f};
                p.object_footprint = footprint;
                points.push_back(p);
            }
    std::mt19937 random(11);
    std::uniform_real_distribution<float> uv(-2.0f, 3.0f), position(-3.0f, 3.0f), derivative(-0.05f, 0.05f),
        footprint(0.0f, 0.33f);
    for (int i = 0; i < n * n; ++i) {
        ShadingPoint p;
        p.lookup.uv = {uv(random), uv(random)};
        p.lookup.duv_dx = {derivative(random), derivative(random)};
        p.lookup.duv_dy = {derivative(random), derivative(random)};
        p.object_position = {position(random), position(random), position(random)};
        p.object_footprint = i % 4 == 0 ? 0.0f : footprint(random);
        points.push_back(p);
    }
    return points;
}

}  // namespace

// Every example node, evaluated by its GLSL in llvmpipe and by TextureNode::evaluate at the
// same 3 x 1024 points. They agree to float rounding (sin, cos and the sums of noise octaves:
// measured at most 6e-6); a point sample that lands within rounding of a pattern's edge could
// pick the other colour, so a few points in a thousand are allowed to differ by more than 1e-4.
// Images read with the mip level computed in the shader (GlslImageLod::Computed) agree as
// closely; with textureGrad, llvmpipe's own (approximated) level differs from the CPU's by a few
// hundredths of a level, which moves a colour by up to 0.02 where neighbouring levels differ.
TEST(TextureGlsl, LlvmpipeEvaluatesEveryExampleNodeAsTheCpuDoes) {
    Llvmpipe* gl = Llvmpipe::get();
    if (!gl) GTEST_SKIP() << "no OpenGL 4.5 through OSMesa (libOSMesa.so.8, Mesa's llvmpipe)";
    const std::vector<ShadingPoint> points = comparison_points(32);
    for (const fs::path& file : example_node_files()) {
        TextureCache cache;
        const TextureNodePtr node = load_texture_node_file(file.string(), cache);
        for (GlslImageLod lod : {GlslImageLod::Computed, GlslImageLod::Gradients}) {
            const GlslTextureProgram program = emit_texture_glsl(*node, "example", {0, lod});
            if (lod == GlslImageLod::Gradients && program.images.empty()) continue;
            const std::string what = file.filename().string() + (lod == GlslImageLod::Gradients ? " (textureGrad)" : "");
            SCOPED_TRACE(what);
            std::string log;
            const std::vector<Vec4> gpu = gl->run(program, "example", points, log);
            ASSERT_EQ(gpu.size(), points.size()) << log;
            float worst = 0.0f, worst_scalar = 0.0f;
            int off = 0;
            for (size_t i = 0; i < points.size(); ++i) {
                const Color cpu = node->evaluate(points[i]);
                const float d = std::max({std::abs(gpu[i].x - cpu.x), std::abs(gpu[i].y - cpu.y), std::abs(gpu[i].z - cpu.z)});
                worst = std::max(worst, d);
                worst_scalar = std::max(worst_scalar, std::abs(gpu[i].w - node->evaluate_scalar(points[i])));
                off += !(d <= 1e-4f);
            }
            std::printf("%-40s worst %.2e, scalar %.2e, %4d of %zu points beyond 1e-4\n", what.c_str(), double(worst),
                        double(worst_scalar), off, points.size());
            if (lod == GlslImageLod::Gradients) {
                EXPECT_LE(worst, 0.02f);
            } else {
                EXPECT_LE(off, int(points.size() / 200)) << "worst difference " << worst;
                EXPECT_LE(worst_scalar, 1e-3f);
            }
        }
    }
}
