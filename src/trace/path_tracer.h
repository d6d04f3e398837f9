// The path-tracing backend: Kajiya's rendering equation by unidirectional path tracing.
//
//   L(p, wo) = Le(p, wo) + integral f(p, wo, wi) L(p', -wi) cos(theta_i) dwi
//
// Camera rays from senca's Camera with the rasterizer's image geometry (pixel (x, y) covers
// [x, x+1) x [y, y+1), row 0 at the top, the near and far planes clip), a box filter over the
// pixel. At every vertex, next-event estimation:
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
// The BSDF is Lambert (p_d) for a material without specular colour, else the energy-conserving
// Phong lobe (trace::Bsdf). Surfaces reflect from both sides (the shading frame turns to the
// viewer); emission is one-sided. Russian roulette from the third bounce on, at most
// max_depth bounces. A camera ray that hits nothing sees [output] background; rays that
// escape after a bounce carry no light (no sky light in this milestone).
//
// Tiles of 16x16 pixels are the parallel work (TBB); every pixel's random numbers come from
// its own seed (trace::PixelSampler), so the image is the same for any thread count.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "raster/rasterizer.h"
#include "scene/scene.h"
#include "trace/bsdf.h"

namespace senca::trace {

class Accelerator;

struct TraceSettings {
    int samples_per_pixel = 64;
    int max_depth = 8;           // bounces: 0 gives emission and direct light only
    uint32_t seed = 0;
    int roulette_depth = 3;      // Russian roulette from this bounce on
    // The samples of every pixel to render: indices [sample_begin, sample_end) of the full
    // render's 0..samples_per_pixel-1 (sample_end < 0: to the end). Each keeps exactly the random
    // numbers (Sobol' index, scrambling seed) it has in the full render, and a pixel is the mean
    // of its range, so the sample-count-weighted mean of parts covering [0, spp) is the full
    // render's estimate up to float rounding (`senca render --sample-range`, `senca merge`).
    int sample_begin = 0;
    int sample_end = -1;
};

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
    // The estimate of one pixel (the average of its samples in the settings' sample range).
    Color render_pixel(int x, int y) const;

private:
    struct Ray {
        Vec3 origin, direction;
        float t_min, t_max;
    };
    Ray camera_ray(float px, float py) const;
    Color trace_sample(int x, int y, class PixelSampler& sampler) const;

    const Scene& scene_;
    TraceSettings settings_;
    std::unique_ptr<Accelerator> accelerator_;
    std::vector<Bsdf> bsdfs_;  // per material
    // Emissive triangles: their ids, the CDF of choosing them, and per triangle the
    // probability of choosing it (0 for others) and its area.
    std::vector<uint32_t> emitters_;
    std::vector<float> emitter_cdf_;
    std::vector<float> triangle_pmf_;
    std::vector<float> triangle_area_;
    std::vector<float> spot_cos_cutoff_;
    // The camera frame.
    Vec3 right_, up_, forward_;
    float half_width_, half_height_;  // of the image plane at distance 1 (perspective) or in world units
};

}  // namespace senca::trace
