#include "render/sample_passes.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "trace/path_tracer.h"

namespace senca {

PassedRender render_in_passes(const trace::PathTracer& tracer, int width, int height, SampleRange range, int threads,
                              double pass_seconds, const std::function<bool()>& stop,
                              const std::function<void(float)>& progress) {
    using Clock = std::chrono::steady_clock;
    Image sums(width, height);
    RenderOptions options;
    options.threads = threads;
    const Clock::time_point start = Clock::now();
    const int total = range.count();
    PassedRender result;
    int done = 0, pass = 1;
    while (done < total) {
        if (stop && stop()) {
            result.stopped = true;
            break;
        }
        const int begin = range.begin + done;
        if (progress)
            options.progress = [&progress, done, pass, total](float f) { progress((done + f * pass) / float(total)); };
        tracer.accumulate(options, begin, begin + pass, sums);
        done += pass;
        const double seconds_per_sample = std::chrono::duration<double>(Clock::now() - start).count() / done;
        const double fit = std::floor(pass_seconds / std::max(seconds_per_sample, 1e-9));
        pass = int(std::clamp(std::min(fit, double(done)), 1.0, double(total - done)));
    }
    result.samples = done;
    result.color = std::move(sums);
    if (done > 0)
        for (Color& c : result.color.pixels) c = c / float(done);  // as PathTracer::render divides
    return result;
}

}  // namespace senca
