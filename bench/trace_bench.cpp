// The path tracer benchmark: paths and rays per second on the Cornell box, against Embree's own
// throughput on the same BVH in the same run.
//
//   trace_bench [--runs N] [--threads N] [--size S] [--spp N] [--max-depth N]
//
// Defaults: scenes/cornell-box.toml at 512x512, 64 samples per pixel, at most 8 bounces, 2
// threads (a TBB arena), 3 runs. Each run renders the image, counting the renderer's rays
// through the Accelerator's per-thread counters: every nearest-hit query and every shadow ray,
// one each whether it was traced alone (rtcIntersect1, rtcOccluded1) or as one ray of a
// stream (a pixel's camera rays, rtcIntersect1M: each ray of the stream counts once). Then it
// traces as many rays with bare rtcIntersect1 calls: origins uniform inside the box's bounds,
// directions uniform on the sphere, from a pool generated before the clock starts. It prints
// the medians and the ratio renderer rays/s : raw rays/s against its target of 0.8, the share
// of the render's time that is not traversal.
#include <embree3/rtcore.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "scene/scene_loader.h"
#include "trace/accelerator.h"
#include "trace/embree_ray.h"
#include "trace/path_tracer.h"

using namespace senca;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// CPU seconds of all the process's threads: on a shared machine a rate per CPU second is what
// the code achieves, where the wall clock also counts the time other processes had the cores.
double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct RawRay {
    float ox, oy, oz, dx, dy, dz;
};

// Rays with origins uniform in the bounds and directions uniform on the unit sphere.
std::vector<RawRay> random_rays(const Bounds& bounds, size_t count) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<RawRay> rays(count);
    const Vec3 extent = bounds.hi - bounds.lo;
    for (RawRay& r : rays) {
        r.ox = bounds.lo.x + unit(rng) * extent.x;
        r.oy = bounds.lo.y + unit(rng) * extent.y;
        r.oz = bounds.lo.z + unit(rng) * extent.z;
        const float z = 1.0f - 2.0f * unit(rng), phi = 6.2831853f * unit(rng);
        const float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
        r.dx = s * std::cos(phi);
        r.dy = s * std::sin(phi);
        r.dz = z;
    }
    return rays;
}

struct Timing {
    double wall = 0, cpu = 0;  // seconds
};

// The time to trace `count` rays from the pool (cycled) with rtcIntersect1 on `threads` threads.
Timing time_raw_intersect(RTCScene scene, const std::vector<RawRay>& pool, uint64_t count, int threads,
                          uint64_t& hits) {
    std::atomic<uint64_t> hit_total{0};
    constexpr uint64_t kChunk = 4096;
    const uint64_t chunks = (count + kChunk - 1) / kChunk;
    tbb::task_arena arena(threads);
    const Clock::time_point start = Clock::now();
    const double cpu_start = cpu_seconds();
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<uint64_t>(0, chunks, 1), [&](const tbb::blocked_range<uint64_t>& range) {
            uint64_t local_hits = 0;
            for (uint64_t chunk = range.begin(); chunk != range.end(); ++chunk) {
                const uint64_t end = std::min(count, (chunk + 1) * kChunk);
                for (uint64_t i = chunk * kChunk; i < end; ++i) {
                    const RawRay& r = pool[i % pool.size()];
                    RTCIntersectContext context;
                    rtcInitIntersectContext(&context);
                    RTCRayHit rh = trace::nearest_hit_query({r.ox, r.oy, r.oz}, {r.dx, r.dy, r.dz}, 0.0f, INFINITY);
                    rtcIntersect1(scene, &context, &rh);
                    local_hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                }
            }
            hit_total += local_hits;
        });
    });
    const Timing timing{seconds_since(start), cpu_seconds() - cpu_start};
    hits = hit_total;
    return timing;
}

int int_argument(int argc, char** argv, int& i) {
    if (i + 1 >= argc) throw InputError(std::string(argv[i]) + ": needs a value");
    return std::atoi(argv[++i]);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        int runs = 3, threads = 2, size = 512, spp = 64, max_depth = 8;
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (a == "--runs") runs = std::max(1, int_argument(argc, argv, i));
            else if (a == "--threads") threads = std::max(1, int_argument(argc, argv, i));
            else if (a == "--size") size = std::max(1, int_argument(argc, argv, i));
            else if (a == "--spp") spp = std::max(1, int_argument(argc, argv, i));
            else if (a == "--max-depth") max_depth = std::max(0, int_argument(argc, argv, i));
            else throw InputError("unknown argument '" + a + "' (use --runs, --threads, --size, --spp, --max-depth)");
        }
        Scene scene = load_scene(std::string(SENCA_SOURCE_DIR) + "/scenes/cornell-box.toml");
        scene.output.width = size;
        scene.output.height = size;
        trace::TraceSettings settings;
        settings.samples_per_pixel = spp;
        settings.max_depth = max_depth;
        trace::PathTracer tracer(scene, settings);
        const trace::Accelerator& accelerator = tracer.accelerator();
        const std::vector<RawRay> pool = random_rays(mesh_bounds(scene.mesh), size_t(1) << 20);

        RenderOptions options;
        options.threads = threads;
        const double paths = double(size) * size * spp;
        std::vector<double> path_rates, ray_rates, raw_rates, cpu_ray_rates, cpu_raw_rates;
        trace::RayCounts counts;
        uint64_t hits = 0;
        for (int run = 0; run < runs; ++run) {
            accelerator.reset_ray_counts();
            const Clock::time_point start = Clock::now();
            const double cpu_start = cpu_seconds();
            tracer.render(options);
            const Timing render{seconds_since(start), cpu_seconds() - cpu_start};
            counts = accelerator.ray_counts();
            const double rays = double(counts.total());
            path_rates.push_back(paths / render.wall);
            ray_rates.push_back(rays / render.wall);
            cpu_ray_rates.push_back(rays / render.cpu);
            const Timing raw = time_raw_intersect(accelerator.embree_scene(), pool, counts.total(), threads, hits);
            raw_rates.push_back(rays / raw.wall);
            cpu_raw_rates.push_back(rays / raw.cpu);
            std::printf("run %d: render %.2f s (%.2f CPU s, %llu rays), raw %.2f s (%.2f CPU s)\n", run + 1, render.wall,
                        render.cpu, static_cast<unsigned long long>(counts.total()), raw.wall, raw.cpu);
        }
        const double path_rate = median(path_rates), ray_rate = median(ray_rates), raw_rate = median(raw_rates);
        std::printf("scene: cornell-box.toml %dx%d, %d spp, max depth %d, %d threads, %d runs (medians)\n", size, size,
                    spp, max_depth, threads, runs);
        std::printf("rays per path: %.2f (%.2f nearest-hit, %.2f shadow); raw rays hitting: %.1f %%\n",
                    double(counts.total()) / paths, double(counts.intersect) / paths, double(counts.occluded) / paths,
                    100.0 * double(hits) / double(counts.total()));
        std::printf("paths/s:              %.3f M\n", path_rate * 1e-6);
        std::printf("renderer rays/s:      %.3f M\n", ray_rate * 1e-6);
        std::printf("raw rtcIntersect1/s:  %.3f M\n", raw_rate * 1e-6);
        std::printf("ratio renderer:raw:   %.2f (target >= 0.8)\n", ray_rate / raw_rate);
        const double cpu_ray_rate = median(cpu_ray_rates), cpu_raw_rate = median(cpu_raw_rates);
        std::printf("per CPU second:       renderer %.3f M rays, raw %.3f M rays, ratio %.2f (target >= 0.8)\n",
                    cpu_ray_rate * 1e-6, cpu_raw_rate * 1e-6, cpu_ray_rate / cpu_raw_rate);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "trace_bench: %s\n", e.what());
        return 1;
    }
}
