// The path tracer's pixel filters: the Gaussian's sampling against its formula, and renders
// of a constant field and of a sharp edge with box and Gaussian filters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "core/image_file.h"
#include "scene/primitives.h"
#include "test_support.h"
#include "trace/path_tracer.h"
#include "trace/pixel_filter.h"

using namespace senca;
using trace::GaussianFilter;
using trace::PixelFilter;

namespace {

// The filter's own moments by Simpson's rule on [-r, r] (20000 intervals: error ~ 1e-12).
double filter_moment(int power) {
    const int n = 20000;
    const double r = GaussianFilter::kRadius, h = 2 * r / n;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
        const double x = -r + i * h;
        const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * std::pow(x, power) * GaussianFilter::value(x);
    }
    return sum * h / 3;
}

TEST(GaussianFilter, ValueIsTheGaussianLessItsValueAtTheRadius) {
    const double floor = std::exp(-1.5 * 1.5 / (2 * 0.25));  // exp(-4.5)
    EXPECT_NEAR(GaussianFilter::value(0), 1 - floor, 1e-12);
    EXPECT_NEAR(GaussianFilter::value(0.5), std::exp(-0.5) - floor, 1e-12);
    EXPECT_EQ(GaussianFilter::value(1.5), 0.0);
    EXPECT_EQ(GaussianFilter::value(-2.0), 0.0);
    // The closed-form CDF is the integral of the value.
    EXPECT_NEAR(GaussianFilter::cdf(1.5), filter_moment(0), 1e-9);
    EXPECT_NEAR(GaussianFilter::cdf(0), 0.5 * filter_moment(0), 1e-9);
}

TEST(GaussianFilter, SampleInvertsTheCdf) {
    const double total = GaussianFilter::cdf(GaussianFilter::kRadius);
    for (float u : {0.0f, 1e-6f, 0.01f, 0.2f, 0.5f, 0.77f, 0.999f, 0.9999999f}) {
        const float x = GaussianFilter::sample(u);
        EXPECT_GE(x, -GaussianFilter::kRadius);
        EXPECT_LE(x, GaussianFilter::kRadius);
        // 1e-6: the float rounding of x where the density is highest (value ~1, x ~ 1e-7 apart).
        EXPECT_NEAR(GaussianFilter::cdf(x) / total, u, 1e-6) << "u " << u;
    }
    EXPECT_FLOAT_EQ(GaussianFilter::sample(0.5f), 0.0f);
}

TEST(GaussianFilter, OffsetsHaveTheFilterStandardDeviation) {
    // Stratified u (midpoints of 4096 strata) through the sampler: their mean and standard
    // deviation are those of the filter's density to the stratification's O(1/n^2) and
    // rounding, 1e-4 px here. The density's sd is 0.479 px, below sigma = 0.5 because the
    // subtracted constant and the truncation trim the tails; a box gives 1/sqrt(12) = 0.289.
    const int n = 4096;
    double sum = 0, sum2 = 0, box2 = 0;
    for (int i = 0; i < n; ++i) {
        const Vec2 u{(i + 0.5f) / n, 0.5f};
        const Vec2 g = trace::filter_offset(PixelFilter::Gaussian, u);
        const Vec2 b = trace::filter_offset(PixelFilter::Box, u);
        sum += g.x;
        sum2 += double(g.x) * g.x;
        box2 += double(b.x) * b.x;
        EXPECT_EQ(g.y, 0.0f);  // u = 0.5 is the centre
    }
    const double expected_sd = std::sqrt(filter_moment(2) / filter_moment(0));
    std::printf("gaussian offsets: sd %.5f px, filter sd %.5f px\n", std::sqrt(sum2 / n), expected_sd);
    EXPECT_NEAR(expected_sd, 0.479, 0.001);
    EXPECT_NEAR(sum / n, 0.0, 1e-4);
    EXPECT_NEAR(std::sqrt(sum2 / n), expected_sd, 1e-4);
    EXPECT_NEAR(std::sqrt(box2 / n), 1 / std::sqrt(12.0), 1e-4);
}

// An emissive plane of radiance le seen from above by an orthographic camera: 32 x 8 pixels of
// 0.5 x 0.5 units over x in [-8, 8]. The plane covers x >= edge_x (or everything).
Scene emissive_field(float edge_x, bool whole) {
    Scene scene;
    scene.output.width = 32;
    scene.output.height = 8;
    scene.camera = test::looking_down(4);
    Material m;
    m.diffuse = {0, 0, 0};
    m.emission = {2, 2, 2};
    scene.materials.push_back(m);
    Mesh plane = make_plane(1);
    if (whole)
        transform_mesh(plane, Mat4::scale({20, 1, 20}));
    else  // x in [edge_x, edge_x + 20]
        transform_mesh(plane, Mat4::translate({edge_x + 10, 0, 0}) * Mat4::scale({10, 1, 10}));
    scene.mesh = plane;
    return scene;
}

TEST(PixelFilterTrace, ConstantSceneStaysConstant) {
    Scene scene = emissive_field(0, true);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 16;
    settings.filter = PixelFilter::Gaussian;
    const Image image = trace::PathTracer(scene, settings).render({}).color;
    // Every sample sees Le = 2 exactly and the weights are all 1: the mean is exact.
    for (const Color& c : image.pixels) ASSERT_FLOAT_EQ(c.x, 2.0f);
}

TEST(PixelFilterTrace, AnEdgeIsWiderThanWithABox) {
    // The edge at x = 0.25, the centre of pixel column 16 (x from 0 to 0.5). A pixel is the
    // filter-weighted fraction of it that is lit: with a box, 1/2 for column 16 and exactly 0 or 1
    // elsewhere; with the Gaussian, columns 15 and 17 (centres 1 px from the edge) get the
    // density's mass beyond 1 px, (cdf(r) - cdf(1)) / cdf(r) = 1.5 %, and 98.5 %.
    Scene scene = emissive_field(0.25f, false);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 256;
    settings.max_depth = 0;
    const Image box = trace::PathTracer(scene, settings).render({}).color;
    settings.filter = PixelFilter::Gaussian;
    const Image gauss = trace::PathTracer(scene, settings).render({}).color;
    const double total = GaussianFilter::cdf(GaussianFilter::kRadius);
    const double tail = (total - GaussianFilter::cdf(1.0)) / total;
    // 256 scrambled Sobol' points estimate a fraction to well under 0.3 % here.
    const float tolerance = 2 * 0.003f;
    auto partial = [](const Image& image, int y) {
        int n = 0;
        for (int x = 0; x < image.width; ++x) n += image.at(x, y).x > 0 && image.at(x, y).x < 2;
        return n;
    };
    for (int y = 0; y < 8; ++y) {
        EXPECT_EQ(partial(box, y), 1) << "row " << y;
        EXPECT_EQ(partial(gauss, y), 3) << "row " << y;
        EXPECT_NEAR(box.at(16, y).x, 1.0f, tolerance);
        EXPECT_NEAR(gauss.at(16, y).x, 1.0f, tolerance);
        EXPECT_NEAR(gauss.at(15, y).x, 2 * tail, tolerance);
        EXPECT_NEAR(gauss.at(17, y).x, 2 * (1 - tail), tolerance);
        EXPECT_EQ(gauss.at(14, y).x, 0.0f);  // 2 px from the edge: beyond the radius
        EXPECT_EQ(gauss.at(18, y).x, 2.0f);
    }
}

TEST(PixelFilterTrace, SameImageForOneAndTwoThreads) {
    Scene scene = emissive_field(0.1f, false);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 8;
    settings.filter = PixelFilter::Gaussian;
    trace::PathTracer tracer(scene, settings);
    RenderOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const Image a = tracer.render(one).color, b = tracer.render(two).color;
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(Color)));
}

TEST(PixelFilterCli, FilterOptionIsCheckedAndUsed) {
    const std::string dir = test::scratch_dir();
    const std::string scene = "'" + test::source_dir() + "/scenes/cornell-box.toml'";
    test::CommandResult ok = test::run_senca("render " + scene + " -o '" + dir +
                                             "/g.exr' --backend trace --spp 2 --size 24x24 --filter gaussian --quiet");
    EXPECT_EQ(ok.exit_code, 0) << ok.output;
    EXPECT_TRUE(test::file_exists(dir + "/g.exr"));
    test::CommandResult bad =
        test::run_senca("render " + scene + " -o '" + dir + "/x.png' --backend trace --filter tent");
    EXPECT_EQ(bad.exit_code, 2) << bad.output;
    EXPECT_EQ(std::count(bad.output.begin(), bad.output.end(), '\n'), 1) << bad.output;
}

}  // namespace
