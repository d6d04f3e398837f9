// Which SIMD code the rasterizer runs. A portable build (the default) compiles the hot files
// (the rasterizer's stages, the lighting model, the surface and texture lookups) once per
// instruction set and picks one at start-up, as Embree does: the widest this processor runs,
// or the one the environment variable SENCA_SIMD names (to measure a narrower path on a wider
// machine). A build with SENCA_NATIVE=ON has one path, compiled for the machine that built it.
//
// The paths compute the same bits: the hot files are built without fused multiply-adds
// (-ffp-contract=off), so every lane does the same operations at any width.
#pragma once

#include <string>
#include <vector>

namespace senca {

enum class SimdPath {
    Sse2,    // baseline x86-64: four-lane registers (each FloatLanes is two of them)
    Sse4,    // x86-64-v2: SSE4.2, POPCNT
    Avx2,    // x86-64-v3: AVX2, FMA, BMI2, F16C (eight lanes)
    Avx512,  // x86-64-v4: AVX-512 F, BW, CD, DQ, VL (sixteen lanes)
    Native,  // SENCA_NATIVE=ON: one path, -march=native
};

// "sse2", "sse4", "avx2", "avx512", "native".
const char* simd_path_name(SimdPath path);

// The paths this build holds, narrowest first.
std::vector<SimdPath> built_simd_paths();
// Whether this processor (and its operating system) runs the path's instructions.
bool processor_runs(SimdPath path);

// The path chosen for this process, once: SENCA_SIMD if set, else the widest built path the
// processor runs. Throws RenderError when SENCA_SIMD names no path of this build, or one the
// processor cannot run.
SimdPath simd_path();

// One line for `senca info`: the path, why it was chosen, and the others.
std::string describe_simd_path();

}  // namespace senca
