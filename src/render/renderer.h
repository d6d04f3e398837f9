// The renderer interface: one frame of a Scene by any backend (pbrt-v4 creates its integrators
// by name the same way). The command, the viewer and the Python module call this and nothing
// below it, so `raster`, `trace` and `gl` are three implementations of one request:
//
//   the Scene       camera, image size, samples per pixel, output transform (scene/scene.h)
//   RenderOptions   threads, passes, progress (render/render_options.h)
//   RendererSettings each backend's own settings, beside them
//
// A Renderer is made for one Scene, which must outlive it. What may change in the scene between
// two frames is the backend's to say (see each backend's header); a new Renderer always sees the
// scene as it is.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "gl/gl_settings.h"
#include "render/render_options.h"
#include "scene/scene.h"
#include "trace/trace_settings.h"

namespace senca {

struct RendererSettings {
    trace::TraceSettings trace;  // --backend trace
    gl::GlSettings gl;           // --backend gl
};

class Renderer {
public:
    virtual ~Renderer() = default;
    // Renders one frame into output, reusing its images where their size fits.
    virtual void render(const RenderOptions& options, RenderOutput& output) = 0;
    RenderOutput render(const RenderOptions& options) {
        RenderOutput output;
        render(options, output);
        return output;
    }
    // The backend's name, as make_renderer takes it.
    virtual std::string_view name() const = 0;
    // A caption for a panel of a comparison, e.g. "raster, Phong" or "trace, 64 spp".
    virtual std::string label() const = 0;
    // Whether RenderOptions::passes gives the ambient, diffuse, specular and emission images.
    virtual bool draws_passes() const = 0;
};

// The backends' settings from the options the command and the library take alike.
RendererSettings renderer_settings(int spp, int max_depth, uint32_t seed, bool gaussian_filter, int gpu);

// "raster", "trace", "gl", in that order.
std::span<const std::string_view> renderer_names();

// The backend of that name for the scene (an InputError naming the choices for another name).
// The GL backend throws RenderError, one line saying why, when no OpenGL 4.5 context can be made.
std::unique_ptr<Renderer> make_renderer(std::string_view name, const Scene& scene, const RendererSettings& settings = {});

}  // namespace senca
