#include "gl/gl_renderer.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include <epoxy/gl.h>

#include "core/error.h"
#include "gl/gl_programs.h"
#include "gl/glsl_library.h"
#include "gl/gl_shadows.h"
#include "gl/gl_textures.h"
#include "gl/gpu_scene.h"
#include "raster/material_split.h"
#include "raster/sample_pattern.h"
#include "render/scene_overrides.h"
#include "scene/camera.h"
#include "shading/environment_map.h"
#include "shading/surface.h"

namespace senca::gl {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

// The colour image and the passes: ambient, diffuse, specular, emission, reflection, background.
constexpr int kMaxImages = 7;

// A framebuffer of `images` RGBA32F colour attachments, and optionally a depth buffer.
struct Framebuffer {
    GLuint fbo = 0, depth = 0;
    GLuint color[kMaxImages] = {};
    int width = 0, height = 0, images = 0;

    void create(int w, int h, int n, bool with_depth) {
        destroy();
        width = w, height = h, images = n;
        glCreateFramebuffers(1, &fbo);
        glCreateTextures(GL_TEXTURE_2D, n, color);
        GLenum draw[kMaxImages];
        for (int i = 0; i < n; ++i) {
            glTextureStorage2D(color[i], 1, GL_RGBA32F, w, h);
            glTextureParameteri(color[i], GL_TEXTURE_MIN_FILTER, GL_NEAREST);
            glTextureParameteri(color[i], GL_TEXTURE_MAG_FILTER, GL_NEAREST);
            glNamedFramebufferTexture(fbo, GLenum(GL_COLOR_ATTACHMENT0 + i), color[i], 0);
            draw[i] = GLenum(GL_COLOR_ATTACHMENT0 + i);
        }
        glNamedFramebufferDrawBuffers(fbo, n, draw);
        if (with_depth) {
            glCreateRenderbuffers(1, &depth);
            glNamedRenderbufferStorage(depth, GL_DEPTH_COMPONENT32F, w, h);
            glNamedFramebufferRenderbuffer(fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        }
        if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw RenderError("--backend gl: a " + std::to_string(w) + "x" + std::to_string(h) +
                              " float framebuffer is not complete on this driver");
    }
    void destroy() {
        if (!fbo) return;
        glDeleteFramebuffers(1, &fbo);
        glDeleteTextures(images, color);
        if (depth) glDeleteRenderbuffers(1, &depth);
        fbo = depth = 0;
        images = 0;
    }
};

// Row-major senca matrices to GL (transpose on upload).
void set_matrix(GLuint program, const char* name, const Mat4& m) {
    glProgramUniformMatrix4fv(program, glGetUniformLocation(program, name), 1, GL_TRUE, &m.m[0][0]);
}
void set_vec3(GLuint program, const char* name, const Vec3& v) {
    glProgramUniform3f(program, glGetUniformLocation(program, name), v.x, v.y, v.z);
}
void set_int(GLuint program, const char* name, int v) { glProgramUniform1i(program, glGetUniformLocation(program, name), v); }

// The projection moved by (dx, dy) pixels on senca's screen (x right, y down), and upside down:
// clip-space x gains 2 dx / width times w, y is negated and gains 2 dy / height times w, so that
// GL's window y = (y_ndc + 1) h / 2 equals senca's screen y = (1 - y) h / 2 (raster/rasterizer.cpp).
Mat4 shifted(const Mat4& projection, float dx, float dy, int width, int height) {
    Mat4 shift;  // identity
    shift.m[0][3] = 2.0f * dx / float(width);
    shift.m[1][1] = -1.0f;
    shift.m[1][3] = 2.0f * dy / float(height);
    return shift * projection;
}

int fog_mode_code(FogMode mode) {
    switch (mode) {
        case FogMode::None: return 0;
        case FogMode::Linear: return 1;
        case FogMode::Exp: return 2;
        case FogMode::Exp2: return 3;
        case FogMode::Height: return 4;
    }
    return 0;
}

}  // namespace

struct GlRenderer::Resources {
    GLuint vao = 0, positions = 0, normals = 0, texcoords = 0, indices = 0, triangle_texcoords = 0, tangents = 0, colors = 0;
    GLuint dp_du = 0, dp_dv = 0;  // per vertex: the mean dP/du, dP/dv of its triangles (Gouraud's frames)
    // Per material: its texture nodes as GLSL and images (null: untextured), and the nodes they
    // were made of, to make them again when an edit replaces a node.
    std::vector<std::unique_ptr<GlMaterialTextures>> material_textures;
    std::vector<std::vector<const TextureNode*>> material_nodes;
    std::vector<bool> material_masked;
    GLuint lights = 0, materials = 0;
    GLuint timer = 0, shadow_timer = 0;
    GlShadowMaps shadows;
    // Index ranges of the mesh sorted by material: material_first[m] .. + material_count[m].
    std::vector<size_t> material_first, material_count;
    Framebuffer sample, sums;
    ProgramCache programs;
    GLuint accumulate[kMaxImages + 1] = {};  // by image count
    GLuint background[2][2] = {};            // [passes][environment map]
    // The environment map's levels (shading/environment_map.h), prefiltered once on the CPU.
    std::unique_ptr<EnvironmentMap> environment;
    const Image* environment_image = nullptr;  // the image they were made of
    GLuint environment_levels[EnvironmentMap::kLevels] = {};
    // Materials' own environments (MTL refl, scene/material.h), mirrored in place of the scene's:
    // each one's levels, kept while a material names it.
    struct OwnEnvironment {
        std::shared_ptr<const Environment> source;
        std::unique_ptr<EnvironmentMap> map;
        GLuint levels[EnvironmentMap::kLevels] = {};
    };
    std::vector<OwnEnvironment> own_environments;

    ~Resources() {
        sample.destroy();
        sums.destroy();
        for (GLuint p : accumulate)
            if (p) glDeleteProgram(p);
        for (auto& pair : background)
            for (GLuint p : pair)
                if (p) glDeleteProgram(p);
        glDeleteTextures(EnvironmentMap::kLevels, environment_levels);
        for (OwnEnvironment& own : own_environments) glDeleteTextures(EnvironmentMap::kLevels, own.levels);
        material_textures.clear();
        GLuint buffers[] = {positions, normals, texcoords, indices, triangle_texcoords, tangents, colors, dp_du, dp_dv, lights, materials};
        glDeleteBuffers(11, buffers);
        glDeleteVertexArrays(1, &vao);
        if (timer) glDeleteQueries(1, &timer);
        if (shadow_timer) glDeleteQueries(1, &shadow_timer);
    }
};

GlRenderer::GlRenderer(const Scene& scene, const GlSettings& settings)
    : GlRenderer(scene, std::shared_ptr<GlContext>(GlContext::create_headless(settings.gpu))) {}

GlRenderer::GlRenderer(const Scene& scene, std::shared_ptr<GlContext> context)
    : scene_(scene), context_(std::move(context)), gl_(std::make_unique<Resources>()) {
    context_->make_current();
    const Clock::time_point start = Clock::now();
    upload_mesh();
    glFinish();
    upload_ms_ = ms_since(start);
}

GlRenderer::~GlRenderer() {
    context_->make_current();
    gl_.reset();
}

std::string GlRenderer::label() const { return std::string("gl, ") + method_name(scene_.shading.method); }

void GlRenderer::upload_mesh() {
    const Mesh& mesh = scene_.mesh;
    Resources& r = *gl_;
    // The rasterizer's vertex split (raster/material_split.h): every vertex of one material, as
    // Gouraud's vertex frames need; a mesh without normals (not drawn lit) as it is.
    // Missing normals and texcoords are uploaded as zeros.
    const MaterialVertexSplit split = mesh.has_normals() ? split_vertices_by_material(mesh) : mesh_arrays(mesh);
    // The vertex colours, white where the mesh has none (scene/mesh.h colors).
    std::vector<Color> white;
    if (split.colors.empty()) white.assign(std::max<size_t>(1, split.vertex_count()), Color(1.0f));
    bool perturbs = false;
    for (const Material& m : scene_.materials) perturbs |= m.textures.perturbs_normal();
    VertexDerivatives derivatives;
    if (perturbs && mesh.has_normals()) derivatives = mean_position_derivatives(split, mesh);
    const size_t vertices = std::max<size_t>(1, split.vertex_count());
    auto storage = [vertices](GLuint& buffer, size_t element, const void* data) {
        glCreateBuffers(1, &buffer);
        std::vector<char> zeros;
        if (!data) {
            zeros.assign(vertices * element, 0);
            data = zeros.data();
        }
        glNamedBufferStorage(buffer, GLsizeiptr(vertices * element), data, 0);
    };
    glCreateVertexArrays(1, &r.vao);
    storage(r.positions, sizeof(Vec3), split.positions.empty() ? nullptr : split.positions.data());
    storage(r.normals, sizeof(Vec3), split.normals.empty() ? nullptr : split.normals.data());
    storage(r.texcoords, sizeof(Vec2), split.texcoords.empty() ? nullptr : split.texcoords.data());
    storage(r.tangents, sizeof(Vec4), split.tangents.empty() ? nullptr : split.tangents.data());
    storage(r.colors, sizeof(Color), split.colors.empty() ? white.data() : split.colors.data());
    storage(r.dp_du, sizeof(Vec3), derivatives.dp_du.empty() ? nullptr : derivatives.dp_du.data());
    storage(r.dp_dv, sizeof(Vec3), derivatives.dp_dv.empty() ? nullptr : derivatives.dp_dv.data());
    glCreateBuffers(1, &r.indices);

    // The triangles sorted by material (stable: each material's in submission order).
    const size_t materials = scene_.materials.size();
    r.material_count.assign(materials, 0);
    for (uint32_t m : mesh.material_ids) ++r.material_count[m];
    r.material_first.assign(materials, 0);
    for (size_t m = 1; m < materials; ++m) r.material_first[m] = r.material_first[m - 1] + r.material_count[m - 1];
    std::vector<uint32_t> sorted(std::max<size_t>(3, mesh.indices.size()));
    std::vector<size_t> next = r.material_first;
    // Per sorted triangle: 1 where it has texture coordinates (Mesh::triangle_has_texcoords).
    std::vector<uint32_t> has_texcoords(std::max<size_t>(1, mesh.triangle_count()), 0);
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        const size_t at = next[mesh.material_ids[t]]++;
        std::memcpy(&sorted[3 * at], &split.indices[3 * t], 3 * sizeof(uint32_t));
        has_texcoords[at] = mesh.triangle_has_texcoords(t) ? 1 : 0;
    }
    glNamedBufferStorage(r.indices, GLsizeiptr(sorted.size() * sizeof(uint32_t)), sorted.data(), 0);
    glCreateBuffers(1, &r.triangle_texcoords);
    glNamedBufferStorage(r.triangle_texcoords, GLsizeiptr(has_texcoords.size() * sizeof(uint32_t)), has_texcoords.data(), 0);

    glVertexArrayVertexBuffer(r.vao, 0, r.positions, 0, sizeof(Vec3));
    glVertexArrayVertexBuffer(r.vao, 1, r.normals, 0, sizeof(Vec3));
    glVertexArrayVertexBuffer(r.vao, 2, r.texcoords, 0, sizeof(Vec2));
    glVertexArrayVertexBuffer(r.vao, 3, r.dp_du, 0, sizeof(Vec3));
    glVertexArrayVertexBuffer(r.vao, 4, r.dp_dv, 0, sizeof(Vec3));
    glVertexArrayVertexBuffer(r.vao, 5, r.tangents, 0, sizeof(Vec4));
    glVertexArrayVertexBuffer(r.vao, 6, r.colors, 0, sizeof(Color));
    for (GLuint a = 0; a < 7; ++a) {
        glEnableVertexArrayAttrib(r.vao, a);
        glVertexArrayAttribFormat(r.vao, a, a == 2 ? 2 : a == 5 ? 4 : 3, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(r.vao, a, a);
    }
    glVertexArrayElementBuffer(r.vao, r.indices);

    glCreateBuffers(1, &r.lights);
    glCreateBuffers(1, &r.materials);
    glCreateQueries(GL_TIME_ELAPSED, 1, &r.timer);
    glCreateQueries(GL_TIME_ELAPSED, 1, &r.shadow_timer);
}

// The environment map's levels as float textures, made again only when the image changes (the
// intensity and rotation are uniforms); and the materials' own environments', made for those new
// since the last frame and dropped for those no material names any more.
void upload_environment(GlRenderer::Resources& r, const Scene& scene);
void upload_own_environments(GlRenderer::Resources& r, const Scene& scene);

void GlRenderer::render(const RenderOptions& options, RenderOutput& output) {
    context_->make_current();
    Resources& r = *gl_;
    upload_environment(r, scene_);
    upload_own_environments(r, scene_);
    const int width = scene_.output.width, height = scene_.output.height;
    const bool passes = options.passes;
    const int images = passes ? kMaxImages : 1;
    const SamplePattern pattern = sample_pattern(scene_.output.samples);

    // Textured and masked materials' GLSL and images, made again where an edit replaced a node.
    r.material_textures.resize(scene_.materials.size());
    r.material_nodes.resize(scene_.materials.size());
    r.material_masked.resize(scene_.materials.size());
    for (size_t m = 0; m < scene_.materials.size(); ++m) {
        const Material& material = scene_.materials[m];
        if (!r.material_count[m] || !has_parameter_textures(material)) {
            r.material_textures[m].reset();
            continue;
        }
        const senca::MaterialTextures& t = material.textures;
        const std::vector<const TextureNode*> nodes = {
            t.ambient.get(),   t.diffuse.get(),  t.specular.get(),     t.emission.get(), t.shininess.get(), t.roughness.get(),
            t.metallic.get(),  t.reflectivity.get(), t.normal.get(),   t.bump.get(),     t.opacity.get()};
        if (!r.material_textures[m] || r.material_nodes[m] != nodes || r.material_masked[m] != alpha_masked(material)) {
            r.material_textures[m] = make_material_textures(material);
            r.material_nodes[m] = nodes;
            r.material_masked[m] = alpha_masked(material);
        }
    }
    // The mesh as storage buffers too: screen-linear weights, footprints and masks read a
    // triangle's vertices.
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, r.indices);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, r.positions);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 6, r.normals);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 11, r.texcoords);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 12, r.triangle_texcoords);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 13, r.tangents);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 14, r.colors);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 15, r.dp_du);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 16, r.dp_dv);

    // The shadow maps of this frame's lights, then the lights with their maps' layers.
    std::vector<GlShadowMaps::MaterialRange> ranges(scene_.materials.size());
    for (size_t m = 0; m < scene_.materials.size(); ++m) {
        ranges[m].first = r.material_first[m];
        ranges[m].count = r.material_count[m];
        if (r.material_textures[m] && r.material_textures[m]->masked) {
            ranges[m].masked_source = &r.material_textures[m]->source;
            ranges[m].masked_key = r.material_textures[m]->key;
            ranges[m].textures = r.material_textures[m].get();
        }
    }
    glBeginQuery(GL_TIME_ELAPSED, r.shadow_timer);
    r.shadows.draw(scene_, r.vao, ranges);
    glEndQuery(GL_TIME_ELAPSED);
    r.shadows.bind();

    // What may have changed since the last frame: lights, materials, camera, settings.
    std::vector<GpuLight> lights = gpu_lights(scene_);
    for (size_t i = 0; i < lights.size(); ++i) {
        lights[i].direction.w = float(r.shadows.first_layer(i));
        lights[i].ambient.w = float(r.shadows.layers(i));
    }
    const int light_count = int(lights.size());
    if (lights.empty()) lights.resize(1);  // a buffer may not be empty
    glNamedBufferData(r.lights, GLsizeiptr(lights.size() * sizeof(GpuLight)), lights.data(), GL_DYNAMIC_DRAW);
    const std::vector<GpuMaterial> materials = gpu_materials(scene_);
    glNamedBufferData(r.materials, GLsizeiptr(materials.size() * sizeof(GpuMaterial)), materials.data(), GL_DYNAMIC_DRAW);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kLightBufferBinding, r.lights);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kMaterialBufferBinding, r.materials);

    // One program per material variant (its bsdf family and reflection, the scene's features).
    const ShadingSettings& shading = scene_.shading;
    const std::optional<Environment>& environment = scene_.environment;
    ProgramVariant base;
    base.method = shading.method;
    base.screen_interpolation = shading.interpolation == Interpolation::Screen;
    base.provoking_vertex = shading.flat == FlatSource::ProvokingVertex;
    base.passes = passes;
    base.environment_map = environment && environment->has_image();
    for (size_t i = 0; i < scene_.lights.size(); ++i) base.shadows |= r.shadows.first_layer(i) >= 0;
    std::vector<GLuint> material_program(scene_.materials.size(), 0);
    // Per material: its own environment (null: the scene's).
    std::vector<const Resources::OwnEnvironment*> material_environment(scene_.materials.size(), nullptr);
    std::vector<GLuint> programs;  // the distinct ones
    for (size_t m = 0; m < scene_.materials.size(); ++m) {
        if (!r.material_count[m]) continue;
        const Material& material = scene_.materials[m];
        ProgramVariant variant = material_variant(base, material);
        for (const Resources::OwnEnvironment& own : r.own_environments)
            if (own.source == material.reflection_environment) material_environment[m] = &own;
        if (material_environment[m]) variant.environment_map = true;
        if (r.material_textures[m]) {
            variant.textures_key = r.material_textures[m]->key;
            variant.perturbs_normal = r.material_textures[m]->perturbs_normal;
            variant.masked = r.material_textures[m]->masked;
            variant.textures_source = &r.material_textures[m]->source;
            variant.material_name = material.name;
        }
        material_program[m] = r.programs.get(variant);
        if (std::find(programs.begin(), programs.end(), material_program[m]) == programs.end())
            programs.push_back(material_program[m]);
    }
    const Camera& camera = scene_.camera;
    const Mat4 projection = camera.projection_matrix(float(width) / float(height));
    const Mat4 view = camera.view();
    // The environment's uniforms and level textures: the scene's, or a material's own.
    auto set_environment = [&](GLuint p, const Environment* e) {
        set_vec3(p, "u_environment_color", e ? e->color * e->intensity : scene_.output.background);
        glProgramUniform1f(p, glGetUniformLocation(p, "u_environment_scale"), e ? e->intensity : 1.0f);
        glProgramUniform1f(p, glGetUniformLocation(p, "u_environment_rotation"), e ? radians(e->rotation_degrees) : 0.0f);
    };
    auto bind_environment = [&](const GLuint* levels) {
        for (int k = 0; k < EnvironmentMap::kLevels; ++k) glBindTextureUnit(GLuint(9 + k), levels[k]);
    };
    const Environment* scene_environment = environment ? &*environment : nullptr;
    bind_environment(r.environment_levels);
    const Fog& fog = scene_.fog;
    const ShadowSettings& shadow = scene_.shadows;
    for (GLuint program : programs) {
        set_int(program, "u_light_count", light_count);
        set_vec3(program, "u_global_ambient", shading.global_ambient);
        set_vec3(program, "u_eye", camera.position);
        set_vec3(program, "u_toward_viewer", -camera.forward());
        set_vec3(program, "u_camera_forward", camera.forward());
        set_int(program, "u_local_viewer", shading.local_viewer);
        set_int(program, "u_blinn", shading.specular == SpecularModel::Blinn);
        set_int(program, "u_clamp", shading.clamp);
        set_int(program, "u_two_sided", shading.two_sided);
        set_int(program, "u_has_tangents", scene_.mesh.has_tangents());
        set_int(program, "u_has_vertex_frames", scene_.mesh.has_normals());
        glProgramUniform2f(program, glGetUniformLocation(program, "u_viewport"), float(width), float(height));
        set_int(program, "u_orthographic", camera.projection == Projection::Orthographic);
        set_environment(program, scene_environment);
        set_int(program, "u_fog_mode", fog_mode_code(fog.mode));
        set_int(program, "u_fog_radial", fog.distance == FogDistance::Radial);
        set_vec3(program, "u_fog_color", fog.color);
        glProgramUniform4f(program, glGetUniformLocation(program, "u_fog"), fog.start, fog.end, fog.density, fog.falloff);
        glProgramUniform1f(program, glGetUniformLocation(program, "u_fog_height"), fog.height);
        glProgramUniform3f(program, glGetUniformLocation(program, "u_shadow"), shadow.bias, shadow.normal_offset,
                           float(shadow.filter));
    }

    if (r.sample.width != width || r.sample.height != height || r.sample.images != images) {
        r.sample.create(width, height, images, true);
        r.sums.create(width, height, images, false);
    }
    if (!r.accumulate[images]) r.accumulate[images] = compile_program(accumulate_sources(images), "the sample sum");
    // With an [environment] the background is the sky along each sample's camera ray.
    GLuint background_program = 0;
    if (environment) {
        GLuint& b = r.background[passes ? 1 : 0][base.environment_map ? 1 : 0];
        if (!b) b = compile_program(background_sources(passes, base.environment_map), "the environment background");
        background_program = b;
        const CameraRays rays(camera, width, height);
        set_vec3(b, "u_ray_forward", rays.forward());
        set_vec3(b, "u_ray_right", rays.right());
        set_vec3(b, "u_ray_up", rays.up());
        set_int(b, "u_ray_orthographic", rays.orthographic());
        glProgramUniform2f(b, glGetUniformLocation(b, "u_ray_half_extent"), rays.half_width(), rays.half_height());
        glProgramUniform2f(b, glGetUniformLocation(b, "u_viewport"), float(width), float(height));
        set_environment(b, scene_environment);
    }

    const Clock::time_point gpu_start = Clock::now();
    glBeginQuery(GL_TIME_ELAPSED, r.timer);
    glViewport(0, 0, width, height);
    // The image is drawn upside down (clip y negated, below): GL's window y is then senca's
    // screen y, so its edge rule decides a sample on an edge as the CPU's does, rows come back
    // in senca's order, and a front face (counter-clockwise in NDC) is clockwise in the window.
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_DITHER);
    glDisable(GL_MULTISAMPLE);
    const float zero[4] = {0, 0, 0, 0};
    for (int i = 0; i < images; ++i) glClearNamedFramebufferfv(r.sums.fbo, GL_COLOR, i, zero);
    const Color& bg = scene_.output.background;
    const float background[4] = {bg.x, bg.y, bg.z, 1.0f};
    for (int s = 0; s < pattern.count; ++s) {
        const SampleOffset& o = pattern.offsets[size_t(s)];
        const float dx = 0.5f - float(o.x) / float(kSubpixelScale), dy = 0.5f - float(o.y) / float(kSubpixelScale);
        const Mat4 view_projection = shifted(projection, dx, dy, width, height) * view;
        for (GLuint program : programs) set_matrix(program, "u_view_projection", view_projection);

        glBindFramebuffer(GL_FRAMEBUFFER, r.sample.fbo);
        glClearNamedFramebufferfv(r.sample.fbo, GL_COLOR, 0, background);
        for (int i = 1; i < images; ++i) glClearNamedFramebufferfv(r.sample.fbo, GL_COLOR, i, i == 6 ? background : zero);
        const float one = 1.0f;
        glClearNamedFramebufferfv(r.sample.fbo, GL_DEPTH, 0, &one);
        if (background_program) {
            glDisable(GL_DEPTH_TEST);
            glDisable(GL_CULL_FACE);
            glDisable(GL_BLEND);
            glUseProgram(background_program);
            bind_environment(r.environment_levels);
            glBindVertexArray(r.vao);  // core profile draws need one; the pass reads no attributes
            glProgramUniform2f(background_program, glGetUniformLocation(background_program, "u_sample_offset"),
                               float(o.x) / float(kSubpixelScale), float(o.y) / float(kSubpixelScale));
            glDrawArrays(GL_TRIANGLES, 0, 3);
        }
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
        if (shading.cull == Culling::None) {
            glDisable(GL_CULL_FACE);
        } else {
            glEnable(GL_CULL_FACE);
            glCullFace(shading.cull == Culling::Back ? GL_BACK : GL_FRONT);
        }
        glFrontFace(GL_CW);
        glBindVertexArray(r.vao);
        for (size_t m = 0; m < materials.size(); ++m) {
            if (!r.material_count[m]) continue;
            const GLuint program = material_program[m];
            glUseProgram(program);
            if (r.material_textures[m]) bind_material_textures(*r.material_textures[m]);
            // Programs are shared between materials: each draw sets the environment it mirrors.
            const Resources::OwnEnvironment* own = material_environment[m];
            set_environment(program, own ? own->source.get() : scene_environment);
            bind_environment(own ? own->levels : r.environment_levels);
            set_int(program, "u_material", int(m));
            set_int(program, "u_first_triangle", int(r.material_first[m]));
            glDrawElements(GL_TRIANGLES, GLsizei(3 * r.material_count[m]), GL_UNSIGNED_INT,
                           reinterpret_cast<const void*>(3 * r.material_first[m] * sizeof(uint32_t)));
        }

        // sums += this sample's images (float blending, in sample order as the CPU resolve adds).
        glBindFramebuffer(GL_FRAMEBUFFER, r.sums.fbo);
        glDisable(GL_DEPTH_TEST);
        glDisable(GL_CULL_FACE);
        glEnable(GL_BLEND);
        glBlendFunc(GL_ONE, GL_ONE);
        glBlendEquation(GL_FUNC_ADD);
        glUseProgram(r.accumulate[images]);
        for (int i = 0; i < images; ++i) glBindTextureUnit(GLuint(i), r.sample.color[i]);
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    glDisable(GL_BLEND);
    glEndQuery(GL_TIME_ELAPSED);

    // Read back (row 0 is the top, the image being upside down): the sums times 1 / samples.
    const Clock::time_point read_start = Clock::now();
    std::vector<float> rgba(size_t(width) * size_t(height) * 4);
    const float inv_samples = 1.0f / float(pattern.count);
    Image* targets[kMaxImages] = {&output.color,    &output.ambient,    &output.diffuse,   &output.specular,
                                  &output.emission, &output.reflection, &output.background};
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    for (int i = 0; i < images; ++i) {
        glNamedFramebufferReadBuffer(r.sums.fbo, GLenum(GL_COLOR_ATTACHMENT0 + i));
        glBindFramebuffer(GL_READ_FRAMEBUFFER, r.sums.fbo);
        glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rgba.data());
        Image& image = *targets[i];
        if (image.width != width || image.height != height) image = Image(width, height);
        for (int y = 0; y < height; ++y) {
            const float* row = &rgba[size_t(y) * size_t(width) * 4];
            for (int x = 0; x < width; ++x) {
                const float* p = row + 4 * x;
                image.at(x, y) = Color{p[0], p[1], p[2]} * inv_samples;
            }
        }
    }
    const double readback_ms = ms_since(read_start);
    GLuint64 gpu_ns = 0, shadow_ns = 0;
    glGetQueryObjectui64v(r.timer, GL_QUERY_RESULT, &gpu_ns);
    glGetQueryObjectui64v(r.shadow_timer, GL_QUERY_RESULT, &shadow_ns);
    output.stats = {};
    output.stats.shadow_ms = double(shadow_ns) * 1e-6;
    output.stats.gpu_ms = double(gpu_ns + shadow_ns) * 1e-6;
    output.stats.readback_ms = readback_ms;
    output.stats.tiles_ms = ms_since(gpu_start) - readback_ms;
    if (options.progress) options.progress(1.0f);
}

namespace {

// A map's prefiltered levels as float textures (1 x 1 black ones without a map).
void create_level_textures(const EnvironmentMap* map, GLuint levels[EnvironmentMap::kLevels]) {
    for (int k = 0; k < EnvironmentMap::kLevels; ++k) {
        const Image* level = map ? &map->level(k) : nullptr;
        const int w = level ? level->width : 1, h = level ? level->height : 1;
        glCreateTextures(GL_TEXTURE_2D, 1, &levels[k]);
        glTextureStorage2D(levels[k], 1, GL_RGB32F, w, h);
        if (level) glTextureSubImage2D(levels[k], 0, 0, 0, w, h, GL_RGB, GL_FLOAT, level->pixels.data());
    }
}

}  // namespace

void upload_environment(GlRenderer::Resources& r, const Scene& scene) {
    const Image* image = scene.environment && scene.environment->has_image() ? &scene.environment->image : nullptr;
    if (r.environment_levels[0] && image == r.environment_image) return;
    glDeleteTextures(EnvironmentMap::kLevels, r.environment_levels);
    r.environment_image = image;
    if (image) r.environment = std::make_unique<EnvironmentMap>(*scene.environment);
    create_level_textures(image ? r.environment.get() : nullptr, r.environment_levels);
}

void upload_own_environments(GlRenderer::Resources& r, const Scene& scene) {
    std::vector<GlRenderer::Resources::OwnEnvironment> kept;
    for (const Material& material : scene.materials) {
        const std::shared_ptr<const Environment>& source = material.reflection_environment;
        if (!source || !source->has_image()) continue;
        bool known = false;
        for (const auto& own : kept) known = known || own.source == source;
        if (known) continue;
        auto cached = std::find_if(r.own_environments.begin(), r.own_environments.end(),
                                   [&](const auto& own) { return own.source == source; });
        if (cached != r.own_environments.end()) {
            kept.push_back(std::move(*cached));
            r.own_environments.erase(cached);
            continue;
        }
        GlRenderer::Resources::OwnEnvironment own;
        own.source = source;
        own.map = std::make_unique<EnvironmentMap>(*source);
        create_level_textures(own.map.get(), own.levels);
        kept.push_back(std::move(own));
    }
    for (auto& dropped : r.own_environments) glDeleteTextures(EnvironmentMap::kLevels, dropped.levels);
    r.own_environments = std::move(kept);
}

std::string describe_context(int gpu) {
    std::unique_ptr<GlContext> context = GlContext::create_headless(gpu);
    const GlInfo& info = context->info();
    return "platform:   " + info.platform + "\nvendor:     " + info.vendor + "\nrenderer:   " + info.renderer +
           "\nversion:    " + info.version + "\nGLSL:       " + info.glsl_version +
           "\nanisotropy: " + std::to_string(info.max_anisotropy) + "\n";
}

}  // namespace senca::gl
