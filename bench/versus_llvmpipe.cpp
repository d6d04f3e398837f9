// senca against Mesa's llvmpipe, side by side: median ms per frame of each, their ratio
// against senca's target, and how close the two images are.
//
//   versus_llvmpipe [--frames N] [--rounds N] [--threads N] [--senca PATH] [CASE ...]
//
// Cases: sphere-1m/gouraud, sphere-1m/phong, bunny/gouraud, bunny/phong, fill-bound/phong;
// a CASE argument keeps the cases whose name contains it (e.g. "bunny", "phong").
//
// Each case runs both renderers as child processes, the way a user would:
//   senca render SCENE -o senca.png --shading M --repeat N --threads T --quiet
//   LP_NUM_THREADS=T senca_gl_reference SCENE -o mesa.png --shading M --repeat N [--glsl]
// (--glsl, senca's equation per pixel, for Phong; the fixed-function pipeline for Gouraud)
// and reads `render_ms_median=` from each one's stderr. The two alternate, --rounds times,
// and the reported figure is the median of the per-round medians: on a shared machine the
// load drifts, and alternating puts both renderers under the same drift. The order within a
// round flips every round (senca first, then llvmpipe first), so neither always runs on the
// heels of the other. The reference renders one warm-up frame before its N; senca's N include
// its first, cold frame, which a median of 7 all but ignores.
//
// Image agreement: both PNGs as 8-bit codes, PSNR over all channels (peak 255) and the share
// of pixels whose every channel is within 2/255. The images are the last round's.
//
// Exit status: 0 when every child ran (a missed target is a result, not a failure), 1 when
// a child failed, 2 for bad arguments.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/simd_path.h"
#include "core/image_file.h"
#include "scene/scene_loader.h"

extern char** environ;

using namespace senca;
namespace fs = std::filesystem;

namespace {

struct Case {
    std::string name;    // "scene/method"
    std::string scene;   // path of the TOML file
    std::string method;  // gouraud | phong
    double target;       // senca / llvmpipe at most this
};

struct ChildFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Runs argv with stdout and stderr captured; env_add ("NAME=value") is set for this child
// only. Builds the environment before fork, so the child does nothing but dup2 and exec.
std::string run_child(const std::vector<std::string>& argv, const std::string& env_add = "") {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::vector<char*> env;
    std::string env_name = env_add.substr(0, env_add.find('=') + 1);
    for (char** e = environ; *e; ++e)
        if (env_name.empty() || std::strncmp(*e, env_name.c_str(), env_name.size()) != 0) env.push_back(*e);
    if (!env_add.empty()) env.push_back(const_cast<char*>(env_add.c_str()));
    env.push_back(nullptr);

    int fd[2];
    if (pipe(fd) != 0) throw ChildFailure("pipe failed");
    pid_t pid = fork();
    if (pid < 0) throw ChildFailure("fork failed");
    if (pid == 0) {
        close(fd[0]);
        dup2(fd[1], STDOUT_FILENO);
        dup2(fd[1], STDERR_FILENO);
        close(fd[1]);
        execve(args[0], args.data(), env.data());
        const char message[] = "versus_llvmpipe: exec failed\n";
        (void)!write(STDERR_FILENO, message, sizeof message - 1);
        _exit(127);
    }
    close(fd[1]);
    std::string output;
    char buffer[4096];
    ssize_t n;
    while ((n = read(fd[0], buffer, sizeof buffer)) > 0 || (n < 0 && errno == EINTR))
        if (n > 0) output.append(buffer, size_t(n));
    close(fd[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    std::string command;
    for (const std::string& a : argv) command += (command.empty() ? "" : " ") + a;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                            : "signal " + std::to_string(WTERMSIG(status));
        throw ChildFailure(command + " failed (" + how + "):\n" + output);
    }
    return output;
}

double parse_median(const std::string& output, const std::string& who) {
    const std::string key = "render_ms_median=";
    size_t at = output.find(key);
    if (at == std::string::npos) throw ChildFailure(who + " printed no " + key + ":\n" + output);
    return std::strtod(output.c_str() + at + key.size(), nullptr);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Agreement {
    double psnr = 0;     // dB; infinity when identical
    double within2 = 0;  // share of pixels with every channel within 2/255
};

Agreement compare(const std::string& a_path, const std::string& b_path) {
    Image a = read_image(a_path, OutputEncoding::Linear), b = read_image(b_path, OutputEncoding::Linear);
    if (a.width != b.width || a.height != b.height)
        throw ChildFailure("image sizes differ: " + a_path + " and " + b_path);
    auto code = [](float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    double squares = 0;
    size_t close = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        const Color &p = a.pixels[i], &q = b.pixels[i];
        int d[3] = {code(p.x) - code(q.x), code(p.y) - code(q.y), code(p.z) - code(q.z)};
        int worst = 0;
        for (int c : d) {
            squares += double(c) * c;
            worst = std::max(worst, std::abs(c));
        }
        close += worst <= 2;
    }
    Agreement r;
    double mse = squares / (3.0 * double(a.pixels.size()));
    r.psnr = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : INFINITY;
    r.within2 = double(close) / double(a.pixels.size());
    return r;
}

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0) {
            size_t colon = line.find(':');
            return colon == std::string::npos ? line : line.substr(line.find_first_not_of(" \t", colon + 1));
        }
    return "unknown";
}

// The processor's widest x86-64 level, its instruction sets in a few words.
const char* widest_level() {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v4")) return "AVX-512 (x86-64-v4)";
    if (__builtin_cpu_supports("x86-64-v3")) return "AVX2 without AVX-512 (x86-64-v3)";
    if (__builtin_cpu_supports("x86-64-v2")) return "SSE4.2 (x86-64-v2)";
    return "SSE2 (x86-64)";
}

std::string now() {
    std::time_t t = std::time(nullptr);
    char text[64];
    std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&t));
    return text;
}

// The scratch folder, removed however main returns.
struct TempDir {
    fs::path path;
    TempDir() {
        std::string pattern = (fs::temp_directory_path() / "versus-llvmpipe-XXXXXX").string();
        if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
        path = pattern;
    }
    ~TempDir() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
};

int integer_at_least(const char* text, const char* flag, int least) {
    char* end = nullptr;
    long v = std::strtol(text, &end, 10);
    if (!*text || *end || v < least || v > 10000) {
        std::fprintf(stderr, "versus_llvmpipe: %s expects an integer from %d to 10000, got '%s'\n", flag, least, text);
        std::exit(2);
    }
    return int(v);
}

}  // namespace

int main(int argc, char** argv) {
    int frames = 7, rounds = 3, threads = 2;
    std::string senca = SENCA_EXECUTABLE;  // --senca: another build's, to time a change against its baseline
    std::vector<std::string> filters;
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        if ((arg == "--frames" || arg == "--rounds" || arg == "--threads") && i + 1 < argc) {
            // senca prints its median only for --repeat 2 or more.
            int v = integer_at_least(argv[++i], arg.c_str(), arg == "--frames" ? 2 : 1);
            (arg == "--frames" ? frames : arg == "--rounds" ? rounds : threads) = v;
        } else if (arg == "--senca" && i + 1 < argc) {
            senca = argv[++i];
        } else if (arg == "-h" || arg == "--help") {
            std::printf("usage: versus_llvmpipe [--frames N] [--rounds N] [--threads N] [--senca PATH] [CASE ...]\n");
            return 0;
        } else if (arg.rfind("-", 0) == 0) {
            std::fprintf(stderr, "versus_llvmpipe: unknown option '%s' (or it lacks its value)\n", argv[i]);
            return 2;
        } else {
            filters.push_back(arg);
        }
    }

    const std::string source = SENCA_SOURCE_DIR, binary = SENCA_BINARY_DIR;
    const std::string sphere = source + "/bench/scenes/sphere-1m.toml", bunny = binary + "/bench/bunny.toml",
                      fill = source + "/bench/scenes/fill-bound.toml";
    // The targets for senca / llvmpipe, on AVX2 and on AVX-512 processors alike.
    std::vector<Case> all = {{"sphere-1m/gouraud", sphere, "gouraud", 0.15},
                             {"sphere-1m/phong", sphere, "phong", 0.1},
                             {"bunny/gouraud", bunny, "gouraud", 0.35},
                             {"bunny/phong", bunny, "phong", 0.25},
                             {"fill-bound/phong", fill, "phong", 0.1}};
    std::vector<Case> cases;
    for (const Case& c : all)
        if (filters.empty() || std::any_of(filters.begin(), filters.end(), [&](const std::string& f) {
                return c.name.find(f) != std::string::npos;
            }))
            cases.push_back(c);
    if (cases.empty()) {
        std::fprintf(stderr, "versus_llvmpipe: no case matches; the cases are");
        for (const Case& c : all) std::fprintf(stderr, " %s", c.name.c_str());
        std::fprintf(stderr, "\n");
        return 2;
    }

    std::printf("machine: %ld cores, %s, %s\n", sysconf(_SC_NPROCESSORS_ONLN), cpu_model().c_str(), widest_level());
    // senca's children inherit SENCA_SIMD, so this is the path they draw with.
    std::printf("senca's SIMD path: %s\n", describe_simd_path().c_str());
    std::printf("started: %s\n", now().c_str());
    std::printf("senca vs llvmpipe (Mesa, OSMesa), %d threads each; %d rounds of --repeat %d, alternating;\n",
                threads, rounds, frames);
    std::printf("ms = median over rounds of each run's median frame; llvmpipe Phong is --glsl\n");
    std::printf("%-18s %9s %10s %9s %11s %6s %6s %4s %8s %8s\n", "case", "triangles", "size", "senca_ms",
                "llvmpipe_ms", "ratio", "target", "met", "psnr_db", "within2");
    std::fflush(stdout);

    struct Rounds {
        std::string name;
        std::vector<double> senca, mesa;
    };
    std::vector<Rounds> detail;
    try {
        TempDir scratch;
        const std::string senca_png = (scratch.path / "senca.png").string(),
                          mesa_png = (scratch.path / "mesa.png").string();
        const std::string repeat = std::to_string(frames), thread_count = std::to_string(threads);
        for (const Case& c : cases) {
            size_t triangles;
            int width, height;
            {
                Scene scene = load_scene(c.scene);  // for the table only; freed before the timing
                triangles = scene.mesh.triangle_count();
                width = scene.output.width;
                height = scene.output.height;
            }
            std::vector<std::string> senca_args = {senca, "render", c.scene,   "-o",       senca_png,
                                                   "--shading",      c.method, "--repeat", repeat,    "--threads",
                                                   thread_count,     "--quiet"};
            std::vector<std::string> mesa_args = {SENCA_GL_REFERENCE, c.scene, "-o",      mesa_png,
                                                  "--shading",        c.method, "--repeat", repeat};
            if (c.method == "phong") mesa_args.push_back("--glsl");
            Rounds r{c.name, {}, {}};
            for (int round = 0; round < rounds; ++round) {
                auto run_senca = [&] { r.senca.push_back(parse_median(run_child(senca_args), "senca")); };
                auto run_mesa = [&] {
                    r.mesa.push_back(
                        parse_median(run_child(mesa_args, "LP_NUM_THREADS=" + thread_count), "senca_gl_reference"));
                };
                if (round % 2 == 0) {
                    run_senca();
                    run_mesa();
                } else {
                    run_mesa();
                    run_senca();
                }
            }
            double senca_ms = median(r.senca), mesa_ms = median(r.mesa), ratio = senca_ms / mesa_ms;
            Agreement agreement = compare(senca_png, mesa_png);
            std::string size = std::to_string(width) + "x" + std::to_string(height);
            char psnr[32];
            if (std::isinf(agreement.psnr))
                std::snprintf(psnr, sizeof psnr, "inf");
            else
                std::snprintf(psnr, sizeof psnr, "%.1f", agreement.psnr);
            std::printf("%-18s %9zu %10s %9.2f %11.2f %6.3f %6.2f %4s %8s %7.2f%%\n", c.name.c_str(), triangles,
                        size.c_str(), senca_ms, mesa_ms, ratio, c.target, ratio <= c.target ? "yes" : "no", psnr,
                        100.0 * agreement.within2);
            std::fflush(stdout);
            detail.push_back(std::move(r));
        }
    } catch (const ChildFailure& e) {
        std::fflush(stdout);
        std::fprintf(stderr, "versus_llvmpipe: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {  // a scene that does not load, an unreadable image
        std::fflush(stdout);
        std::fprintf(stderr, "versus_llvmpipe: %s\n", e.what());
        return 1;
    }

    // The spread behind each median: how noisy the machine was.
    std::printf("per-round medians (ms), round by round:\n");
    for (const Rounds& r : detail) {
        std::printf("  %-18s senca", r.name.c_str());
        for (double v : r.senca) std::printf(" %.2f", v);
        std::printf("   llvmpipe");
        for (double v : r.mesa) std::printf(" %.2f", v);
        std::printf("\n");
    }
    std::printf("finished: %s\n", now().c_str());
    return 0;
}
