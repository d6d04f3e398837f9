// The GL backend's benchmark: frames per second of --backend gl on the benchmark scenes, by GPU
// timer queries and by the wall clock, the shadow pass, the main pass and the read-back apart,
// the upload, and the CPU rasterizer's frame time of the same scene in the same run beside it.
//
//   gl_bench [--frames N] [--threads N] [--gpu N] [--no-cpu] [SCENE.toml:METHOD ...]
//
// Without cases: the 1M-triangle sphere (Gouraud, Phong) at 1920x1080, the bunny and the shaded
// bunny (Gouraud, Phong), the fill-bound scene (Phong) and the gallery at 1920x1080 with its
// shadows (Phong). On llvmpipe both backends run on the CPU: the ratio is for the record.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "gl/gl_renderer.h"
#include "raster/rasterizer.h"
#include "render/scene_overrides.h"
#include "scene/scene_loader.h"

using namespace senca;

namespace {

struct Case {
    std::string scene;
    std::string method;
    int width = 0, height = 0;  // 0: the scene's size
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
    int frames = 9, threads = 2, gpu = -1;
    bool cpu = true;
    std::vector<Case> cases;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) {
            frames = std::max(1, std::atoi(argv[++i]));
        } else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
            threads = std::atoi(argv[++i]);
        } else if (!std::strcmp(argv[i], "--gpu") && i + 1 < argc) {
            gpu = std::atoi(argv[++i]);
        } else if (!std::strcmp(argv[i], "--no-cpu")) {
            cpu = false;
        } else {
            const std::string arg = argv[i];
            const size_t colon = arg.rfind(':');
            if (colon == std::string::npos) {
                std::fprintf(stderr, "gl_bench: expected SCENE.toml:METHOD, got '%s'\n", argv[i]);
                return 2;
            }
            cases.push_back({arg.substr(0, colon), arg.substr(colon + 1)});
        }
    }
    if (cases.empty()) {
        const std::string src = SENCA_SOURCE_DIR, bin = SENCA_BINARY_DIR;
        const std::string sphere = src + "/bench/scenes/sphere-1m.toml", bunny = bin + "/bench/bunny.toml",
                          shaded = bin + "/bench/bunny-shaded.toml", fill = src + "/bench/scenes/fill-bound.toml",
                          gallery = src + "/scenes/gallery.toml";
        cases = {{sphere, "gouraud"}, {sphere, "phong"}, {bunny, "gouraud"},  {bunny, "phong"},
                 {shaded, "gouraud"}, {shaded, "phong"}, {fill, "phong"},     {gallery, "phong", 1920, 1080}};
    }
    try {
        gl::GlSettings settings;
        settings.gpu = gpu;
        std::shared_ptr<gl::GlContext> context(gl::GlContext::create_headless(gpu));
        const gl::GlInfo& info = context->info();
        std::printf("senca GL backend: %s, %s, %s (%s)\n", info.vendor.c_str(), info.renderer.c_str(), info.version.c_str(),
                    info.platform.c_str());
        std::printf("median of %d frames after one warm-up frame; fps by GPU time (timer queries) and by the wall clock\n",
                    frames);
        std::printf("(wall: the whole frame with the read-back; shadow, main: GPU ms of the passes; cpu_ms: the CPU rasterizer, %d threads)\n",
                    threads);
        std::printf("%-18s %-8s %9s %10s %9s %9s %9s %8s %8s %8s %9s %8s %9s\n", "scene", "method", "triangles", "size",
                    "gpu_fps", "wall_fps", "upload_ms", "shadow", "main", "readback", "wall_ms", "cpu_ms", "cpu/gl");
        for (const Case& c : cases) {
            Scene scene = load_scene(c.scene);
            SceneOverrides o;
            o.method = parse_shading_method(c.method);
            if (c.width) o.width = c.width, o.height = c.height;
            apply_overrides(scene, o);
            gl::GlRenderer renderer(scene, context);
            RenderOptions options;
            options.threads = threads;
            RenderOutput frame;
            renderer.render(options, frame);  // warm-up: programs, framebuffers
            std::vector<double> wall, gpu_ms, shadow, main_pass, readback;
            for (int i = 0; i < frames; ++i) {
                const auto start = std::chrono::steady_clock::now();
                renderer.render(options, frame);
                wall.push_back(ms_since(start));
                gpu_ms.push_back(frame.stats.gpu_ms);
                shadow.push_back(frame.stats.shadow_ms);
                main_pass.push_back(frame.stats.gpu_ms - frame.stats.shadow_ms);
                readback.push_back(frame.stats.readback_ms);
            }
            double cpu_ms = 0;
            if (cpu) {
                Rasterizer rasterizer(scene);
                RenderOutput cpu_frame;
                rasterizer.render(options, cpu_frame);
                std::vector<double> times;
                for (int i = 0; i < frames; ++i) {
                    const auto start = std::chrono::steady_clock::now();
                    rasterizer.render(options, cpu_frame);
                    times.push_back(ms_since(start));
                }
                cpu_ms = median(times);
            }
            const std::string name = c.scene.substr(c.scene.find_last_of('/') + 1);
            const std::string size = std::to_string(scene.output.width) + "x" + std::to_string(scene.output.height);
            const double wall_ms = median(wall), g = median(gpu_ms);
            std::printf("%-18s %-8s %9zu %10s %9.1f %9.1f %9.1f %8.2f %8.2f %8.2f %9.2f %8.2f %9.2f\n", name.c_str(),
                        c.method.c_str(), scene.mesh.triangle_count(), size.c_str(), g > 0 ? 1000.0 / g : 0.0,
                        1000.0 / wall_ms, renderer.upload_ms(), median(shadow), median(main_pass), median(readback), wall_ms,
                        cpu_ms, cpu ? cpu_ms / wall_ms : 0.0);
            std::fflush(stdout);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gl_bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
