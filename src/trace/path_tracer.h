// The path-tracing backend: Kajiya's rendering equation by unidirectional path tracing.
//
//   L(p, wo) = Le(p, wo) + integral f(p, wo, wi) L(p', -wi) cos(theta_i) dwi
//
// Camera rays from senca's Camera with the rasterizer's image geometry (pixel (x, y) covers
// [x, x+1) x [y, y+1), row 0 at the top, the near and far planes clip), their offsets drawn
// from the pixel filter (box or gaussian, src/trace/pixel_filter.h). At every vertex,
// next-event estimation:
//   - point and spot lights (delta lights), with the raster backend's conventions: the light's
//     diffuse colour I_sd is its intensity and att * spot its falloff, so the reflected radiance
//     is f(wo, wi) I_sd att(d) spot cos(theta_i); with attenuation [0, 0, 1] att = 1/d^2, the
//     physical inverse square law of a point light of intensity I_sd. A directional light gives
//     f I_sd cos(theta_i) (I_sd is its irradiance at normal incidence). The ambient and specular
//     light colours have no physical meaning here and are ignored, as is the global ambient.
//     For a Lambert surface f = p_d / pi, so the direct light of a trace is the raster diffuse
//     term divided by pi (the classic model's p_d max(0, n.l) is pi times the BRDF's).
//   - emissive triangles (material emission > 0) are area lights of radiance Le = emission,
//     from their front face only; one is chosen by power (area x mean Le) and sampled uniformly
//     by area, combined with BSDF sampling by multiple importance sampling (power heuristic).
//   - the environment (src/trace/environment_light.h): the scene's [environment] map or colour,
//     else the constant [output] background, an infinitely distant light; one sample per vertex
//     (the map by luminance x sin theta, a constant sky by the cosine), a shadow ray to
//     infinity, MIS (power heuristic) against the BSDF-sampled rays that escape.
// Delta BSDFs (mirror, glass) take no light samples: what they see counts whole.
// The BSDF is Lambert (p_d) for a material without specular colour, else the energy-conserving
// Phong lobe (trace::Bsdf). Surfaces reflect from both sides (the shading frame turns to the
// viewer); emission is one-sided. Russian roulette from the third bounce on, at most
// max_depth bounces. A camera ray that hits nothing sees the environment.
//
// Tiles of 16x16 pixels are the parallel work (TBB); every pixel's random numbers come from
// its own seed (trace::PixelSampler), so the image is the same for any thread count. A pixel's
// camera rays are traced together, as one coherent stream (Embree's packets); every later ray
// alone.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "render/render_options.h"
#include "scene/scene.h"
#include "trace/accelerator.h"
#include "trace/bsdf.h"
#include "trace/environment_light.h"
#include "trace/pixel_filter.h"
#include "trace/trace_settings.h"

namespace senca::trace {

// The BSDF of a classic material: Lambert without a specular colour, else Phong.
Bsdf bsdf_for(const Material& material);

class PathTracer {
public:
    // Builds the acceleration structure and the light lists (the scene must outlive the tracer).
    PathTracer(const Scene& scene, const TraceSettings& settings);
    ~PathTracer();
    PathTracer(const PathTracer&) = delete;
    PathTracer& operator=(const PathTracer&) = delete;

    // Renders one frame: linear radiance in RenderOutput::color (no passes).
    RenderOutput render(const RenderOptions& options) const;
    // Renders samples [begin, end) of every pixel, 0 <= begin < end <= samples_per_pixel (each
    // with its random numbers of the full render), their mean in RenderOutput::color; the
    // acceleration structure is reused, so a range costs only its samples.
    RenderOutput render(const RenderOptions& options, int begin, int end) const;
    // Adds samples [begin, end) of every pixel to sums (width x height), one after another in
    // index order. Ranges [0, a), [a, b), ... accumulated into one image and divided by the
    // count give an --spp render of that count bit for bit: the same floats added in the same
    // order (`senca render --time` renders so, pass after pass).
    void accumulate(const RenderOptions& options, int begin, int end, Image& sums) const;
    // The ray queries (nearest hits, shadow rays) traced so far, for rays/s measurements.
    const Accelerator& accelerator() const { return *accelerator_; }
    // The estimate of one pixel (the average of its samples in the settings' sample range).
    Color render_pixel(int x, int y) const;

private:
    Ray camera_ray(float px, float py) const;
    // The camera ray of pixel (x, y) through film position `film` in [0, 1)^2 (the sample's
    // first pair of dimensions), by the pixel filter.
    Ray film_ray(int x, int y, Vec2 film) const;
    // The radiance along a path that starts with `ray` and its nearest hit `hit`, its further
    // random numbers from `sampler` (started at the sample's second pair).
    Color trace_path(Ray ray, std::optional<Hit> hit, class PixelSampler& sampler) const;
    // The radiance a triangle emits at barycentrics (b1, b2): its material's emission, or its
    // emission texture's value there (shading/surface.h's parameters; never negative).
    Color emitted(uint32_t triangle, float b1, float b2) const;
    // Clamps a sample range to 0..samples_per_pixel (end < 0: to the end), at least one sample.
    void clamp_sample_range(int& begin, int& end) const;
    // Adds samples [begin, end) of pixel (x, y) to sum, in index order (non-finite ones as 0).
    void add_samples(int x, int y, int begin, int end, Color& sum) const;

    const Scene& scene_;
    TraceSettings settings_;
    std::unique_ptr<Accelerator> accelerator_;
    std::vector<Bsdf> bsdfs_;  // per material
    // Emissive triangles: their ids, the CDF of choosing them, and per triangle the
    // probability of choosing it (0 for others), its area and its unit geometric normal (made
    // once here rather than at every hit and light sample).
    std::vector<uint32_t> emitters_;
    std::vector<float> emitter_cdf_;
    std::vector<float> triangle_pmf_;
    std::vector<float> triangle_area_;
    std::vector<Vec3> triangle_normal_;
    std::vector<float> spot_cos_cutoff_;
    EnvironmentLight environment_;
    bool sample_environment_ = false;  // the environment is a light worth sampling
    CameraRays camera_rays_;  // scene/camera.h
};

}  // namespace senca::trace
