// The environment light: the piecewise-constant distributions it samples with, the map's
// direction convention and bilinear lookup, its densities, and the path tracer lit by it
// against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "scene/environment.h"
#include "scene/primitives.h"
#include "trace/distribution.h"
#include "trace/environment_light.h"
#include "trace/path_tracer.h"
#include "test_support.h"

using namespace senca;
using trace::Distribution1D;
using trace::Distribution2D;
using trace::EnvironmentLight;

namespace {

// A fixed-seed uniform stream: the tests' outcomes are deterministic.
struct Uniform {
    std::mt19937 engine{12345};
    std::uniform_real_distribution<float> unit{0.0f, 1.0f};
    float operator()() { return std::min(unit(engine), std::nextafter(1.0f, 0.0f)); }
    Vec2 pair() { return {(*this)(), (*this)()}; }
};

// A 16 x 8 function with a range of values, a zero cell and a zero row.
std::vector<float> test_function(size_t nu, size_t nv) {
    std::vector<float> f(nu * nv);
    for (size_t v = 0; v < nv; ++v)
        for (size_t u = 0; u < nu; ++u) f[v * nu + u] = float(1 + (u * 7 + v * 3) % 5) * (1.0f + float(v));
    f[3 * nu + 5] = 0;
    for (size_t u = 0; u < nu; ++u) f[6 * nu + u] = 0;
    return f;
}

TEST(Distribution, SampledHistogramMatchesThePdf) {
    const size_t nu = 16, nv = 8;
    const std::vector<float> f = test_function(nu, nv);
    const Distribution2D d(f, nu, nv);
    const int n = 200000;
    std::vector<int> count(nu * nv, 0);
    Uniform uniform;
    for (int i = 0; i < n; ++i) {
        float pdf = 0;
        const Vec2 uv = d.sample(uniform.pair(), &pdf);
        ASSERT_GE(uv.x, 0.0f);
        ASSERT_LT(uv.x, 1.0f);
        ASSERT_GE(uv.y, 0.0f);
        ASSERT_LT(uv.y, 1.0f);
        ASSERT_NEAR(pdf, d.pdf(uv), 1e-5f * pdf);  // sample() and pdf() agree
        ++count[size_t(uv.y * nv) * nu + size_t(uv.x * nu)];
    }
    // Pearson's chi-square over the cells of non-zero density. 111 cells, 110 degrees of
    // freedom: the 0.999 quantile of chi^2(110) is 163.6, so an exact sampler fails this one
    // time in a thousand seeds (and this seed is fixed); a sampler off by 2 % in one row of
    // 14 cells adds ~ 200. Zero cells must get no sample at all.
    double chi2 = 0;
    int cells = 0;
    for (size_t i = 0; i < f.size(); ++i) {
        const double expected = double(n) * d.pdf({(float(i % nu) + 0.5f) / nu, (float(i / nu) + 0.5f) / nv}) / (nu * nv);
        if (f[i] == 0) {
            EXPECT_EQ(count[i], 0) << "cell " << i;
            continue;
        }
        chi2 += (count[i] - expected) * (count[i] - expected) / expected;
        ++cells;
    }
    EXPECT_EQ(cells, 111);
    std::printf("chi-square %.1f over %d cells\n", chi2, cells);
    EXPECT_LT(chi2, 163.6);
}

TEST(Distribution, PdfIntegratesToOneOnTheSquare) {
    const size_t nu = 16, nv = 8;
    const Distribution2D d(test_function(nu, nv), nu, nv);
    // The density is constant on cells, so the midpoint rule on a finer grid is exact up to
    // float rounding.
    double sum = 0;
    const int m = 256;
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) sum += d.pdf({(i + 0.5f) / m, (j + 0.5f) / m});
    EXPECT_NEAR(sum / (m * m), 1.0, 1e-5);
}

TEST(Distribution, OneDimensionalInversionIsExactInsideACell) {
    const Distribution1D d({1, 0, 3, 4});  // integral (1 + 0 + 3 + 4) / 4 = 2
    EXPECT_FLOAT_EQ(d.integral(), 2.0f);
    float pdf = 0;
    size_t cell = 0;
    // CDF: 0, 1/8, 1/8, 4/8, 1. u = 0.3 lies in cell 2 (cdf 0.125 .. 0.5), 0.175 / 0.375 of the way.
    const float x = d.sample(0.3f, &pdf, &cell);
    EXPECT_EQ(cell, 2u);
    EXPECT_FLOAT_EQ(pdf, 1.5f);  // 3 / 2
    EXPECT_NEAR(x, (2 + 0.175f / 0.375f) / 4, 1e-6f);
    // The zero cell is never chosen, even at its own CDF value.
    d.sample(0.125f, &pdf, &cell);
    EXPECT_EQ(cell, 2u);
}

// A map black but for texel (tx, ty).
Image one_texel_map(int w, int h, int tx, int ty, Color value) {
    Image image(w, h);
    image.at(tx, ty) = value;
    return image;
}

TEST(Distribution, OneTexelMapOnlyReturnsDirectionsInThatTexel) {
    // The distribution over a map's texels, black except texel (11, 5) of 32 x 16: every sample
    // is a direction whose texel, by the map convention, is (11, 5).
    const int w = 32, h = 16, tx = 11, ty = 5;
    const Image map = one_texel_map(w, h, tx, ty, {1, 1, 1});
    std::vector<float> f(size_t(w * h));
    for (size_t i = 0; i < f.size(); ++i) f[i] = map.pixels[i].x;
    const Distribution2D d(f, size_t(w), size_t(h));
    Uniform uniform;
    for (int i = 0; i < 10000; ++i) {
        float pdf = 0;
        const Vec2 uv = environment_uv(environment_direction(d.sample(uniform.pair(), &pdf)));
        ASSERT_EQ(int(uv.x * w), tx) << uv.x;
        ASSERT_EQ(int(uv.y * h), ty) << uv.y;
        ASSERT_FLOAT_EQ(pdf, float(w * h));
    }
}

TEST(EnvironmentLight, OneTexelMapIsSampledWhereItsFilteredRadianceIs) {
    // The light weights each texel by the mean of the bilinear radiance over it, so a lone
    // bright texel is sampled in it and its 8 neighbours (where the filter spreads it), and
    // every direction with radiance has a density: none of its light is left to BSDF sampling.
    const int w = 32, h = 16, tx = 11, ty = 5;
    Environment environment;
    environment.image = one_texel_map(w, h, tx, ty, {4, 2, 1});
    const EnvironmentLight light(environment);
    Uniform uniform;
    int centre = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const auto s = light.sample(uniform.pair(), {0, 1, 0});
        ASSERT_TRUE(s);
        const Vec2 uv = light.uv_of(s->wi);
        const int x = int(uv.x * w), y = int(uv.y * h);
        ASSERT_LE(std::abs(x - tx), 1);
        ASSERT_LE(std::abs(y - ty), 1);
        if (x == tx && y == ty) {
            ASSERT_GT(s->radiance.x, 0.0f);
            ++centre;
        }
    }
    // The centre texel holds (3/4)^2 = 56 % of the filtered radiance (times sin theta ratios
    // within 20 %); 20000 samples put the binomial error at 0.4 %.
    EXPECT_GT(centre, n / 2);
    EXPECT_LT(centre, n * 2 / 3);
    // Coverage on a grid 8 times finer than the texels: radiance > 0 implies pdf > 0.
    int lit = 0;
    for (int j = 0; j < 8 * h; ++j)
        for (int i = 0; i < 8 * w; ++i) {
            const Vec3 d = light.direction_of({(i + 0.5f) / (8 * w), (j + 0.5f) / (8 * h)});
            if (light.radiance(d).x > 0) {
                ++lit;
                ASSERT_GT(light.pdf(d, {0, 1, 0}), 0.0f) << i << "," << j;
            }
        }
    EXPECT_EQ(lit, 16 * 16);  // the hat of the texel: 2 x 2 texels, open at its edges
}

// A 64 x 32 map of positive, uneven values with a bright spot, turned by `rotation` degrees.
Environment uneven_map(float rotation) {
    Environment e;
    e.image = Image(64, 32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x)
            e.image.at(x, y) = Color(0.1f + 0.05f * float((x * 13 + y * 7) % 11), 0.2f, 0.05f * float(y % 5));
    e.image.at(40, 9) = {500, 400, 300};
    e.rotation_degrees = rotation;
    e.intensity = 2;
    return e;
}

TEST(EnvironmentLight, PdfIntegratesToOneOverTheSphere) {
    for (float rotation : {0.0f, 37.0f}) {
        const Environment environment = uneven_map(rotation);
        const EnvironmentLight light(environment);
        // Midpoint rule in (theta, phi) with d omega = sin theta d theta d phi, 8 x 8 points per
        // texel: the density is piecewise constant in the map over sin theta, so the rule is
        // exact up to the texels cut by the grid (none without rotation) and rounding.
        const int nt = 512, np = 1024;
        double sum = 0;
        for (int j = 0; j < nt; ++j) {
            const double theta = kPi * (j + 0.5) / nt;
            for (int i = 0; i < np; ++i) {
                const double phi = 2 * kPi * (i + 0.5) / np;
                const Vec3 w{float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                             float(std::sin(theta) * std::sin(phi))};
                sum += light.pdf(w, {0, 1, 0}) * std::sin(theta);
            }
        }
        sum *= (kPi / nt) * (2 * kPi / np);
        EXPECT_NEAR(sum, 1.0, 2e-3) << "rotation " << rotation;
    }
}

TEST(EnvironmentLight, SampleDensityAndRadianceAgreeWithPdfAndLookup) {
    const Environment environment = uneven_map(37);
    const EnvironmentLight light(environment);
    Uniform uniform;
    for (int i = 0; i < 2000; ++i) {
        const auto s = light.sample(uniform.pair(), {0, 1, 0});
        ASSERT_TRUE(s);
        EXPECT_NEAR(length(s->wi), 1.0f, 1e-5f);
        // Relative 1e-3: the direction goes through sin/cos and back through atan2/acos.
        EXPECT_NEAR(s->pdf, light.pdf(s->wi, {0, 1, 0}), 1e-3f * s->pdf);
        const Color c = light.radiance(s->wi);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(s->radiance[k], c[k], 1e-3f * c[k] + 1e-5f);
    }
}

TEST(EnvironmentLight, DirectionConventionAndRotation) {
    // An 8 x 4 map, texel column x centred on u = (x + 0.5) / 8; the centre line u = 0.5 is -z.
    Environment e;
    e.image = Image(8, 4);
    // +x is at u = 0.75, between the centres of columns 5 and 6: both red, so the bilinear
    // lookup there is fully red; -z (u = 0.5) lies between the black columns 3 and 4.
    for (int y = 0; y < 4; ++y) {
        e.image.at(5, y) = {1, 0, 0};
        e.image.at(6, y) = {1, 0, 0};
    }
    {
        const EnvironmentLight light(e);
        EXPECT_NEAR(light.uv_of({0, 0, -1}).x, 0.5f, 1e-6f);
        EXPECT_NEAR(light.uv_of({1, 0, 0}).x, 0.75f, 1e-6f);
        EXPECT_NEAR(light.uv_of({-1, 0, 0}).x, 0.25f, 1e-6f);
        EXPECT_NEAR(light.uv_of({0, 1, 0}).y, 0.0f, 1e-6f);   // row 0 is +y
        EXPECT_NEAR(light.uv_of({0, -1, 0}).y, 1.0f, 1e-6f);
        EXPECT_FLOAT_EQ(light.radiance({1, 0, 0}).x, 1.0f);  // +x sees the red columns
        EXPECT_FLOAT_EQ(light.radiance({0, 0, -1}).x, 0.0f);
    }
    // Turned 90 degrees about +y (right-handed: +x toward -z), the red is seen along -z.
    e.rotation_degrees = 90;
    const EnvironmentLight turned(e);
    EXPECT_NEAR(turned.radiance({0, 0, -1}).x, 1.0f, 1e-5f);
    EXPECT_NEAR(turned.radiance({1, 0, 0}).x, 0.0f, 1e-5f);
    // direction_of inverts uv_of.
    const Vec3 w = normalize(Vec3{0.3f, 0.5f, -0.8f});
    const Vec3 back = turned.direction_of(turned.uv_of(w));
    EXPECT_NEAR(length(back - w), 0.0f, 1e-5f);
}

TEST(EnvironmentLight, BilinearLookupBetweenTexelCentres) {
    Environment e;
    e.image = Image(4, 2);
    e.image.at(1, 0) = {2, 0, 0};
    e.image.at(2, 0) = {4, 0, 0};
    e.intensity = 0.5f;
    const EnvironmentLight light(e);
    // Texel centres at u = (x + 0.5) / 4: halfway between columns 1 and 2 is u = 0.5.
    EXPECT_FLOAT_EQ(light.lookup({0.5f, 0.25f}).x, 0.5f * 3.0f);
    EXPECT_FLOAT_EQ(light.lookup({0.375f, 0.25f}).x, 0.5f * 2.0f);
    // Rows clamp at the top: row 0's centre and above it have the same value.
    EXPECT_FLOAT_EQ(light.lookup({0.375f, 0.0f}).x, 0.5f * 2.0f);
    // Columns wrap: u = 0 is halfway between the last column and the first.
    e.image.at(3, 0) = {8, 0, 0};
    const EnvironmentLight wrapped(e);
    EXPECT_FLOAT_EQ(wrapped.lookup({0.0f, 0.25f}).x, 0.5f * 4.0f);
}

TEST(EnvironmentLight, ConstantSkyIsCosineSampled) {
    Environment e;
    e.color = {1, 2, 3};
    e.intensity = 2;
    const EnvironmentLight light(e);
    EXPECT_FALSE(light.is_black());
    const Vec3 n = normalize(Vec3{0.2f, 1, -0.3f});
    Uniform uniform;
    for (int i = 0; i < 100; ++i) {
        const auto s = light.sample(uniform.pair(), n);
        ASSERT_TRUE(s);
        EXPECT_EQ(s->radiance, Color(2, 4, 6));
        EXPECT_NEAR(s->pdf, std::max(0.0f, dot(s->wi, n)) / kPi, 1e-5f);
        EXPECT_NEAR(s->pdf, light.pdf(s->wi, n), 1e-6f);
    }
    Environment black;
    black.color = {0, 0, 0};
    EXPECT_TRUE(EnvironmentLight(black).is_black());
    EXPECT_FALSE(EnvironmentLight(black).sample({0.5f, 0.5f}, n));
}

// ---- The path tracer lit by the environment ----------------------------------------------

// A Lambert plane y = 0 (20 x 20) of albedo a, seen from straight above by an orthographic
// camera showing [-2, 2]^2 of it in 16 x 16 pixels, nothing else but the environment.
Scene open_plane(Color albedo) {
    Scene scene;
    scene.output.width = 16;
    scene.output.height = 16;
    scene.camera = test::looking_down(4);
    Material m;
    m.diffuse = albedo;
    m.specular = {0, 0, 0};
    scene.materials.push_back(m);
    Mesh plane = make_plane(1);
    transform_mesh(plane, Mat4::scale({10, 1, 10}));
    scene.mesh = plane;
    return scene;
}

TEST(EnvironmentTrace, LambertPlaneUnderAConstantEnvironmentIsAlbedoTimesSky) {
    // Every point sees the whole upper hemisphere of radiance c: it reflects a c exactly, and
    // with cosine light samples and cosine BSDF samples MIS-combined each sample is a c, so the
    // tolerance is float rounding. The [output] background is ignored once there is an environment.
    Scene scene = open_plane({0.5f, 0.25f, 0.8f});
    scene.output.background = {9, 9, 9};
    Environment e;
    e.color = {1.0f, 2.0f, 0.5f};
    e.intensity = 3;
    scene.environment = e;
    trace::TraceSettings settings;
    settings.samples_per_pixel = 16;
    const Image image = trace::PathTracer(scene, settings).render({}).color;
    for (const Color& c : image.pixels) {
        ASSERT_NEAR(c.x, 1.5f, 1e-4f);
        ASSERT_NEAR(c.y, 1.5f, 1e-4f);
        ASSERT_NEAR(c.z, 1.2f, 1e-4f);
    }
}

// A 256 x 128 map, black but for a patch of 8 x 8 texels of radiance L: rows 20..27
// (theta 28.1 to 39.4 degrees from +y), columns 80..87.
constexpr int kPatchRow = 20, kPatchColumn = 80, kPatchSize = 8;
Environment patch_map(float radiance) {
    Environment e;
    e.image = Image(256, 128);
    for (int y = kPatchRow; y < kPatchRow + kPatchSize; ++y)
        for (int x = kPatchColumn; x < kPatchColumn + kPatchSize; ++x) e.image.at(x, y) = Color(radiance);
    return e;
}

// Mean and variance of channel 0 over the pixels of an image whose pixels share one expectation.
std::pair<double, double> pixel_mean_and_variance(const Image& image) {
    double sum = 0, sum2 = 0;
    for (const Color& c : image.pixels) {
        sum += c.x;
        sum2 += double(c.x) * c.x;
    }
    const double n = double(image.pixels.size());
    const double mean = sum / n;
    return {mean, (sum2 - n * mean * mean) / (n - 1)};
}

TEST(EnvironmentTrace, PlaneUnderABrightPatchMatchesTheAnalyticIntegral) {
    // Lo = a/pi L integral over the patch of cos theta d omega
    //    = a/pi L dphi (sin^2 theta1 - sin^2 theta0) / 2,   the plane's normal is +y (theta = 0).
    // Bilinear filtering spreads the patch by half a texel each way without changing its
    // integral in (u, v); against the weight cos theta sin theta it moves it by < 0.1 % here.
    const float a = 0.5f, radiance = 100;
    Scene scene = open_plane({a, a, a});
    scene.environment = patch_map(radiance);
    const double theta0 = kPi * kPatchRow / 128.0, theta1 = kPi * (kPatchRow + kPatchSize) / 128.0;
    const double dphi = 2 * kPi * kPatchSize / 256.0;
    const double expected = a / kPi * radiance * dphi * 0.5 * (std::sin(theta1) * std::sin(theta1) - std::sin(theta0) * std::sin(theta0));
    trace::TraceSettings settings;
    settings.samples_per_pixel = 64;
    const Image image = trace::PathTracer(scene, settings).render({}).color;
    const auto [mean, variance] = pixel_mean_and_variance(image);
    // Light samples see L cos theta / pdf, which varies as cos theta over the patch and more at
    // its filtered rim (where the density is the texel's mean): the per-pixel standard deviation
    // is measured at 4.3 % of the mean, so the mean of 256 pixels has a standard error of
    // 0.3 %; 1 % bounds noise and filtering together, 25 % every pixel (the tail is heavy).
    std::printf("patch: mean %.5f, expected %.5f, pixel sd %.5f\n", mean, expected, std::sqrt(variance));
    EXPECT_NEAR(mean, expected, 0.01 * expected);
    for (const Color& c : image.pixels) EXPECT_NEAR(c.x, expected, 0.25 * expected);
}

TEST(EnvironmentTrace, ImportanceSamplingHasFarLessVarianceThanBsdfSamplingAlone) {
    // The same plane and patch: BSDF (cosine) sampling alone finds the patch with probability
    // ~0.5 % per sample, each time with a L = 50: a per-sample variance near 14 against a mean
    // of 0.27; light samples land on the patch every time.
    Scene scene = open_plane({0.5f, 0.5f, 0.5f});
    scene.environment = patch_map(100);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 64;
    const auto [mean_is, variance_is] = pixel_mean_and_variance(trace::PathTracer(scene, settings).render({}).color);
    settings.sample_environment = false;
    const auto [mean_bsdf, variance_bsdf] = pixel_mean_and_variance(trace::PathTracer(scene, settings).render({}).color);
    std::printf("variance: importance sampled %.3g, BSDF only %.3g, ratio %.0f (means %.4f, %.4f)\n", variance_is,
                variance_bsdf, variance_bsdf / variance_is, mean_is, mean_bsdf);
    // Measured: a ratio near 1000 at 64 spp.
    EXPECT_GT(variance_bsdf, 200 * variance_is);
    // Both estimate the same integral: the BSDF-only mean of 256 x 64 samples has a standard
    // error near 11 %, so 40 % is over three of them.
    EXPECT_NEAR(mean_bsdf, mean_is, 0.4 * mean_is);
}

TEST(EnvironmentTrace, CameraRaysThatEscapeSeeTheMap) {
    // Nothing in the scene; an orthographic camera looks along -z, so every ray sees the map at
    // -z (u = 0.5, v = 0.5), filtered bilinearly, whatever the pixel filter.
    Scene scene = open_plane({0.5f, 0.5f, 0.5f});
    scene.mesh = Mesh{};
    scene.camera.position = {0, 0, 5};
    scene.camera.up = {0, 1, 0};
    Environment e = uneven_map(20);
    scene.environment = e;
    const EnvironmentLight light(*scene.environment);
    const Color expected = light.radiance({0, 0, -1});
    for (trace::PixelFilter filter : {trace::PixelFilter::Box, trace::PixelFilter::Gaussian}) {
        trace::TraceSettings settings;
        settings.samples_per_pixel = 4;
        settings.filter = filter;
        const Image image = trace::PathTracer(scene, settings).render({}).color;
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(image.at(5, 7)[k], expected[k], 1e-5f * expected[k] + 1e-6f);
    }
}

TEST(EnvironmentTrace, MirrorSeesTheMapWithoutLightSamples) {
    // A mirror (delta BSDF) facing +y reflects the sky straight up: the camera looking down at
    // it sees R times the map at +y, whole (no light sample, no MIS weight).
    Scene scene = open_plane({0, 0, 0});
    scene.materials[0].bsdf = ScatteringModel::Mirror;
    scene.materials[0].specular = {0.9f, 0.9f, 0.9f};
    Environment e = uneven_map(0);
    scene.environment = e;
    const EnvironmentLight light(*scene.environment);
    const Color sky = light.radiance({0, 1, 0});
    trace::TraceSettings settings;
    settings.samples_per_pixel = 4;
    const Image image = trace::PathTracer(scene, settings).render({}).color;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(image.at(8, 8)[k], 0.9f * sky[k], 1e-4f * sky[k] + 1e-6f);
}

}  // namespace

namespace {

TEST(EnvironmentTrace, SameImageForOneAndTwoThreads) {
    // The environment's light samples draw their own dimensions of each pixel's sequence: the
    // image stays independent of the thread count.
    Scene scene = open_plane({0.5f, 0.5f, 0.5f});
    scene.output.width = 40;
    scene.output.height = 24;
    Mesh sphere = make_icosphere(2);
    transform_mesh(sphere, Mat4::translate({0, 1, 0}));
    append_mesh(scene.mesh, sphere);
    scene.environment = uneven_map(30);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 8;
    trace::PathTracer tracer(scene, settings);
    RenderOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const Image a = tracer.render(one).color, b = tracer.render(two).color;
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(Color)));
}

}  // namespace
