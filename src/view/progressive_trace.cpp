#include "view/progressive_trace.h"

#include <exception>

#include "render/timed_render.h"
#include "trace/path_tracer.h"

namespace senca::view {

struct ProgressiveTrace::Job {
    Scene scene;  // everything but the mesh when mesh_changed is false
    bool mesh_changed = true;
    trace::TraceSettings settings;
    int width = 0, height = 0, max_samples = 0, threads = 0;
};

ProgressiveTrace::ProgressiveTrace() : worker_([this] { run(); }) {}

ProgressiveTrace::~ProgressiveTrace() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
    }
    wake_.notify_all();
    worker_.join();
}

void ProgressiveTrace::restart(const Scene& scene, bool mesh_changed, const trace::TraceSettings& settings, int width,
                               int height, int max_samples, int threads) {
    auto job = std::make_unique<Job>();
    // Everything the tracer reads but the mesh, which is copied only when it changed.
    job->mesh_changed = mesh_changed;
    job->scene.source = scene.source;
    job->scene.output = scene.output;
    job->scene.camera = scene.camera;
    job->scene.shading = scene.shading;
    job->scene.fog = scene.fog;
    job->scene.shadows = scene.shadows;
    job->scene.environment = scene.environment;
    job->scene.lights = scene.lights;
    job->scene.materials = scene.materials;
    if (mesh_changed) job->scene.mesh = scene.mesh;
    job->scene.output.width = width;
    job->scene.output.height = height;
    job->settings = settings;
    // Passes pick their ranges from the full render's 0..max-1 (as `senca render --time` does).
    job->settings.samples_per_pixel = kMaxSamplesPerPixel;
    job->width = width;
    job->height = height;
    job->max_samples = max_samples;
    job->threads = threads;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        // A pending job that never started had the mesh the worker has not seen yet.
        if (pending_ && pending_->mesh_changed && !mesh_changed) {
            job->scene.mesh = std::move(pending_->scene.mesh);
            job->mesh_changed = true;
        }
        pending_ = std::move(job);
        paused_ = false;
        samples_ = 0;
        fresh_ = false;  // an image of the old view is not taken after this
        ready_samples_ = 0;
    }
    wake_.notify_all();
}

void ProgressiveTrace::pause() {
    std::lock_guard<std::mutex> lock(mutex_);
    paused_ = true;
}

bool ProgressiveTrace::take(Image& mean, int& samples) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!fresh_) return false;
    mean = ready_;
    samples = ready_samples_;
    fresh_ = false;
    return true;
}

std::string ProgressiveTrace::error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
}

void ProgressiveTrace::run() {
    Scene scene;  // the worker's own copy: the window edits its scene meanwhile
    std::unique_ptr<trace::PathTracer> tracer;
    Image sums;
    int count = 0, max_samples = 0, threads = 0;
    while (true) {
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [&] {
                return quit_ || pending_ || (tracer && !paused_ && (max_samples == 0 || count < max_samples));
            });
            if (quit_) return;
            if (pending_) {
                std::unique_ptr<Job> job = std::move(pending_);
                lock.unlock();
                tracer.reset();
                Mesh mesh = job->mesh_changed ? std::move(job->scene.mesh) : std::move(scene.mesh);
                scene = std::move(job->scene);
                scene.mesh = std::move(mesh);
                max_samples = job->max_samples;
                threads = job->threads;
                count = 0;
                sums = Image(job->width, job->height);
                std::string error;
                try {
                    tracer = std::make_unique<trace::PathTracer>(scene, job->settings);
                } catch (const std::exception& e) {
                    error = e.what();
                }
                lock.lock();
                error_ = error;
                continue;  // a newer job may have come meanwhile
            }
        }
        RenderOptions options;
        options.threads = threads;
        tracer->accumulate(options, count, count + 1, sums);
        ++count;
        Image mean(sums.width, sums.height);
        // Divided as PathTracer::render_pixel divides, so the mean is an --spp render's bit for bit.
        for (size_t i = 0; i < sums.pixels.size(); ++i) mean.pixels[i] = sums.pixels[i] / float(count);
        std::lock_guard<std::mutex> lock(mutex_);
        if (pending_) continue;  // restarted meanwhile: this sample belongs to the old view
        ready_ = std::move(mean);
        ready_samples_ = count;
        fresh_ = true;
        samples_ = count;
    }
}

}  // namespace senca::view
