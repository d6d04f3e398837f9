#include "gl/gl_context.h"

#include <dlfcn.h>
#include <link.h>

#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include "core/error.h"

namespace senca::gl {

namespace {

bool has_extension(const char* list, std::string_view name) {
    if (!list) return false;
    std::string_view all(list);
    size_t at = 0;
    while ((at = all.find(name, at)) != std::string_view::npos) {
        const size_t end = at + name.size();
        if ((at == 0 || all[at - 1] == ' ') && (end == all.size() || all[end] == ' ')) return true;
        at = end;
    }
    return false;
}

std::string egl_error_name(EGLint error) {
    switch (error) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        default: return "EGL error " + std::to_string(error);
    }
}

// A 4.5 core context on an initialised display, current without a surface; null (and why) if not.
EGLContext make_core_context(EGLDisplay display, std::string& why) {
    const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
        why = "no EGL_KHR_surfaceless_context";
        return EGL_NO_CONTEXT;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        why = "no desktop OpenGL API (" + egl_error_name(eglGetError()) + ")";
        return EGL_NO_CONTEXT;
    }
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
        const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
        EGLint count = 0;
        if (!eglChooseConfig(display, wanted, &config, 1, &count) || count < 1) {
            why = "no OpenGL config";
            return EGL_NO_CONTEXT;
        }
    }
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
    if (context == EGL_NO_CONTEXT) {
        why = "no OpenGL 4.5 core context (" + egl_error_name(eglGetError()) + ")";
        return EGL_NO_CONTEXT;
    }
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
        why = "the context cannot be made current (" + egl_error_name(eglGetError()) + ")";
        eglDestroyContext(display, context);
        return EGL_NO_CONTEXT;
    }
    return context;
}

// Keeps the driver libraries that EGL loaded (Mesa's libEGL_mesa, its DRI driver, libglapi) in
// the process until it exits, rather than until eglTerminate unloads them: Mesa keeps a few small
// allocations for the life of the process, and with the library still mapped a leak checker's
// report names it (tests/lsan.supp suppresses it) instead of an unknown module.
void keep_driver_libraries_loaded() {
    std::vector<std::string> paths;
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* data) {
            const std::string_view name = info->dlpi_name ? info->dlpi_name : "";
            if (name.find("_dri.so") != std::string_view::npos || name.find("libEGL_") != std::string_view::npos ||
                name.find("libglapi") != std::string_view::npos || name.find("libgallium") != std::string_view::npos)
                static_cast<std::vector<std::string>*>(data)->emplace_back(name);
            return 0;
        },
        &paths);
    for (const std::string& path : paths) dlopen(path.c_str(), RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
}

}  // namespace

std::unique_ptr<GlContext> GlContext::create_headless(int gpu) {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!client) throw RenderError("--backend gl: EGL has no client extensions (EGL 1.5 with EGL_EXT_client_extensions is needed)");
    std::vector<std::string> tried;

    auto try_display = [&](EGLDisplay display, const std::string& platform) -> std::unique_ptr<GlContext> {
        if (display == EGL_NO_DISPLAY) {
            tried.push_back(platform + ": no display");
            return nullptr;
        }
        EGLint major = 0, minor = 0;
        if (!eglInitialize(display, &major, &minor)) {
            tried.push_back(platform + ": " + egl_error_name(eglGetError()));
            return nullptr;
        }
        std::string why;
        EGLContext context = make_core_context(display, why);
        if (context == EGL_NO_CONTEXT) {
            tried.push_back(platform + ": " + why);
            eglTerminate(display);
            return nullptr;
        }
        keep_driver_libraries_loaded();
        std::unique_ptr<GlContext> result(new GlContext());
        result->display_ = display;
        result->context_ = context;
        result->read_info(platform);
        return result;
    };

    if (has_extension(client, "EGL_EXT_device_enumeration") && has_extension(client, "EGL_EXT_platform_device")) {
        EGLint count = 0;
        eglQueryDevicesEXT(0, nullptr, &count);
        std::vector<EGLDeviceEXT> devices(size_t(std::max(count, 0)));
        if (count > 0) eglQueryDevicesEXT(count, devices.data(), &count);
        if (gpu >= count)
            throw RenderError("--gpu " + std::to_string(gpu) + ": there are " + std::to_string(count) +
                              " EGL devices (0.." + std::to_string(count - 1) + ")");
        for (EGLint i = 0; i < count; ++i) {
            if (gpu >= 0 && i != gpu) continue;
            EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[size_t(i)], nullptr);
            if (auto context = try_display(display, "EGL device " + std::to_string(i))) return context;
        }
    } else if (gpu >= 0) {
        throw RenderError("--gpu " + std::to_string(gpu) + ": EGL cannot enumerate devices (no EGL_EXT_platform_device)");
    }
    if (gpu < 0 && has_extension(client, "EGL_MESA_platform_surfaceless")) {
        EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (auto context = try_display(display, "EGL surfaceless")) return context;
    }
    std::string message = "--backend gl: no OpenGL 4.5 core context";
    if (tried.empty()) message += " (EGL offers neither the device nor the surfaceless platform)";
    for (size_t i = 0; i < tried.size(); ++i) message += (i ? "; " : " (") + tried[i] + (i + 1 == tried.size() ? ")" : "");
    throw RenderError(message);
}

std::unique_ptr<GlContext> GlContext::adopt_current() {
    std::unique_ptr<GlContext> result(new GlContext());
    result->read_info("window");
    return result;
}

GlContext::~GlContext() {
    if (!display_) return;
    EGLDisplay display = static_cast<EGLDisplay>(display_);
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, static_cast<EGLContext>(context_));
    eglTerminate(display);
    eglReleaseThread();  // the thread's EGL state, so the driver can end its own threads
}

void GlContext::make_current() const {
    if (!display_) return;
    eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE, static_cast<EGLContext>(context_));
}

void GlContext::read_info(const std::string& platform) {
    auto text = [](GLenum name) {
        const GLubyte* s = glGetString(name);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    info_.platform = platform;
    info_.vendor = text(GL_VENDOR);
    info_.renderer = text(GL_RENDERER);
    info_.version = text(GL_VERSION);
    info_.glsl_version = text(GL_SHADING_LANGUAGE_VERSION);
    if (epoxy_gl_version() < 45)
        throw RenderError("--backend gl: " + platform + " gives OpenGL " + info_.version + " (" + info_.renderer +
                          "); 4.5 core is needed");
    info_.timer_queries = true;  // core since 3.3
    if (epoxy_has_gl_extension("GL_ARB_texture_filter_anisotropic") ||
        epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic"))
        glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &info_.max_anisotropy);
}

}  // namespace senca::gl
