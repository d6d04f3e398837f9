// The path tracer's settings (trace/path_tracer.h), apart from the tracer so that front ends
// and the renderer factory (render/renderer.h) can name them without Embree's headers.
#pragma once

#include <cstdint>

#include "trace/pixel_filter.h"

namespace senca::trace {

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
    // How each camera sample's position in its pixel is drawn (`senca render --filter`).
    PixelFilter filter = PixelFilter::Box;
    // Light samples toward the environment; false leaves it to BSDF sampling alone (a
    // baseline to measure importance sampling against, not for rendering).
    bool sample_environment = true;
};

}  // namespace senca::trace
