// The rasterizer benchmark: median ms per frame and peak memory for the benchmark scenes.
//
//   raster_bench [--frames N] [--threads N] [SCENE.toml:METHOD ...]
//
// Each case runs in a child process, so its peak resident memory is its own. Without
// cases it runs the standard set: the 1M-triangle sphere (Gouraud, Phong) at 1920x1080,
// the bunny (Gouraud, Phong) at 800x800, and the same bunny textured, bump-mapped and
// shadowed (bunny-shaded.toml), so its cost reads beside the plain one.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/simd_path.h"
#include "raster/rasterizer.h"
#include "scene/scene_loader.h"

using namespace senca;

namespace {

struct Case {
    std::string scene;
    std::string method;
};

ShadingMethod parse_method(const std::string& m) {
    if (m == "flat") return ShadingMethod::Flat;
    if (m == "gouraud") return ShadingMethod::Gouraud;
    if (m == "phong") return ShadingMethod::Phong;
    throw InputError("unknown shading method '" + m + "'");
}

// Runs one case in this process and writes "triangles width height median min" to fd.
void run_case(const Case& c, int frames, int threads, int fd) {
    Scene scene = load_scene(c.scene);
    scene.shading.method = parse_method(c.method);
    Rasterizer rasterizer(scene);
    RenderOptions options;
    options.threads = threads;
    RenderOutput frame;
    rasterizer.render(options, frame);  // warm-up: first-touch page faults, thread pool start
    std::vector<double> ms, shadow, vertex, setup, tiles;
    for (int i = 0; i < frames; ++i) {
        auto start = std::chrono::steady_clock::now();
        rasterizer.render(options, frame);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        shadow.push_back(frame.stats.shadow_ms);
        vertex.push_back(frame.stats.vertex_ms);
        setup.push_back(frame.stats.setup_ms);
        tiles.push_back(frame.stats.tiles_ms);
    }
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    };
    char line[256];
    int n = std::snprintf(line, sizeof line, "%zu %d %d %.2f %.2f %.2f %.2f %.2f %.2f\n", scene.mesh.triangle_count(),
                          scene.output.width, scene.output.height, median(ms), *std::min_element(ms.begin(), ms.end()),
                          median(shadow), median(vertex), median(setup), median(tiles));
    if (write(fd, line, size_t(n)) != n) _exit(3);
}

}  // namespace

int main(int argc, char** argv) {
    int frames = 9, threads = 2;
    std::vector<Case> cases;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) {
            frames = std::max(1, std::atoi(argv[++i]));
        } else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
            threads = std::atoi(argv[++i]);
        } else {
            std::string arg = argv[i];
            size_t colon = arg.rfind(':');
            if (colon == std::string::npos) {
                std::fprintf(stderr, "raster_bench: expected SCENE.toml:METHOD, got '%s'\n", argv[i]);
                return 2;
            }
            cases.push_back({arg.substr(0, colon), arg.substr(colon + 1)});
        }
    }
    if (cases.empty()) {
        std::string sphere = std::string(SENCA_SOURCE_DIR) + "/bench/scenes/sphere-1m.toml";
        std::string bunny = std::string(SENCA_BINARY_DIR) + "/bench/bunny.toml";
        // The same bunny, camera and lights, textured, bump-mapped and shadowed (issue: shaders).
        std::string shaded = std::string(SENCA_BINARY_DIR) + "/bench/bunny-shaded.toml";
        cases = {{sphere, "gouraud"}, {sphere, "phong"},  {bunny, "gouraud"},
                 {bunny, "phong"},    {shaded, "gouraud"}, {shaded, "phong"}};
    }

    std::printf("senca rasterizer, %d threads, median of %d frames after one warm-up frame\n", threads, frames);
    std::printf("SIMD path: %s\n", describe_simd_path().c_str());
    std::printf("(shadows, vertex, setup, tiles: median ms of each stage)\n");
    std::printf("%-18s %-8s %9s %10s %9s %8s %8s %8s %8s %8s %11s\n", "scene", "method", "triangles", "size",
                "median_ms", "min_ms", "shadows", "vertex", "setup", "tiles", "peak_rss_mb");
    int status_all = 0;
    for (const Case& c : cases) {
        int pipe_fd[2];
        if (pipe(pipe_fd) != 0) return 1;
        pid_t pid = fork();
        if (pid == 0) {
            close(pipe_fd[0]);
            try {
                run_case(c, frames, threads, pipe_fd[1]);
            } catch (const std::exception& e) {
                std::fprintf(stderr, "raster_bench: %s\n", e.what());
                _exit(2);
            }
            _exit(0);
        }
        close(pipe_fd[1]);
        char buffer[256] = {};
        ssize_t got = read(pipe_fd[0], buffer, sizeof buffer - 1);
        close(pipe_fd[0]);
        int status = 0;
        rusage usage{};
        wait4(pid, &status, 0, &usage);
        std::string name = c.scene.substr(c.scene.find_last_of('/') + 1);
        if (got <= 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            std::printf("%-22s %-8s failed\n", name.c_str(), c.method.c_str());
            status_all = 1;
            continue;
        }
        size_t triangles = 0;
        int w = 0, h = 0;
        double median = 0, min = 0, shadow = 0, vertex = 0, setup = 0, tiles = 0;
        std::sscanf(buffer, "%zu %d %d %lf %lf %lf %lf %lf %lf", &triangles, &w, &h, &median, &min, &shadow, &vertex, &setup,
                    &tiles);
        std::string size = std::to_string(w) + "x" + std::to_string(h);
        std::printf("%-18s %-8s %9zu %10s %9.2f %8.2f %8.2f %8.2f %8.2f %8.2f %11.1f\n", name.c_str(), c.method.c_str(),
                    triangles, size.c_str(), median, min, shadow, vertex, setup, tiles, usage.ru_maxrss / 1024.0);
        std::fflush(stdout);
    }
    return status_all;
}
