// The rasterizer's SIMD paths (core/simd_path.h): which the build holds and the processor runs,
// SENCA_SIMD forcing one (or refusing one it cannot run), and every path drawing the same bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/simd_path.h"
#include "test_support.h"

namespace senca {
namespace {

std::vector<std::string> runnable_path_names() {
    std::vector<std::string> names;
    for (SimdPath p : built_simd_paths())
        if (processor_runs(p)) names.push_back(simd_path_name(p));
    return names;
}

TEST(SimdPath, TheBuildHoldsItsPathsAndTheProcessorRunsTheChosenOne) {
    const std::vector<SimdPath> built = built_simd_paths();
    ASSERT_FALSE(built.empty());
#if defined(SENCA_TEST_SIMD_DISPATCH)
    // The portable build: the baseline and the three wider x86-64 levels.
    EXPECT_EQ(built, (std::vector<SimdPath>{SimdPath::Sse2, SimdPath::Sse4, SimdPath::Avx2, SimdPath::Avx512}));
#endif
    EXPECT_TRUE(processor_runs(SimdPath::Sse2));  // every x86-64 processor
    // The levels nest: a processor that runs one runs every narrower one.
    for (SimdPath wider : {SimdPath::Sse4, SimdPath::Avx2, SimdPath::Avx512}) {
        if (processor_runs(wider)) EXPECT_TRUE(processor_runs(SimdPath(int(wider) - 1))) << simd_path_name(wider);
    }
    const char* forced = std::getenv("SENCA_SIMD");
    if (!forced || !*forced) {
        // Chosen: the widest the processor runs.
        const std::vector<std::string> runnable = runnable_path_names();
        ASSERT_FALSE(runnable.empty());
        EXPECT_EQ(simd_path_name(simd_path()), runnable.back());
        EXPECT_EQ(describe_simd_path().rfind(runnable.back() + " (", 0), 0u) << describe_simd_path();
    }
}

// senca info names the path; with SENCA_SIMD set, each path's own copy draws the frame (the
// path a frame's stats name is the one compiled into the copy that ran).
TEST(SimdPath, InfoNamesThePathAndSimdForcesOne) {
    const test::CommandResult plain = test::run_senca("info");
    ASSERT_EQ(plain.exit_code, 0) << plain.output;
    EXPECT_NE(plain.output.find("simd:       "), std::string::npos) << plain.output;
    const std::string out = test::scratch_dir() + "/forced.png";
    for (const std::string& name : runnable_path_names()) {
        const test::CommandResult r = test::run_command("SENCA_SIMD=" + name + " '" SENCA_EXECUTABLE "' info");
        ASSERT_EQ(r.exit_code, 0) << r.output;
        EXPECT_NE(r.output.find("simd:       " + name + " (forced by SENCA_SIMD"), std::string::npos) << r.output;
        const test::CommandResult drawn =
            test::run_command("SENCA_SIMD=" + name + " '" SENCA_EXECUTABLE "' render '" + test::source_dir() +
                              "/scenes/demo.toml' -o '" + out + "' --size 64x48 --quiet --repeat 2");
        ASSERT_EQ(drawn.exit_code, 0) << drawn.output;
        EXPECT_NE(drawn.output.find("simd_path=" + name + "\n"), std::string::npos) << drawn.output;
    }
}

// A path the build lacks or the processor cannot run: one line, exit status 1 (a render error),
// and no image.
TEST(SimdPath, APathThatCannotRunIsRefused) {
    const std::string out = test::scratch_dir() + "/refused.png";
    const std::string render = " '" SENCA_EXECUTABLE "' render '" + test::source_dir() + "/scenes/demo.toml' -o '" + out +
                               "' --size 32x24 --quiet";
    const test::CommandResult unknown = test::run_command("SENCA_SIMD=sse9" + render);
    EXPECT_NE(unknown.exit_code, 0);
    EXPECT_EQ(unknown.output.rfind("senca: SENCA_SIMD=sse9: not a path of this build (it has ", 0), 0u) << unknown.output;
    EXPECT_EQ(std::count(unknown.output.begin(), unknown.output.end(), '\n'), 1) << unknown.output;
    EXPECT_FALSE(test::file_exists(out));
    for (SimdPath p : built_simd_paths()) {
        if (processor_runs(p)) continue;
        const test::CommandResult r = test::run_command(std::string("SENCA_SIMD=") + simd_path_name(p) + render);
        EXPECT_NE(r.exit_code, 0);
        EXPECT_EQ(r.output.rfind(std::string("senca: SENCA_SIMD=") + simd_path_name(p) + ": this processor cannot run it (it runs ", 0), 0u)
            << r.output;
        EXPECT_FALSE(test::file_exists(out));
    }
}

// The paths compute the same operations at any lane width, without fused multiply-adds: every
// path the processor runs draws each scene in flat, Gouraud and Phong shading (senca compare,
// side by side) to the same bytes, at 4 samples per pixel. The scenes cover textures and bump
// maps, shadow maps, fog, environment reflections, cube maps, cut-outs and displacement.
TEST(SimdPath, EveryPathDrawsTheSameBytes) {
    const std::vector<std::string> paths = runnable_path_names();
    if (paths.size() < 2) GTEST_SKIP() << "this build or processor has one SIMD path";
    const std::string dir = test::scratch_dir();
    for (const std::string scene : {"demo", "textures", "shadows", "fog", "environment-reflection", "cube-map",
                                    "alpha-mask", "displacement", "spotlight-penumbra"}) {
        std::string first;
        for (const std::string& path : paths) {
            const std::string out = dir + "/" + scene + "-" + path + ".png";
            const test::CommandResult r =
                test::run_command("SENCA_SIMD=" + path + " '" SENCA_EXECUTABLE "' compare '" + test::source_dir() + "/scenes/" +
                                  scene + ".toml' -o '" + out + "' --size 192x144 --samples 4 --quiet");
            ASSERT_EQ(r.exit_code, 0) << scene << " on " << path << ": " << r.output;
            const std::string bytes = test::read_bytes(out);
            ASSERT_GT(bytes.size(), 1000u);
            if (first.empty()) first = bytes;
            else EXPECT_TRUE(bytes == first) << scene << ": " << path << " differs from " << paths.front();
        }
    }
}

}  // namespace
}  // namespace senca
