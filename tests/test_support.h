// Helpers shared by the tests: scratch folders, files, and running the senca command.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace senca::gl {
class GlContext;
}

namespace senca::test {

// An orthographic camera 5 units above the origin looking straight down (-y), the image's up
// along -z, showing `height` world units from top to bottom (near 0.1, far 100).
Camera looking_down(float height);

// A fresh empty folder for this test, removed at exit.
std::string scratch_dir();
// Writes text to dir/name and returns the full path.
std::string write_file(const std::string& dir, const std::string& name, const std::string& text);
bool file_exists(const std::string& path);

struct CommandResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};
// Runs a shell command line, capturing stdout and stderr together.
CommandResult run_command(const std::string& command);
// Runs the built `senca` with the given arguments (a shell-quoted string).
CommandResult run_senca(const std::string& args);
// The same for a command that makes an OpenGL context (--backend gl, info --gl), with the leak
// checker's exit check off in that child under the sanitizers: LeakSanitizer's stop-the-world
// crashes now and then ("Tracer caught signal 11") on a process whose driver (llvmpipe) still
// has threads as it exits. The GL code's own leaks are checked in process (gl_backend_test).
CommandResult run_senca_on_gl(const std::string& args);
// `senca render INPUT` by both backends (raster, and trace at 2 samples per pixel), each of which
// must refuse it as bad input: exit status 2, the one line "senca: " + `line` (the file, the line
// number and the message), and no output file left.
std::string refusal_by_both_backends(const std::string& input, const std::string& line);

// The names of the files in a folder, sorted.
std::vector<std::string> files_in(const std::string& dir);
// A file's whole content.
std::string read_bytes(const std::string& path);

std::string source_dir();  // the repository root
std::string bunny_obj();   // the Stanford bunny OBJ converted at build time

// ---- The GL backend ----

// The one OpenGL 4.5 context of a test program, made at the first call (contexts are cheap but
// not free on llvmpipe) and made current; null where none can be made, with why.
std::shared_ptr<gl::GlContext> shared_gl_context(std::string& why);

// How far two images of one scene agree, the CPU rasterizer's and the GL backend's, both as
// 8-bit code values of the scene's output (its tone map and encoding).
//
// The criterion of the GL tests: at least 99 % of the pixels within 2/255 in every channel, and
// every pixel beyond that (beyond_edges counts the others) within one pixel of a silhouette (a
// coverage edge of either image, where a pixel differs from the background pure green (0, 1, 0)
// that the scenes set and do not draw), or of a step of 32/255 or more between neighbours of the
// raster image (a spot cone's rim: the lighting model is discontinuous there and one ulp of a
// cosine decides), or within 3 pixels of a shadow's edge (the boundary of where shadows change
// the raster image, given the raster image without shadows): the GPU draws the shadow maps with
// GL's fill rule, the CPU with inclusive edges, so a texel on a triangle's edge may differ and
// the filtered share with it.
struct Agreement {
    double within = 0;        // the share of pixels within 2/255 in every channel
    int beyond_edges = 0;     // pixels beyond 2/255 that are not near a silhouette, step or shadow edge
    double psnr = 0;          // over all channels, peak 255; 99 where the images are equal
    int max_difference = 0;   // in 8-bit code values
    double covered = 0;       // the share of pixels either image draws
    double covered_cpu = 0, covered_gpu = 0;  // the share each image draws
    std::vector<std::string> examples;  // the first few pixels beyond the edges, "(x, y) raster r g b, gl r g b"
    std::string listed_examples() const {  // one per line, for a failure's message
        std::string text;
        for (const std::string& e : examples) text += "\n  " + e;
        return text;
    }
};
// unshadowed: the rasterizer's image of the scene without shadows, or null (no shadow edges).
Agreement compare_images(const Image& cpu, const Image& gpu, const Scene& scene, const Image* unshadowed = nullptr);

}  // namespace senca::test

// Gives `context` the program's GL context, or skips the test where none can be made; in CI
// (the environment variable CI set) that fails instead: a GL test must not skip there.
#define REQUIRE_GL_CONTEXT(context)                                                                \
    std::string why_no_context;                                                                    \
    std::shared_ptr<senca::gl::GlContext> context = senca::test::shared_gl_context(why_no_context); \
    if (!context) {                                                                                \
        if (std::getenv("CI")) FAIL() << "no OpenGL 4.5 context in CI: " << why_no_context;         \
        GTEST_SKIP() << why_no_context;                                                            \
    }
