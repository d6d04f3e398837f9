#include "core/simd_path.h"

#include <cstdlib>
#include <mutex>
#include <string_view>

#include "core/error.h"

namespace senca {

namespace {

// What the build holds (CMakeLists.txt defines these where it compiles each path).
constexpr bool kBuilt[] = {
#if defined(SENCA_SIMD_NATIVE)
    false, false, false, false, true,
#else
    true,
#if defined(SENCA_SIMD_HAS_SSE4)
    true,
#else
    false,
#endif
#if defined(SENCA_SIMD_HAS_AVX2)
    true,
#else
    false,
#endif
#if defined(SENCA_SIMD_HAS_AVX512)
    true,
#else
    false,
#endif
    false,
#endif
};
constexpr SimdPath kAll[] = {SimdPath::Sse2, SimdPath::Sse4, SimdPath::Avx2, SimdPath::Avx512, SimdPath::Native};

struct Choice {
    SimdPath path = SimdPath::Sse2;
    std::string why;    // how it was chosen
    std::string error;  // SENCA_SIMD named a path that cannot run here
};

std::string names_of(const std::vector<SimdPath>& paths) {
    std::string s;
    for (SimdPath p : paths) s += (s.empty() ? "" : ", ") + std::string(simd_path_name(p));
    return s;
}

std::vector<SimdPath> runnable_paths() {
    std::vector<SimdPath> runnable;
    for (SimdPath p : built_simd_paths())
        if (processor_runs(p)) runnable.push_back(p);
    return runnable;
}

Choice choose() {
    Choice c;
    const std::vector<SimdPath> runnable = runnable_paths();
    if (runnable.empty()) {  // only a native build can get here, run on another processor
        c.error = "this build (SENCA_NATIVE=ON) was compiled for another processor's instructions";
        return c;
    }
    c.path = runnable.back();
    c.why = "the widest of this build's paths that this processor runs";
    const char* forced = std::getenv("SENCA_SIMD");
    if (!forced || !*forced) return c;
    const std::string_view name = forced;
    for (SimdPath p : kAll) {
        if (name != simd_path_name(p)) continue;
        if (!kBuilt[int(p)]) break;
        if (!processor_runs(p)) {
            c.error = "SENCA_SIMD=" + std::string(name) + ": this processor cannot run it (it runs " + names_of(runnable) + ")";
            return c;
        }
        c.path = p;
        c.why = "forced by SENCA_SIMD";
        return c;
    }
    c.error = "SENCA_SIMD=" + std::string(name) + ": not a path of this build (it has " + names_of(built_simd_paths()) + ")";
    return c;
}

const Choice& choice() {
    static const Choice chosen = choose();
    return chosen;
}

}  // namespace

const char* simd_path_name(SimdPath path) {
    switch (path) {
        case SimdPath::Sse2: return "sse2";
        case SimdPath::Sse4: return "sse4";
        case SimdPath::Avx2: return "avx2";
        case SimdPath::Avx512: return "avx512";
        case SimdPath::Native: return "native";
    }
    return "?";
}

std::vector<SimdPath> built_simd_paths() {
    std::vector<SimdPath> paths;
    for (SimdPath p : kAll)
        if (kBuilt[int(p)]) paths.push_back(p);
    return paths;
}

namespace {

// The x86-64 micro-architecture levels of the psABI (x86-64-v2, -v3, -v4), which the paths are
// compiled for; the runtime also checks that the operating system saves the wider registers.
// GCC names the levels; clang 14 (the fuzz build) only their main features.
bool runs_level(int level) {
    __builtin_cpu_init();
#if defined(__clang__)
    const bool v2 = __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("ssse3") && __builtin_cpu_supports("popcnt");
    const bool v3 = v2 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
    const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                    __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512cd");
#else
    const bool v2 = __builtin_cpu_supports("x86-64-v2"), v3 = __builtin_cpu_supports("x86-64-v3"),
               v4 = __builtin_cpu_supports("x86-64-v4");
#endif
    return level <= 1 || (level == 2 && v2) || (level == 3 && v3) || (level == 4 && v4);
}

}  // namespace

bool processor_runs(SimdPath path) {
    switch (path) {
        case SimdPath::Sse2: return true;
        case SimdPath::Sse4: return runs_level(2);
        case SimdPath::Avx2: return runs_level(3);
        case SimdPath::Avx512: return runs_level(4);
        case SimdPath::Native:
#if defined(SENCA_SIMD_NATIVE)
            // The widest level the build's own flags assume.
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512DQ__) && defined(__AVX512VL__)
            return runs_level(4);
#elif defined(__AVX2__) && defined(__FMA__)
            return runs_level(3);
#elif defined(__SSE4_2__)
            return runs_level(2);
#else
            return true;
#endif
#else
            return false;
#endif
    }
    return false;
}

SimdPath simd_path() {
    const Choice& c = choice();
    if (!c.error.empty()) throw RenderError(c.error);
    return c.path;
}

std::string describe_simd_path() {
    const Choice& c = choice();
    if (!c.error.empty()) return "none (" + c.error + ")";
    std::string s = std::string(simd_path_name(c.path)) + " (" + c.why;
    const std::vector<SimdPath> runnable = runnable_paths();
    if (runnable.size() > 1) s += "; this processor runs " + names_of(runnable) + ", SENCA_SIMD chooses one";
    const std::vector<SimdPath> built = built_simd_paths();
    if (built.size() > runnable.size()) s += "; built: " + names_of(built);
    return s + ")";
}

}  // namespace senca
