// Conformance of the GL backend: the matrix of tests/conformance_cases.h (small scenes, one
// feature each, the same ones tests/conformance_test.cpp checks against Mesa's OpenGL) rendered
// by `senca render --backend gl` and by `senca render --backend raster` (the CPU rasterizer),
// at one sample per pixel, each case in its own method (Gouraud, or flat with the provoking
// vertex) and, where per-pixel lighting means something (every case but the flat one), with
// `--shading phong` too.
//
// The assertion, per case and method: test::compare_images (tests/test_support.h), the GL
// backend's own criterion for its images: at least 99 % of the pixels within 2/255 in every
// channel, and every pixel beyond that within one pixel of a silhouette (a coverage edge of
// either image: the matrix's background is pure green, which no case draws), of a step of at
// least 32/255 between neighbours of the raster image (a spot cone's rim, a lighting
// discontinuity) or within 3 pixels of a shadow's edge (where shadows change the raster image;
// only the GL-only shadow cases have shadows: OpenGL's fixed function has none); and both images
// cover more than 1 % (two empty images would agree). Besides the matrix against Mesa, the GL
// comparison renders the cases marked reference = false there: the reflectance models, shadows,
// a texture node and an alpha mask.
//
// Each case prints `gl conformance: CASE psnr=XX.X dB within2=99.98% max=3 ...` (PSNR over all
// channels, peak 255; 99 where equal). SENCA_CONFORMANCE_KEEP=DIR keeps every case's scene and
// both images there.
// Without an OpenGL 4.5 context the cases skip, except in CI (CI set), where they fail.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "conformance_cases.h"
#include "core/image.h"
#include "core/image_file.h"
#include "scene/scene_loader.h"
#include "test_support.h"

using namespace senca;
using namespace senca::conformance;

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }

// The comparison itself, on made-up images (needs no GL context): a square moved by one pixel
// differs only on its silhouette; a pixel 3/255 off inside it is beyond the edges, unless a
// step of 32/255 in the raster image is next to it; the images' own coverage is counted.
TEST(GlConformanceCompare, SilhouettesStepsAndInteriorPixels) {
    auto square = [](int x0) {
        Image image(40, 30, Color{0, 1, 0});
        for (int y = 10; y < 20; ++y)
            for (int x = x0; x < x0 + 10; ++x) image.at(x, y) = Color{0.4f, 0.2f, 0.8f};
        return image;
    };
    Scene codes;
    codes.output.encoding = OutputEncoding::Linear;
    const Image a = square(10), b = square(11);
    const test::Agreement same = test::compare_images(a, a, codes);
    EXPECT_EQ(same.max_difference, 0);
    EXPECT_EQ(same.psnr, 99.0);
    EXPECT_DOUBLE_EQ(same.covered_cpu, 100.0 / 1200.0);

    const test::Agreement moved = test::compare_images(a, b, codes);
    EXPECT_EQ(moved.beyond_edges, 0);
    EXPECT_DOUBLE_EQ(moved.within, 1.0 - 20.0 / 1200.0);  // the column only a covers, the one only b covers
    EXPECT_DOUBLE_EQ(moved.covered, 110.0 / 1200.0);
    EXPECT_EQ(moved.max_difference, 255 - 51);  // green: the background 255, the square 0.2

    Image c = a;
    c.at(15, 15) = Color{0.4f + 3.0f / 255.0f, 0.2f, 0.8f};  // 3/255 off, 4 pixels from the edge
    c.at(16, 15) = Color{0.4f + 2.0f / 255.0f, 0.2f, 0.8f};  // 2/255: within the bound
    const test::Agreement inside = test::compare_images(a, c, codes);
    EXPECT_EQ(inside.beyond_edges, 1);
    ASSERT_EQ(inside.examples.size(), 1u);
    EXPECT_EQ(inside.examples[0], "(15, 15) raster 102 51 204, gl 105 51 204");
    EXPECT_EQ(inside.max_difference, 3);

    Image stepped = a, stepped_gl = c;  // a step of 40/255 in the raster image beside the pixel
    for (int y = 10; y < 20; ++y) stepped.at(16, y).x = stepped_gl.at(16, y).x = 0.4f + 40.0f / 255.0f;
    EXPECT_EQ(test::compare_images(stepped, stepped_gl, codes).beyond_edges, 0);
}

struct GlCase {
    size_t index;  // into all_cases()
    bool phong;    // --shading phong, else the case's own method
};

// How gtest names a parameter in its messages.
void PrintTo(const GlCase& c, std::ostream* os) { *os << all_cases()[c.index].name << (c.phong ? " (phong)" : ""); }

class GlConformance : public testing::TestWithParam<GlCase> {};

TEST_P(GlConformance, AgreesWithTheRasterizer) {
    REQUIRE_GL_CONTEXT(context);
    const Case& c = all_cases()[GetParam().index];
    const bool phong = GetParam().phong;
    const std::string label = c.name + (phong ? "/phong" : "");

    const std::string dir = test::scratch_dir();
    for (const auto& [name, text] : c.files) test::write_file(dir, name, text);
    const std::string scene_path = test::write_file(dir, "scene.toml", c.scene.toml());
    const Scene scene = load_scene(scene_path);

    const std::string raster = dir + "/raster.png", gl = dir + "/gl.png";
    const std::string shading = phong ? " --shading phong" : "";
    test::CommandResult r =
        test::run_senca("render " + quote(scene_path) + " --backend raster --quiet -o " + quote(raster) + shading);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = test::run_senca_on_gl("render " + quote(scene_path) + " --backend gl --quiet -o " + quote(gl) + shading);
    ASSERT_EQ(r.exit_code, 0) << r.output;

    if (const char* keep = std::getenv("SENCA_CONFORMANCE_KEEP")) {
        const std::string prefix = std::string(keep) + "/" + c.name + (phong ? "-phong" : "");
        std::filesystem::create_directories(keep);
        const auto overwrite = std::filesystem::copy_options::overwrite_existing;
        std::filesystem::copy_file(scene_path, prefix + ".toml", overwrite);
        std::filesystem::copy_file(raster, prefix + "-raster.png", overwrite);
        std::filesystem::copy_file(gl, prefix + "-gl.png", overwrite);
    }
    // Both PNGs back as their 8-bit code values (the scenes' encoding is linear, no tone map).
    const Image a = read_image(raster, OutputEncoding::Linear), b = read_image(gl, OutputEncoding::Linear);
    ASSERT_EQ(a.width, kWidth);
    ASSERT_EQ(a.height, kHeight);
    ASSERT_EQ(b.width, kWidth);
    ASSERT_EQ(b.height, kHeight);
    // A case with shadows: the rasterizer's image without them tells where the shadows' edges are.
    Image unshadowed;
    if (!c.scene.shadows.empty()) {
        SceneText without = c.scene;
        without.shadows.clear();
        const std::string path = test::write_file(dir, "unshadowed.toml", without.toml());
        r = test::run_senca("render " + quote(path) + " --backend raster --quiet -o " + quote(dir + "/unshadowed.png") +
                            shading);
        ASSERT_EQ(r.exit_code, 0) << r.output;
        unshadowed = read_image(dir + "/unshadowed.png", OutputEncoding::Linear);
    }
    Scene codes;
    codes.output.encoding = OutputEncoding::Linear;
    const test::Agreement m = test::compare_images(a, b, codes, c.scene.shadows.empty() ? nullptr : &unshadowed);
    std::printf("gl conformance: %s psnr=%.1f dB within2=%.3f%% max=%d beyond-edges=%d coverage=%.1f%%\n", label.c_str(),
                m.psnr, 100.0 * m.within, m.max_difference, m.beyond_edges, 100.0 * m.covered_cpu);
    std::fflush(stdout);

    EXPECT_GT(m.covered_cpu, 0.01) << label << ": the raster image";
    EXPECT_GT(m.covered_gpu, 0.01) << label << ": the GL image";
    EXPECT_GE(m.within, 0.99) << label;
    EXPECT_EQ(m.beyond_edges, 0) << label << ": pixels off the edges differ by more than 2/255:" << m.listed_examples();
}

std::vector<GlCase> gl_cases() {
    std::vector<GlCase> out;
    for (size_t i = 0; i < all_cases().size(); ++i) {
        out.push_back({i, false});
        if (all_cases()[i].per_pixel) out.push_back({i, true});
    }
    return out;
}

INSTANTIATE_TEST_SUITE_P(Conformance, GlConformance, testing::ValuesIn(gl_cases()),
                         [](const testing::TestParamInfo<GlCase>& info) {
                             return all_cases()[info.param.index].name + (info.param.phong ? "_phong" : "");
                         });

}  // namespace
