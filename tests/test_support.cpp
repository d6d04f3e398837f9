#include "test_support.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "core/error.h"
#include "core/tone_map.h"
#include "gl/gl_context.h"

namespace fs = std::filesystem;

namespace senca::test {

namespace {
// Folders handed out by scratch_dir(), removed when the test program exits.
std::vector<fs::path>& scratch_dirs() {
    static std::vector<fs::path> dirs;
    return dirs;
}
}  // namespace

std::string scratch_dir() {
    static int counter = 0;
    fs::path dir = fs::temp_directory_path() /
                   ("senca-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(dir);
    fs::create_directories(dir);
    if (scratch_dirs().empty())
        std::atexit([] {
            std::error_code ec;
            for (auto& d : scratch_dirs()) fs::remove_all(d, ec);
        });
    scratch_dirs().push_back(dir);
    return dir.string();
}

std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
    fs::path p = fs::path(dir) / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
}

bool file_exists(const std::string& path) { return fs::exists(path); }

CommandResult run_command(const std::string& command) {
    CommandResult result;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return result;
    std::array<char, 4096> buffer;
    size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
    int status = pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

CommandResult run_senca(const std::string& args) { return run_command(std::string("'") + SENCA_EXECUTABLE + "' " + args); }

CommandResult run_senca_on_gl(const std::string& args) {
    const char* asan = std::getenv("ASAN_OPTIONS");
    const std::string options = std::string(asan ? asan : "") + (asan && *asan ? ":" : "") + "detect_leaks=0";
    return run_command("ASAN_OPTIONS='" + options + "' '" + std::string(SENCA_EXECUTABLE) + "' " + args);
}

std::string refusal_by_both_backends(const std::string& input, const std::string& line) {
    const std::string out = scratch_dir() + "/refused.png";
    std::string problems;
    for (const std::string backend : {"raster", "trace --spp 2"}) {
        const CommandResult r = run_senca("render '" + input + "' -o '" + out + "' --size 32x24 --quiet --backend " + backend);
        const std::string expected = "senca: " + line + "\n";
        if (r.exit_code != 2) problems += backend + ": exit status " + std::to_string(r.exit_code) + "; ";
        if (r.output != expected) problems += backend + ": printed \"" + r.output + "\", expected \"" + expected + "\"; ";
        if (file_exists(out)) problems += backend + ": wrote " + out + "; ";
    }
    return problems;  // empty when both refused it as they should
}

std::vector<std::string> files_in(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string source_dir() { return SENCA_SOURCE_DIR; }
std::string bunny_obj() { return std::string(SENCA_BINARY_DIR) + "/assets/bunny.obj"; }

Camera looking_down(float height) {
    Camera c;
    c.projection = Projection::Orthographic;
    c.position = {0, 5, 0};
    c.look_at = {0, 0, 0};
    c.up = {0, 0, -1};
    c.ortho_height = height;
    c.near = 0.1f;
    c.far = 100;
    return c;
}

std::shared_ptr<gl::GlContext> shared_gl_context(std::string& why) {
    static std::shared_ptr<gl::GlContext> context;
    static std::string failure;
    static bool tried = false;
    if (!tried) {
        tried = true;
        try {
            context = gl::GlContext::create_headless();
        } catch (const RenderError& e) {
            failure = e.what();
        }
    }
    why = failure;
    if (context) context->make_current();
    return context;
}

namespace {
std::vector<uint8_t> encoded(const Image& image, const Scene& scene) {
    const Image shown = apply_tone_mapping(image, scene.output.tone_mapping);
    std::vector<uint8_t> bytes;
    bytes.reserve(shown.pixels.size() * 3);
    for (const Color& c : shown.pixels)
        for (int k = 0; k < 3; ++k) bytes.push_back(encode_8bit(c[k], scene.output.encoding));
    return bytes;
}
}  // namespace

Agreement compare_images(const Image& cpu, const Image& gpu, const Scene& scene, const Image* unshadowed) {
    const std::vector<uint8_t> a = encoded(cpu, scene), b = encoded(gpu, scene);
    std::vector<uint8_t> shadowed;
    if (unshadowed) {
        const std::vector<uint8_t> u = encoded(*unshadowed, scene);
        shadowed.resize(a.size() / 3);
        for (size_t p = 0; p < shadowed.size(); ++p)
            for (int k = 0; k < 3; ++k) shadowed[p] |= std::abs(int(u[3 * p + size_t(k)]) - int(a[3 * p + size_t(k)])) > 2;
    }
    const int w = cpu.width, h = cpu.height;
    auto covered = [&](const std::vector<uint8_t>& img, int x, int y) {
        const uint8_t* p = &img[3 * (size_t(y) * size_t(w) + size_t(x))];
        return !(p[0] == 0 && p[1] == 255 && p[2] == 0);
    };
    // A step of at least 32/255 between neighbours of the raster image: a discontinuity of the
    // lighting itself (a spot cone's rim, where one ulp of the cosine decides).
    auto step_at = [&](int x, int y) {
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int nx = x + dx, ny = y + dy;
                if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                for (int k = 0; k < 3; ++k)
                    if (std::abs(int(a[3 * (size_t(y) * size_t(w) + size_t(x)) + size_t(k)]) -
                                 int(a[3 * (size_t(ny) * size_t(w) + size_t(nx)) + size_t(k)])) >= 32)
                        return true;
            }
        return false;
    };
    auto near_shadow_edge = [&](int x, int y) {
        if (shadowed.empty()) return false;
        const uint8_t here = shadowed[size_t(y) * size_t(w) + size_t(x)];
        for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx) {
                const int nx = x + dx, ny = y + dy;
                if (nx >= 0 && ny >= 0 && nx < w && ny < h && shadowed[size_t(ny) * size_t(w) + size_t(nx)] != here) return true;
            }
        return false;
    };
    auto near_edge = [&](int x, int y) {
        if (step_at(x, y) || near_shadow_edge(x, y)) return true;
        for (const auto* img : {&a, &b}) {
            const bool here = covered(*img, x, y);
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if (nx >= 0 && ny >= 0 && nx < w && ny < h && covered(*img, nx, ny) != here) return true;
                }
        }
        return false;
    };
    Agreement r;
    int within = 0, drawn = 0, drawn_cpu = 0, drawn_gpu = 0;
    double squared = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int worst = 0;
            for (int k = 0; k < 3; ++k) {
                const size_t i = 3 * (size_t(y) * size_t(w) + size_t(x)) + size_t(k);
                const int d = std::abs(int(a[i]) - int(b[i]));
                worst = std::max(worst, d);
                squared += double(d) * d;
            }
            r.max_difference = std::max(r.max_difference, worst);
            within += worst <= 2;
            drawn += covered(a, x, y) || covered(b, x, y);
            drawn_cpu += covered(a, x, y);
            drawn_gpu += covered(b, x, y);
            if (worst > 2 && !near_edge(x, y)) {
                if (r.examples.size() < 6) {
                    const size_t i = 3 * (size_t(y) * size_t(w) + size_t(x));
                    char text[96];
                    std::snprintf(text, sizeof text, "(%d, %d) raster %d %d %d, gl %d %d %d", x, y, a[i], a[i + 1],
                                  a[i + 2], b[i], b[i + 1], b[i + 2]);
                    r.examples.push_back(text);
                }
                ++r.beyond_edges;
            }
        }
    const double pixels = double(w) * double(h);
    r.within = double(within) / pixels;
    r.covered = double(drawn) / pixels;
    r.covered_cpu = double(drawn_cpu) / pixels;
    r.covered_gpu = double(drawn_gpu) / pixels;
    const double mse = squared / (3.0 * pixels);
    r.psnr = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : 99.0;
    return r;
}

}  // namespace senca::test
