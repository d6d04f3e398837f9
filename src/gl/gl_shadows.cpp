#include "gl/gl_shadows.h"

#include <algorithm>
#include <limits>

#include <epoxy/gl.h>

#include "gl/gl_programs.h"
#include "gl/gl_textures.h"
#include "gl/glsl_library.h"

namespace senca::gl {

GlShadowMaps::~GlShadowMaps() {
    if (texture_) glDeleteTextures(1, &texture_);
    if (views_) glDeleteBuffers(1, &views_);
    if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
    if (program_) glDeleteProgram(program_);
    for (auto& [key, program] : masked_programs_) glDeleteProgram(program);
}

void GlShadowMaps::draw(const Scene& scene, unsigned vao, const std::vector<MaterialRange>& materials) {
    size_t triangles = 0;
    for (const MaterialRange& m : materials) triangles += m.count;
    plan_.plan(scene, scene.mesh.positions, triangles > 0);
    first_.assign(scene.lights.size(), -1);
    count_.assign(scene.lights.size(), 0);
    std::vector<const ShadowMaps::View*> views;
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        if (!plan_.casts_shadows(i)) continue;
        first_[i] = int(views.size());
        count_[i] = int(plan_.views(i).size());
        for (const ShadowMaps::View& v : plan_.views(i)) views.push_back(&v);
    }
    if (!views_) glCreateBuffers(1, &views_);
    std::vector<GpuShadowView> gpu(std::max<size_t>(1, views.size()));
    int size = 1;
    for (size_t k = 0; k < views.size(); ++k) {
        const ShadowMaps::View& v = *views[k];
        gpu[k] = {{v.origin.x, v.origin.y, v.origin.z, v.perspective ? 1.0f : 0.0f},
                  {v.right.x, v.right.y, v.right.z, v.half_extent},
                  {v.up.x, v.up.y, v.up.z, v.near},
                  {v.forward.x, v.forward.y, v.forward.z, float(v.size)}};
        size = std::max(size, v.size);
    }
    glNamedBufferData(views_, GLsizeiptr(gpu.size() * sizeof(GpuShadowView)), gpu.data(), GL_DYNAMIC_DRAW);
    const int layers = std::max<int>(1, int(views.size()));
    if (texture_size_ != size || texture_layers_ != layers) {
        if (texture_) glDeleteTextures(1, &texture_);
        glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &texture_);
        glTextureStorage3D(texture_, 1, GL_R32F, size, size, layers);
        glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        texture_size_ = size, texture_layers_ = layers;
    }
    if (views.empty()) return;
    if (!framebuffer_) glCreateFramebuffers(1, &framebuffer_);
    if (!program_) program_ = compile_program(shadow_depth_sources(), "the shadow maps");
    // Each material's triangles with its program: the plain one, or a cut-out's own.
    std::vector<unsigned> program_of(materials.size(), program_);
    for (size_t m = 0; m < materials.size(); ++m) {
        if (!materials[m].masked_source) continue;
        unsigned& p = masked_programs_[materials[m].masked_key];
        if (!p) p = compile_program(shadow_depth_sources(materials[m].masked_source), "the shadow maps of a cut-out");
        program_of[m] = p;
    }
    glBindVertexArray(vao);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendEquation(GL_MIN);  // the nearer key stays, whatever the order of the triangles
    glBlendFunc(GL_ONE, GL_ONE);
    const float infinity[4] = {std::numeric_limits<float>::infinity(), 0, 0, 0};
    for (size_t k = 0; k < views.size(); ++k) {
        const ShadowMaps::View& v = *views[k];
        glNamedFramebufferTextureLayer(framebuffer_, GL_COLOR_ATTACHMENT0, texture_, 0, GLint(k));
        glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
        glClearNamedFramebufferfv(framebuffer_, GL_COLOR, 0, infinity);
        glViewport(0, 0, v.size, v.size);
        for (size_t m = 0; m < materials.size(); ++m) {
            if (!materials[m].count) continue;
            const unsigned program = program_of[m];
            auto uniform = [&](const char* name) { return glGetUniformLocation(program, name); };
            glUseProgram(program);
            if (materials[m].masked_source && materials[m].textures) bind_material_textures(*materials[m].textures);
            glProgramUniform3f(program, uniform("u_origin"), v.origin.x, v.origin.y, v.origin.z);
            glProgramUniform3f(program, uniform("u_right"), v.right.x, v.right.y, v.right.z);
            glProgramUniform3f(program, uniform("u_up"), v.up.x, v.up.y, v.up.z);
            glProgramUniform3f(program, uniform("u_forward"), v.forward.x, v.forward.y, v.forward.z);
            glProgramUniform1i(program, uniform("u_perspective"), v.perspective);
            glProgramUniform1f(program, uniform("u_half_extent"), v.half_extent);
            glProgramUniform1f(program, uniform("u_near"), v.near);
            glProgramUniform1i(program, uniform("u_first_triangle"), GLint(materials[m].first));
            glDrawElements(GL_TRIANGLES, GLsizei(3 * materials[m].count), GL_UNSIGNED_INT,
                           reinterpret_cast<const void*>(3 * materials[m].first * sizeof(uint32_t)));
        }
    }
    glBlendEquation(GL_FUNC_ADD);
    glDisable(GL_BLEND);
}

void GlShadowMaps::bind() const {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kShadowViewBufferBinding, views_);
    glBindTextureUnit(kShadowMapUnit, texture_);
}

}  // namespace senca::gl
