#include "render/timed_render.h"

#include <algorithm>
#include <cmath>

#include "trace/path_tracer.h"

namespace senca {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }
}  // namespace

TimedRender render_for_time(const trace::PathTracer& tracer, int width, int height, double budget,
                            Clock::time_point start, int threads, const std::function<void(float, double)>& progress,
                            const std::function<bool()>& stop) {
    const double pixels = double(width) * height;
    Image sums(width, height);
    RenderOptions options;
    options.threads = threads;
    const Clock::time_point render_start = Clock::now();
    int done = 0, pass = 1;
    while (pass > 0) {
        const int begin = done;
        if (progress)
            options.progress = [&, begin, pass](float f) {
                progress(float(std::min(1.0, seconds_since(start) / budget)), (begin + double(f) * pass) * pixels);
            };
        tracer.accumulate(options, begin, begin + pass, sums);
        done += pass;
        const double seconds_per_sample = seconds_since(render_start) / done;  // one sample of every pixel
        const double left = budget - seconds_since(start);
        const double fit = std::floor(left / seconds_per_sample);
        pass = int(std::min({double(done), fit, double(kMaxSamplesPerPixel - done)}));
        if (stop && stop()) pass = 0;
    }
    TimedRender result;
    result.seconds = seconds_since(start);
    result.samples = done;
    result.color = std::move(sums);
    for (Color& c : result.color.pixels) c = c / float(done);  // as PathTracer::render_pixel divides
    return result;
}

}  // namespace senca
