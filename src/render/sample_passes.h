// A path trace of a sample range in passes, so that it can stop between two passes and keep what
// it finished (`senca render --backend trace` on SIGINT or SIGTERM, render/interruption.h).
// Each pass adds its samples to one running sum per pixel in index order, so stopping or not, the
// image of the first k samples equals a render of exactly those k samples bit for bit (the same
// floats added in the same order, trace::PathTracer::accumulate). The first pass is one sample;
// later ones are as many as the measured rate fits in `pass_seconds`, at most doubling the count
// so far, at least one: a stop waits for at most about that long.
#pragma once

#include <functional>

#include "core/image.h"
#include "render/sample_parts.h"

namespace senca {

namespace trace {
class PathTracer;
}

struct PassedRender {
    Image color;      // the mean of samples range.begin .. range.begin + samples - 1 of every pixel
    int samples = 0;  // per pixel; range.count() unless stopped (0 if stopped before the first pass)
    bool stopped = false;
};

// Renders samples [range.begin, range.end) until done or stop() says so (asked before every
// pass); progress(fraction of the range done) from worker threads.
PassedRender render_in_passes(const trace::PathTracer& tracer, int width, int height, SampleRange range, int threads,
                              double pass_seconds, const std::function<bool()>& stop,
                              const std::function<void(float)>& progress = {});

}  // namespace senca
