// A path trace for a time budget (`senca render --time SECONDS`; the viewer's converging trace
// stands on the same passes): passes of samples, 1 then as many as the measured rate says fit
// in the time left, at most doubling the count so far (so the rate is measured again before the
// bigger passes). Each pass adds its samples to one running sum per pixel with their indices of a
// full render, so the image equals an --spp render of the count reached bit for bit. The budget
// runs from `start`; the last pass is predicted to end within it, so the overrun is the error of
// that prediction, at most about one pass. At least one sample is always rendered.
#pragma once

#include <chrono>
#include <functional>

#include "core/image.h"
#include "render/render_options.h"

namespace senca {

namespace trace {
class PathTracer;
}

// The most samples per pixel a render takes (the --spp limit); a timed trace's tracer is made
// with this many so that its passes can pick their ranges from 0..kMaxSamplesPerPixel-1.
inline constexpr int kMaxSamplesPerPixel = 1 << 20;

struct TimedRender {
    Image color;      // the mean of samples 0..samples-1 of every pixel
    int samples = 0;  // per pixel
    double seconds = 0;
};

// progress(share of the budget used, paths traced so far), from worker threads; stop() asked
// after every pass ends the render early (a signal, render/interruption.h), with what it has.
TimedRender render_for_time(const trace::PathTracer& tracer, int width, int height, double budget_seconds,
                            std::chrono::steady_clock::time_point start, int threads,
                            const std::function<void(float, double)>& progress = {},
                            const std::function<bool()>& stop = {});

}  // namespace senca
