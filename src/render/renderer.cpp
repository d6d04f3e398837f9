#include "render/renderer.h"

#include "core/error.h"
#include "gl/gl_renderer.h"
#include "raster/rasterizer.h"
#include "render/scene_overrides.h"
#include "trace/path_tracer.h"

namespace senca {

namespace {

// The scan-conversion backend: the scene's surface rendering method, passes on request.
class RasterRenderer final : public Renderer {
public:
    explicit RasterRenderer(const Scene& scene) : scene_(scene), rasterizer_(scene) {}
    void render(const RenderOptions& options, RenderOutput& output) override { rasterizer_.render(options, output); }
    std::string_view name() const override { return "raster"; }
    std::string label() const override { return std::string("raster, ") + method_name(scene_.shading.method); }
    bool draws_passes() const override { return true; }

private:
    const Scene& scene_;
    Rasterizer rasterizer_;
};

// The path tracer: linear radiance, no passes.
class TraceRenderer final : public Renderer {
public:
    TraceRenderer(const Scene& scene, const trace::TraceSettings& settings) : tracer_(scene, settings), settings_(settings) {}
    void render(const RenderOptions& options, RenderOutput& output) override { output = tracer_.render(options); }
    std::string_view name() const override { return "trace"; }
    std::string label() const override { return "trace, " + std::to_string(settings_.samples_per_pixel) + " spp"; }
    bool draws_passes() const override { return false; }

private:
    trace::PathTracer tracer_;
    trace::TraceSettings settings_;
};

constexpr std::string_view kNames[] = {"raster", "trace", "gl"};

}  // namespace

std::span<const std::string_view> renderer_names() { return kNames; }

std::unique_ptr<Renderer> make_renderer(std::string_view name, const Scene& scene, const RendererSettings& settings) {
    if (name == "raster") return std::make_unique<RasterRenderer>(scene);
    if (name == "trace") return std::make_unique<TraceRenderer>(scene, settings.trace);
    if (name == "gl") return std::make_unique<gl::GlRenderer>(scene, settings.gl);
    throw InputError("--backend: unknown backend '" + std::string(name) + "' (use raster, trace or gl)");
}

RendererSettings renderer_settings(int spp, int max_depth, uint32_t seed, bool gaussian_filter, int gpu) {
    RendererSettings settings;
    settings.trace.samples_per_pixel = spp;
    settings.trace.max_depth = max_depth;
    settings.trace.seed = seed;
    settings.trace.filter = gaussian_filter ? trace::PixelFilter::Gaussian : trace::PixelFilter::Box;
    settings.gl.gpu = gpu;
    return settings;
}

}  // namespace senca
