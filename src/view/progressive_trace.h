// The viewer's converging path trace: the CPU path tracer adds one sample per pixel at a time
// in a thread of its own, and the window shows the mean so far with its sample count. Samples
// keep their indices of a full render (PathTracer::accumulate), so the picture after N samples
// is `senca render --backend trace --spp N` of the same view bit for bit. An edit restarts it:
// restart() hands the worker a copy of the scene and returns at once; the worker takes it when
// the sample pass in flight ends, so the interface never waits for the tracer.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "core/image.h"
#include "scene/scene.h"
#include "trace/trace_settings.h"

namespace senca::view {

class ProgressiveTrace {
public:
    ProgressiveTrace();
    ~ProgressiveTrace();
    ProgressiveTrace(const ProgressiveTrace&) = delete;
    ProgressiveTrace& operator=(const ProgressiveTrace&) = delete;

    // Starts again from no samples for this scene (copied; its mesh only when mesh_changed or on
    // the first call) at width x height, up to max_samples per pixel (0: no end).
    void restart(const Scene& scene, bool mesh_changed, const trace::TraceSettings& settings, int width, int height,
                 int max_samples, int threads);
    // Stops adding samples (the image so far stays).
    void pause();
    // The mean of the samples so far and their count, if a newer one is ready than the last taken.
    bool take(Image& mean, int& samples);
    int samples() const { return samples_.load(); }
    // A one-line error of the last restart's scene (e.g. a tracer that could not be made).
    std::string error() const;

private:
    struct Job;
    void run();
    std::unique_ptr<Job> pending_;  // the next job, taken by the worker between passes
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    bool quit_ = false;
    bool paused_ = false;
    std::atomic<int> samples_{0};
    Image ready_;         // the latest mean
    int ready_samples_ = 0;
    bool fresh_ = false;  // ready_ not taken yet
    std::string error_;
    std::thread worker_;
};

}  // namespace senca::view
