// An OpenGL 4.5 core-profile context to render into, without a window: EGL on the device
// platform (EGL_EXT_platform_device, how NVIDIA's driver renders headless; also Mesa's devices)
// or on Mesa's surfaceless platform (EGL_MESA_platform_surfaceless, llvmpipe on a machine with
// no GPU). A window's context (the viewer's, from GLFW) is taken as it is by `adopt_current`.
// GL functions are loaded by libepoxy, which follows whichever context is current.
#pragma once

#include <memory>
#include <string>

namespace senca::gl {

struct GlInfo {
    std::string platform;  // "EGL device 0", "EGL surfaceless", "window"
    std::string vendor, renderer, version, glsl_version;
    bool timer_queries = false;  // GL_ARB_timer_query (core in 3.3): GPU times of the passes
    float max_anisotropy = 1.0f; // GL_EXT_texture_filter_anisotropic / ARB (1: none)
};

class GlContext {
public:
    // A headless 4.5 core context, current on the calling thread. gpu < 0: the first EGL device
    // that gives one, else the surfaceless platform; gpu >= 0: that EGL device only. Throws
    // RenderError with one line saying why when none can be made.
    static std::unique_ptr<GlContext> create_headless(int gpu = -1);
    // The context current on this thread (made by a window library), which must be 4.5 core.
    static std::unique_ptr<GlContext> adopt_current();
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    // Makes the context current on the calling thread (a headless one; a window's stays as is).
    void make_current() const;
    const GlInfo& info() const { return info_; }

private:
    GlContext() = default;
    void read_info(const std::string& platform);
    void* display_ = nullptr;  // EGLDisplay, null for an adopted context
    void* context_ = nullptr;  // EGLContext
    GlInfo info_;
};

}  // namespace senca::gl
