// Conformance: senca against Mesa's OpenGL (senca_gl_reference, OSMesa/llvmpipe) on a matrix
// of small scenes, one feature each.
//
//   FixedFunction  `senca render` (method = "gouraud", or flat = "provoking-vertex")
//                  against the reference's fixed-function pipeline (per-vertex lighting);
//   PerPixelPhong  `senca render --shading phong` against `senca_gl_reference --glsl`
//                  (senca's equation per pixel in GLSL), for the cases where per-pixel
//                  lighting means something (not the flat one).
//
// Every scene: classic mode (clamp = true), specular = "blinn", encoding = "linear",
// samples = 1, 200x150, background pure green (0, 1, 0), which no surface here produces
// (every material has red in its ambient part and every scene global ambient light, or,
// the emission case, red emission; fog colours have red too: a covered pixel has red > 0).
// The scenes are TOML text built in tests/conformance_cases.h (the matrix that
// tests/gl_conformance_test.cpp renders too), OBJ meshes are written next to them; both
// images are PNG, read back as 8-bit code values.
//
// The assertion, per case: at least 99.5 % of the pixels differ by at most 2/255 in every
// channel, and every pixel that differs by more is a silhouette pixel: within 1 pixel of
// a boundary of the coverage mask (pixel != background) of either image. Where Mesa
// approximates (and only there) a case carries a looser, stated bound; see `Bounds`. And
// both images cover more than 1 % of the image (two empty images would agree).
//
// Each case prints `conformance: CASE psnr=XX.X dB within2=99.98% max=3 ...` (PSNR over all
// channels, peak 255). SENCA_CONFORMANCE_KEEP=DIR keeps the scenes and images.
// Without OSMesa (no senca_gl_reference, no SENCA_GL_REFERENCE definition) the cases skip.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <utility>
#include <vector>

#include "conformance_cases.h"
#include "core/image.h"
#include "core/image_file.h"
#include "test_support.h"

using namespace senca;
using namespace senca::conformance;

namespace {

using senca::conformance::Bounds;  // not senca::Bounds

// ---- Running the two renderers ----

[[maybe_unused]] std::string quote(const std::string& s) { return "'" + s + "'"; }

#ifdef SENCA_GL_REFERENCE
// Runs the built senca_gl_reference with the given arguments (shell-quoted), as run_senca.
test::CommandResult run_reference(const std::string& args) {
    return test::run_command(std::string("'") + SENCA_GL_REFERENCE + "' " + args);
}
#endif

// ---- Comparing ----

int code(float v) { return int(std::lround(v * 255.0f)); }

struct Comparison {
    double psnr = 0;          // over all channels and pixels, 8-bit peak 255; infinity when equal
    double within2 = 0;       // fraction of the strict pixels (above the loose rows) within 2/255
    int max_diff = 0;         // largest channel difference, anywhere
    int over2 = 0;            // strict pixels that differ by more than 2
    int interior = 0;         // of those, the ones off the silhouettes
    int loose_pixels = 0;     // pixels in the loose rows
    int loose_over2 = 0;      // of those, the ones that differ by more than 2
    double coverage[2] = {};  // fraction of pixels covered, senca and reference
    std::vector<std::string> examples;  // a few interior outliers, "x,y senca=(..) ref=(..)"
};

Comparison compare(const Image& a, const Image& b, int loose_from_row) {
    Comparison c;
    const int w = a.width, h = a.height;
    const size_t n = size_t(w) * size_t(h);
    std::vector<std::array<int, 3>> ca(n), cb(n);
    for (size_t i = 0; i < n; ++i) {
        ca[i] = {code(a.pixels[i].x), code(a.pixels[i].y), code(a.pixels[i].z)};
        cb[i] = {code(b.pixels[i].x), code(b.pixels[i].y), code(b.pixels[i].z)};
    }
    const std::array<int, 3> background = {0, 255, 0};
    // Coverage masks and the silhouette band: pixels within 1 (8-neighbourhood) of a pixel
    // whose mask differs from one of its 8 neighbours, in either image.
    std::vector<char> silhouette(n, 0);
    for (const auto* codes : {&ca, &cb}) {
        std::vector<char> mask(n), boundary(n, 0);
        int covered = 0;
        for (size_t i = 0; i < n; ++i) covered += mask[i] = (*codes)[i] != background;
        c.coverage[codes == &ca ? 0 : 1] = double(covered) / double(n);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        int u = x + dx, v = y + dy;
                        if (u >= 0 && v >= 0 && u < w && v < h && mask[size_t(v) * w + u] != mask[size_t(y) * w + x])
                            boundary[size_t(y) * w + x] = 1;
                    }
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        int u = x + dx, v = y + dy;
                        if (u >= 0 && v >= 0 && u < w && v < h && boundary[size_t(v) * w + u])
                            silhouette[size_t(y) * w + x] = 1;
                    }
    }
    double squared = 0;
    int within = 0, strict = 0;
    for (size_t i = 0; i < n; ++i) {
        int d = 0;
        for (int k = 0; k < 3; ++k) {
            int e = std::abs(ca[i][k] - cb[i][k]);
            squared += double(e) * e;
            d = std::max(d, e);
        }
        c.max_diff = std::max(c.max_diff, d);
        if (int(i / w) >= loose_from_row) {
            ++c.loose_pixels;
            c.loose_over2 += d > 2;
            continue;
        }
        ++strict;
        if (d <= 2) {
            ++within;
            continue;
        }
        ++c.over2;
        if (silhouette[i]) continue;
        ++c.interior;
        if (c.examples.size() < 8) {
            char text[160];
            std::snprintf(text, sizeof text, "(%d,%d) senca=(%d,%d,%d) ref=(%d,%d,%d)", int(i % w), int(i / w),
                          ca[i][0], ca[i][1], ca[i][2], cb[i][0], cb[i][1], cb[i][2]);
            c.examples.push_back(text);
        }
    }
    double mse = squared / (3.0 * double(n));
    c.psnr = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : INFINITY;
    c.within2 = strict > 0 ? double(within) / double(strict) : 1.0;
    return c;
}

// ---- The tests ----

// The comparison itself, on made-up images (needs no reference): a square moved by one
// pixel differs only on its silhouette; a changed pixel inside it is an interior outlier.
TEST(ConformanceCompare, SilhouettesAndInteriorPixels) {
    auto square = [](int x0) {
        Image image(40, 30, Color{0, 1, 0});
        for (int y = 10; y < 20; ++y)
            for (int x = x0; x < x0 + 10; ++x) image.at(x, y) = Color{0.5f, 0.25f, 0.75f};
        return image;
    };
    const Image a = square(10), b = square(11);
    Comparison same = compare(a, a, 30);
    EXPECT_EQ(same.max_diff, 0);
    EXPECT_TRUE(std::isinf(same.psnr));
    EXPECT_EQ(same.within2, 1.0);
    EXPECT_DOUBLE_EQ(same.coverage[0], 100.0 / 1200.0);

    Comparison moved = compare(a, b, 30);
    EXPECT_EQ(moved.over2, 20);  // the column that only a covers and the one only b covers
    EXPECT_EQ(moved.interior, 0);
    EXPECT_EQ(moved.max_diff, 255 - 64);  // green: the background 255, the square 0.25

    Image c = a;
    c.at(15, 15) = Color{0.5f + 3.0f / 255.0f, 0.25f, 0.75f};  // 3/255 off, 4 pixels from the edge
    c.at(16, 15) = Color{0.5f + 2.0f / 255.0f, 0.25f, 0.75f};  // 2/255: within the bound
    Comparison inside = compare(a, c, 30);
    EXPECT_EQ(inside.over2, 1);
    EXPECT_EQ(inside.interior, 1);
    EXPECT_EQ(inside.max_diff, 3);
    EXPECT_NEAR(inside.psnr, 10.0 * std::log10(255.0 * 255.0 / ((9.0 + 4.0) / 3600.0)), 1e-9);

    // Rows from loose_from_row on are counted apart.
    Comparison loose = compare(a, c, 15);
    EXPECT_EQ(loose.over2, 0);
    EXPECT_EQ(loose.loose_pixels, 40 * 15);
    EXPECT_EQ(loose.loose_over2, 1);
}

enum class Mode { FixedFunction, PerPixelPhong };

void check_case(const Case& c, Mode mode) {
#ifndef SENCA_GL_REFERENCE
    (void)c;
    (void)mode;
    GTEST_SKIP() << "senca_gl_reference is not built (OSMesa not found: install libosmesa6-dev)";
#else
    const bool phong = mode == Mode::PerPixelPhong;
    const std::string& skip = phong ? c.skip_phong : c.skip_fixed;
    if (!skip.empty()) GTEST_SKIP() << skip;
    const Bounds& bounds = phong ? c.phong : c.fixed;

    const std::string dir = test::scratch_dir();
    for (const auto& [name, text] : c.files) test::write_file(dir, name, text);
    const std::string scene = test::write_file(dir, "scene.toml", c.scene.toml());
    const std::string ours = dir + "/senca.png", theirs = dir + "/reference.png";

    test::CommandResult r = test::run_senca("render " + quote(scene) + " -o " + quote(ours) + " --quiet" +
                                            (phong ? " --shading phong" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = run_reference(quote(scene) + " -o " + quote(theirs) + (phong ? " --glsl --shading phong" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.output;

    // SENCA_CONFORMANCE_KEEP=DIR keeps every case's scene and both images there, to look at.
    if (const char* keep = std::getenv("SENCA_CONFORMANCE_KEEP")) {
        const std::string prefix = std::string(keep) + "/" + c.name + (phong ? "-phong" : "");
        std::filesystem::create_directories(keep);
        const auto overwrite = std::filesystem::copy_options::overwrite_existing;
        std::filesystem::copy_file(scene, prefix + ".toml", overwrite);
        std::filesystem::copy_file(ours, prefix + "-senca.png", overwrite);
        std::filesystem::copy_file(theirs, prefix + "-reference.png", overwrite);
    }
    const Image a = read_image(ours, OutputEncoding::Linear), b = read_image(theirs, OutputEncoding::Linear);
    ASSERT_EQ(a.width, kWidth);
    ASSERT_EQ(a.height, kHeight);
    ASSERT_EQ(b.width, kWidth);
    ASSERT_EQ(b.height, kHeight);
    const Comparison m = compare(a, b, bounds.loose_from_row);
    const std::string label = c.name + (phong ? "/phong" : "");
    std::printf("conformance: %s psnr=%.1f dB within2=%.2f%% max=%d over2=%d interior=%d coverage=%.1f%%",
                label.c_str(), m.psnr, 100.0 * m.within2, m.max_diff, m.over2, m.interior, 100.0 * m.coverage[0]);
    if (m.loose_pixels > 0)
        std::printf(" loose_rows=%d..%d loose_over2=%.2f%%", bounds.loose_from_row, kHeight - 1,
                    100.0 * m.loose_over2 / m.loose_pixels);
    std::printf("\n");
    std::fflush(stdout);

    // Something was drawn, by both (a scene that renders nothing would compare equal).
    EXPECT_GT(m.coverage[0], 0.01) << label;
    EXPECT_GT(m.coverage[1], 0.01) << label;
    EXPECT_GE(m.within2, bounds.min_within2) << label;
    EXPECT_LE(m.max_diff, bounds.max_diff) << label;
    if (m.loose_pixels > 0) {
        EXPECT_LE(double(m.loose_over2) / m.loose_pixels, bounds.loose_max_over2) << label << ": the loose rows";
    }
    std::string examples;
    for (const std::string& e : m.examples) examples += "\n  " + e;
    EXPECT_LE(m.interior, bounds.max_interior) << label << ": pixels off the silhouettes differ by more than 2/255:"
                                               << examples;
#endif
}

class FixedFunction : public testing::TestWithParam<size_t> {};
class PerPixelPhong : public testing::TestWithParam<size_t> {};

TEST_P(FixedFunction, MatchesMesa) { check_case(all_cases()[GetParam()], Mode::FixedFunction); }
TEST_P(PerPixelPhong, MatchesMesaGlsl) { check_case(all_cases()[GetParam()], Mode::PerPixelPhong); }

std::vector<size_t> indices(bool per_pixel) {
    std::vector<size_t> out;
    for (size_t i = 0; i < all_cases().size(); ++i)
        if (all_cases()[i].reference && (per_pixel ? all_cases()[i].per_pixel : all_cases()[i].fixed_function))
            out.push_back(i);
    return out;
}
std::string case_name(const testing::TestParamInfo<size_t>& info) { return all_cases()[info.param].name; }

INSTANTIATE_TEST_SUITE_P(Conformance, FixedFunction, testing::ValuesIn(indices(false)), case_name);
INSTANTIATE_TEST_SUITE_P(Conformance, PerPixelPhong, testing::ValuesIn(indices(true)), case_name);

}  // namespace
