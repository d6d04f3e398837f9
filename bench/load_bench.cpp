// The OBJ loading benchmark: how fast senca reads large meshes, and how much memory a raster
// render of them takes.
//
//   load_bench [--runs N] [--sizes 1,4,16] [--dir DIR] [--full]
//
// For each size (millions of triangles) it writes, once, a UV sphere OBJ of that many triangles
// the way exporters write meshes: v, vt and vn lines (six decimals) and triangles
// f v/vt/vn, the texture coordinates on their own (S+1) x (R+1) grid, so the mesh splits its
// vertices along the seam (DIR/sphere-Nm.obj, by default under the build folder). Then each run
// is a fresh child process that loads the file as `senca render FILE` does (load_scene, then the
// raster renderer: what `senca render` reports as load_ms) and renders one frame of it; the table
// gives the file's size, the median load time of the runs, the rate, and the child's peak
// resident memory (getrusage's ru_maxrss) per triangle. --full also times load_obj_in_full, the
// full OBJ path (senca's line checks and tinyobjloader, the only path before the fast reader),
// in a child of its own: its load time and peak memory, without the renderer.
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "scene/obj_loader.h"
#include "scene/scene_loader.h"

using namespace senca;

namespace {

namespace fs = std::filesystem;

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Buffered text output with fixed-point numbers (std::to_chars: fast, locale-free).
class ObjWriter {
public:
    explicit ObjWriter(std::FILE* file) : file_(file) { buffer_.reserve(kFlushBytes + 256); }
    ~ObjWriter() { flush(); }
    void text(const char* s) { buffer_ += s; }
    void number(double value) {
        char digits[32];
        auto [end, ec] = std::to_chars(digits, digits + sizeof digits, value, std::chars_format::fixed, 6);
        buffer_ += ' ';
        buffer_.append(digits, end);
    }
    void index(long long value) {
        char digits[24];
        auto [end, ec] = std::to_chars(digits, digits + sizeof digits, value);
        buffer_.append(digits, end);
    }
    void corner(long long v, long long vt) {  // v/vt/vn, the normal numbered as its position
        buffer_ += ' ';
        index(v);
        buffer_ += '/';
        index(vt);
        buffer_ += '/';
        index(v);
    }
    void end_line() {
        buffer_ += '\n';
        if (buffer_.size() >= kFlushBytes) flush();
    }
    void flush() {
        if (!buffer_.empty()) std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
        buffer_.clear();
    }

private:
    static constexpr size_t kFlushBytes = size_t(1) << 20;
    std::FILE* file_;
    std::string buffer_;
};

// A unit UV sphere of `segments` around and `rings` from pole to pole: 2 segments (rings - 1)
// triangles, counter-clockwise seen from outside, y up.
void write_uv_sphere(const std::string& path, int segments, int rings) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) throw std::runtime_error("cannot write " + path);
    {
        ObjWriter out(file);
        out.text("# UV sphere, ");
        out.index(2LL * segments * (rings - 1));
        out.text(" triangles (senca load_bench)");
        out.end_line();
        const double pi = 3.14159265358979323846;
        auto point = [&](const char* keyword, double theta, double phi) {
            const double x = std::sin(theta) * std::cos(phi), y = std::cos(theta), z = std::sin(theta) * std::sin(phi);
            out.text(keyword);
            out.number(x), out.number(y), out.number(z);
            out.end_line();
        };
        // Positions: the north pole, rings 1 .. rings-1 of `segments` each, the south pole; a normal per position.
        for (const char* keyword : {"v", "vn"}) {
            point(keyword, 0, 0);
            for (int r = 1; r < rings; ++r)
                for (int s = 0; s < segments; ++s) point(keyword, pi * r / rings, 2 * pi * s / segments);
            point(keyword, pi, 0);
        }
        for (int r = 0; r <= rings; ++r)
            for (int s = 0; s <= segments; ++s) {
                out.text("vt");
                out.number(double(s) / segments), out.number(1.0 - double(r) / rings);
                out.end_line();
            }
        auto v = [&](int r, int s) -> long long {  // 1-based
            if (r == 0) return 1;
            if (r == rings) return 2 + (long long)(rings - 1) * segments;
            return 2 + (long long)(r - 1) * segments + s % segments;
        };
        auto vt = [&](int r, int s) -> long long { return 1 + (long long)r * (segments + 1) + s; };
        auto triangle = [&](int r0, int s0, int r1, int s1, int r2, int s2) {
            out.text("f");
            out.corner(v(r0, s0), vt(r0, s0)), out.corner(v(r1, s1), vt(r1, s1)), out.corner(v(r2, s2), vt(r2, s2));
            out.end_line();
        };
        for (int r = 0; r < rings; ++r)
            for (int s = 0; s < segments; ++s) {
                if (r > 0) triangle(r, s, r, s + 1, r + 1, s + 1);
                if (r + 1 < rings) triangle(r, s, r + 1, s + 1, r + 1, s);
            }
    }
    if (std::fclose(file) != 0) throw std::runtime_error("cannot write " + path);
}

// Runs f in a child process, which writes its result line to the pipe; the line, or "" on failure.
std::string in_child(const std::function<std::string()>& f) {
    int pipe_fd[2];
    if (pipe(pipe_fd) != 0) return "";
    std::fflush(stdout);
    const pid_t pid = fork();
    if (pid == 0) {
        close(pipe_fd[0]);
        try {
            const std::string line = f();
            if (write(pipe_fd[1], line.data(), line.size()) != ssize_t(line.size())) _exit(3);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "load_bench: %s\n", e.what());
            _exit(2);
        }
        _exit(0);
    }
    close(pipe_fd[1]);
    std::string line;
    char buffer[256];
    for (ssize_t got; (got = read(pipe_fd[0], buffer, sizeof buffer)) > 0;) line.append(buffer, size_t(got));
    close(pipe_fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? line : "";
}

long peak_rss_kib() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
    int runs = 3;
    bool full = false;
    std::vector<int> sizes = {1, 4, 16};
    std::string dir = std::string(SENCA_BINARY_DIR) + "/bench/load";
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
            runs = std::max(1, std::atoi(argv[++i]));
        } else if (!std::strcmp(argv[i], "--dir") && i + 1 < argc) {
            dir = argv[++i];
        } else if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) {
            sizes.clear();
            for (const char* p = argv[++i]; *p;) {
                sizes.push_back(std::atoi(p));
                while (*p && *p != ',') ++p;
                if (*p == ',') ++p;
            }
        } else if (!std::strcmp(argv[i], "--full")) {
            full = true;
        } else {
            std::fprintf(stderr, "usage: load_bench [--runs N] [--sizes 1,4,16] [--dir DIR] [--full]\n");
            return 2;
        }
    }
    fs::create_directories(dir);

    std::printf("senca OBJ loading: load_scene + raster renderer (senca render's load_ms), median of %d runs,\n", runs);
    std::printf("each a fresh process that then renders one frame (peak: its ru_maxrss)\n");
    std::printf("%-10s %10s %9s %9s %8s %9s %9s", "file", "triangles", "file_mb", "load_ms", "mb_per_s", "peak_mb",
                "peak_b/tri");
    if (full) std::printf(" %12s %9s %13s", "full_load_ms", "full_mb/s", "full_peak_b/tri");
    std::printf("\n");
    int status_all = 0;
    for (int millions : sizes) {
        // 2 segments (rings - 1) triangles: segments = 1000 sqrt(m), rings = segments / 2 + 1.
        const int segments = int(std::lround(1000 * std::sqrt(double(millions))));
        const int rings = segments / 2 + 1;
        const std::string name = "sphere-" + std::to_string(millions) + "m.obj";
        const std::string path = dir + "/" + name;
        if (!fs::exists(path)) {
            std::fprintf(stderr, "load_bench: writing %s\n", path.c_str());
            write_uv_sphere(path + ".part", segments, rings);
            fs::rename(path + ".part", path);
        }
        const double file_mb = double(fs::file_size(path)) / 1e6;

        std::vector<double> load_ms, peak_kib;
        size_t triangles = 0;
        for (int run = 0; run < runs; ++run) {
            const std::string line = in_child([&] {
                const auto start = std::chrono::steady_clock::now();
                Scene scene = load_scene(path);
                std::unique_ptr<Renderer> renderer = make_renderer("raster", scene);
                const double ms = ms_since(start);
                RenderOutput frame;
                renderer->render(RenderOptions{}, frame);
                return std::to_string(ms) + " " + std::to_string(scene.mesh.triangle_count()) + " " +
                       std::to_string(peak_rss_kib());
            });
            double ms = 0, kib = 0;
            if (line.empty() || std::sscanf(line.c_str(), "%lf %zu %lf", &ms, &triangles, &kib) != 3) {
                status_all = 1;
                break;
            }
            load_ms.push_back(ms);
            peak_kib.push_back(kib);
        }
        if (load_ms.empty()) {
            std::printf("%-10s failed\n", name.c_str());
            continue;
        }
        const double ms = median(load_ms), peak = median(peak_kib) * 1024.0;
        std::printf("%-10s %10zu %9.1f %9.1f %8.1f %9.1f %9.1f", name.c_str(), triangles, file_mb, ms, file_mb / (ms / 1000),
                    peak / 1e6, peak / double(triangles));
        if (full) {
            const std::string line = in_child([&] {
                const auto start = std::chrono::steady_clock::now();
                ObjModel model = load_obj_in_full(path);
                return std::to_string(ms_since(start)) + " " + std::to_string(peak_rss_kib());
            });
            double full_ms = 0, kib = 0;
            if (!line.empty() && std::sscanf(line.c_str(), "%lf %lf", &full_ms, &kib) == 2)
                std::printf(" %12.1f %9.1f %13.1f", full_ms, file_mb / (full_ms / 1000), kib * 1024.0 / double(triangles));
            else
                std::printf(" %12s", "failed");
        }
        std::printf("\n");
        std::fflush(stdout);
    }
    return status_all;
}
