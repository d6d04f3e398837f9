// The GL backend: the Scene drawn by OpenGL 4.5 with the lighting model in GLSL
// (gl/glsl_library.h), the same definitions as the CPU rasterizer (raster/rasterizer.h):
//
//   flat, Gouraud and Phong shading (gl/gl_programs.h says where each lights), Phong or Blinn
//   specular, a local or infinite viewer, two-sided lighting, perspective or screen
//   interpolation, culling; directional, point and spot lights with attenuation, exponent,
//   cutoff and penumbra, any number of them (a storage buffer); emission, global ambient, the
//   classic clamp; every bsdf of shading/reflectance.h; fog linear / exp / exp2, planar or
//   radial, and height fog; the four passes.
//   Supersamples: the frame is drawn once per sample of the rasterizer's pattern
//   (raster/sample_pattern.h), the projection shifted so that the pixel centre falls on the
//   sample, and the samples' images averaged in float, so edges are covered as the CPU covers
//   them (not by the driver's MSAA positions).
//
// Not drawn yet (a warning says so, once per render): texture nodes (materials draw their
// constant parameters), alpha masks, materials' own reflection maps.
//
// The mesh is uploaded once; lights, materials, camera and settings are read from the Scene at
// every frame, so they may change between frames (the viewer's edits). Renders on one GlRenderer
// run one at a time on the thread that made it (a GL context is current on one thread).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "gl/gl_context.h"
#include "gl/gl_settings.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace senca::gl {

class GlRenderer final : public Renderer {
public:
    // Makes a headless context (gl/gl_context.h) and uploads the mesh.
    GlRenderer(const Scene& scene, const GlSettings& settings);
    // Renders with a context current on this thread already (a window's).
    GlRenderer(const Scene& scene, std::shared_ptr<GlContext> context);
    ~GlRenderer() override;

    using Renderer::render;
    void render(const RenderOptions& options, RenderOutput& output) override;
    std::string_view name() const override { return "gl"; }
    std::string label() const override;
    bool draws_passes() const override { return true; }

    const GlInfo& info() const { return context_->info(); }
    double upload_ms() const { return upload_ms_; }

    struct Resources;  // the GL objects (gl_renderer.cpp)

private:
    void upload_mesh();
    const Scene& scene_;
    std::shared_ptr<GlContext> context_;
    std::unique_ptr<Resources> gl_;
    double upload_ms_ = 0;
};

// The text of `senca info --gl`: the platform, vendor, renderer and version a context gets.
std::string describe_context(int gpu = -1);

}  // namespace senca::gl
