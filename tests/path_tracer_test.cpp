// The path tracer against closed forms: a white furnace, a plane under a point light, the
// raster backend's direct light, thread-count independence, and the command line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "core/image_file.h"
#include "raster/rasterizer.h"
#include "scene/primitives.h"
#include "test_support.h"
#include "trace/path_tracer.h"

using namespace senca;

namespace {

Material diffuse_material(Color albedo, Color emission = {0, 0, 0}) {
    Material m;
    m.ambient = {0, 0, 0};
    m.diffuse = albedo;
    m.specular = {0, 0, 0};
    m.emission = emission;
    return m;
}

// A plane y = 0 (20 x 20, facing +y) under a point light at height 2, seen from straight
// above by an orthographic camera showing [-2, 2] x [-2, 2] of it in 16 x 16 pixels.
Scene plane_under_point_light(Color intensity, Color albedo) {
    Scene scene;
    scene.output.width = 16;
    scene.output.height = 16;
    scene.camera = test::looking_down(4);
    scene.shading.global_ambient = {0, 0, 0};
    scene.shading.clamp = false;
    scene.materials.push_back(diffuse_material(albedo));
    Mesh plane = make_plane(1);
    transform_mesh(plane, Mat4::scale({10, 1, 10}));
    scene.mesh = plane;
    Light light;
    light.type = LightType::Point;
    light.position = {0.3f, 2, -0.2f};
    light.diffuse = intensity;
    light.ambient = {0, 0, 0};
    light.specular = {0, 0, 0};
    light.constant_attenuation = 0;
    light.linear_attenuation = 0;
    light.quadratic_attenuation = 1;
    scene.lights.push_back(light);
    return scene;
}

// The analytic pixel value: I cos(theta) / d^2 * p_d / pi averaged over the pixel's square on
// the plane (the box filter), by a 64 x 64 midpoint rule.
float analytic_pixel(const Scene& scene, int px, int py, float intensity, float albedo) {
    const Vec3 l = scene.lights[0].position;
    double sum = 0;
    const int n = 64;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double sx = px + (i + 0.5) / n, sy = py + (j + 0.5) / n;
            const double x = (2 * sx / 16 - 1) * 2, z = -(1 - 2 * sy / 16) * 2;  // right = +x, up = -z
            const double dx = l.x - x, dy = l.y, dz = l.z - z;
            const double d2 = dx * dx + dy * dy + dz * dz;
            const double cos_theta = dy / std::sqrt(d2);
            sum += intensity * cos_theta / d2 * albedo / kPi;
        }
    return float(sum / (n * n));
}

TEST(PathTracer, DiffusePlaneUnderPointLightIsInverseSquareLambert) {
    const float intensity = 4, albedo = 0.5f;
    Scene scene = plane_under_point_light({intensity, intensity, intensity}, {albedo, albedo, albedo});
    trace::TraceSettings settings;
    settings.samples_per_pixel = 64;
    trace::PathTracer tracer(scene, settings);
    const Image image = tracer.render({}).color;
    // The light is a delta light and the plane sees nothing else, so the only randomness is
    // where in the pixel each sample lands: 64 scrambled Sobol' points integrate the smooth
    // irradiance over the pixel to far better than the 0.5 % asked.
    for (auto [x, y] : {std::pair{0, 0}, {9, 7}, {8, 8}, {15, 3}, {4, 12}, {15, 15}}) {
        const float expected = analytic_pixel(scene, x, y, intensity, albedo);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(image.at(x, y)[c], expected, 0.005f * expected) << "pixel " << x << "," << y;
    }
}

TEST(PathTracer, DirectLightIsTheRasterDiffuseTermOverPi) {
    Scene scene = plane_under_point_light({3, 2, 1}, {0.7f, 0.5f, 0.3f});
    // Also a spot (exponent 4, its cone's edge outside the view) and a directional light.
    Light spot = scene.lights[0];
    spot.type = LightType::Spot;
    spot.position = {-0.5f, 1.5f, 0.5f};
    spot.direction = normalize(Vec3{0.2f, -1, -0.1f});
    spot.cutoff_degrees = 80;
    spot.exponent = 4;
    spot.constant_attenuation = 0.5f;
    spot.linear_attenuation = 0.2f;
    spot.quadratic_attenuation = 0.3f;
    spot.diffuse = {0.5f, 1, 2};
    Light sun = scene.lights[0];
    sun.type = LightType::Directional;
    sun.direction = normalize(Vec3{0.3f, -1, 0.2f});
    sun.diffuse = {0.2f, 0.3f, 0.1f};
    scene.lights.push_back(spot);
    scene.lights.push_back(sun);
    scene.output.samples = 16;
    trace::TraceSettings settings;
    settings.samples_per_pixel = 64;
    settings.max_depth = 0;  // emission and direct light only
    const Image traced = trace::PathTracer(scene, settings).render({}).color;
    const Image raster = Rasterizer(scene).render({}).color;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x)
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(traced.at(x, y)[c] * kPi, raster.at(x, y)[c], 0.01f * raster.at(x, y)[c] + 1e-4f);
}

// A closed sphere of radius 10 with normals pointing inward (winding reversed), albedo 0.8 and
// emission Le, seen from its centre.
Scene white_furnace(Color le) {
    Scene scene;
    scene.output.width = 8;
    scene.output.height = 8;
    scene.camera.position = {0, 0, 0};
    scene.camera.look_at = {0, 0, -1};
    scene.camera.fov_y_degrees = 90;
    scene.camera.near = 0.1f;
    scene.camera.far = 100;
    scene.materials.push_back(diffuse_material({0.8f, 0.8f, 0.8f}, le));
    Mesh sphere = make_icosphere(3);
    transform_mesh(sphere, Mat4::scale({10, 10, 10}));
    for (size_t t = 0; t < sphere.triangle_count(); ++t) std::swap(sphere.indices[3 * t + 1], sphere.indices[3 * t + 2]);
    sphere.normals.clear();  // flat facets: the shading normal is the (inward) face normal
    scene.mesh = sphere;
    return scene;
}

// The limit is Le (1 + a + a^2 + ...) = Le / (1 - a) = 5 Le. A path of at most max_depth = 40
// bounces gathers emission at vertices 0..41 and misses a^42 / (1 - a) of it, 1e-4 relative:
// far inside 1 %. Lambert cosine sampling makes every BSDF weight exactly a, and NEE + MIS
// give every vertex the expected emission Le * throughput exactly, so without Russian
// roulette only the MIS split between light and BSDF samples is noise, and every pixel at
// 256 spp is within 1 % (measured: the test prints the worst error).
TEST(PathTracer, WhiteFurnaceWithoutRouletteIsExactPerPixel) {
    const Color le{1.0f, 0.5f, 0.25f};
    Scene scene = white_furnace(le);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 256;
    settings.max_depth = 40;
    settings.roulette_depth = 1000;  // off
    const Image image = trace::PathTracer(scene, settings).render({}).color;
    double worst = 0;
    for (int y = 0; y < scene.output.height; ++y)
        for (int x = 0; x < scene.output.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const float expected = le[c] / (1.0f - 0.8f);
                worst = std::max(worst, std::abs(double(image.at(x, y)[c]) / expected - 1));
                EXPECT_NEAR(image.at(x, y)[c], expected, 0.01f * expected) << "pixel " << x << "," << y;
            }
    std::printf("furnace without roulette: worst relative pixel error %.5f\n", worst);
}

// With Russian roulette (from bounce 3, survival max(throughput) <= 0.95) the estimate stays
// unbiased but a path's emission count becomes random: beyond bounce 3 the throughput is
// renormalised to 1 and each further vertex adds Le with probability 0.8, a geometric number
// of them, whose standard deviation is about 0.9 of the 5 Le mean per sample. One pixel would
// need ~10^5 samples for 1 %; the mean of the 16 x 16 pixels x 512 spp = 131072 paths has a
// standard error of 0.9 / sqrt(131072) = 0.25 %, so the 1 % bound is four standard errors.
TEST(PathTracer, WhiteFurnaceWithRouletteConvergesToLeOverOneMinusAlbedo) {
    const Color le{1.0f, 1.0f, 1.0f};
    Scene scene = white_furnace(le);
    scene.output.width = scene.output.height = 16;
    trace::TraceSettings settings;
    settings.samples_per_pixel = 512;
    settings.max_depth = 40;
    const Image image = trace::PathTracer(scene, settings).render({}).color;
    double sum = 0;
    for (const Color& c : image.pixels) sum += c.x;
    const double mean = sum / double(image.pixels.size());
    std::printf("furnace with roulette: mean %.5f (expected 5)\n", mean);
    EXPECT_NEAR(mean, 5.0, 0.05);
}

TEST(PathTracer, SameImageForOneAndTwoThreads) {
    Scene scene = white_furnace({1, 1, 1});
    scene.output.width = 40;  // several tiles, one partial
    scene.output.height = 24;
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

TEST(PathTracer, CameraRayMissShowsTheBackground) {
    Scene scene = plane_under_point_light({1, 1, 1}, {0.5f, 0.5f, 0.5f});
    scene.mesh = Mesh{};
    scene.output.background = {0.1f, 0.2f, 0.3f};
    const Image image = trace::PathTracer(scene, {}).render({}).color;
    EXPECT_FLOAT_EQ(image.at(3, 4).z, 0.3f);
}

TEST(PathTracer, ConstantSkyLightsAnOpenPlane) {
    // A Lambert plane of albedo a under a sky of radiance L and nothing else: every point
    // sees the whole sky above it, so it reflects a L (the cosine-weighted integral of L a/pi).
    // Cosine sampling makes every sample exactly a L, so the tolerance is float rounding.
    Scene scene = plane_under_point_light({1, 1, 1}, {0.5f, 0.25f, 1.0f});
    scene.lights.clear();
    scene.output.background = {2.0f, 4.0f, 1.0f};
    trace::TraceSettings settings;
    settings.samples_per_pixel = 8;
    const Image image = trace::PathTracer(scene, settings).render({}).color;
    for (const Color& c : image.pixels) {
        ASSERT_NEAR(c.x, 1.0f, 1e-4f);
        ASSERT_NEAR(c.y, 1.0f, 1e-4f);
        ASSERT_NEAR(c.z, 1.0f, 1e-4f);
    }
}

TEST(PathTracerCli, RendersTheCornellBoxToPng) {
    const std::string dir = test::scratch_dir();
    const std::string out = dir + "/cornell.png";
    test::CommandResult r = test::run_senca("render '" + test::source_dir() + "/scenes/cornell-box.toml' -o '" + out +
                                            "' --backend trace --spp 4 --size 48x48 --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    ASSERT_TRUE(test::file_exists(out));
    const Image image = read_image(out, OutputEncoding::Srgb);
    EXPECT_EQ(image.width, 48);
    // The middle of the image (the back wall, lit) is not black.
    EXPECT_GT(image.at(24, 20).x, 0.02f);
}

TEST(PathTracerCli, BadValuesAreOneLineErrors) {
    const std::string dir = test::scratch_dir();
    const std::string scene = "'" + test::source_dir() + "/scenes/cornell-box.toml'";
    for (const std::string bad : {"--spp 0", "--spp many", "--backend ray", "--max-depth -1"}) {
        test::CommandResult r = test::run_senca("render " + scene + " -o '" + dir + "/x.png' --backend trace " + bad);
        EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << bad << ": " << r.output;
    }
}

}  // namespace

namespace {

// A unit sphere resting on the plane of plane_under_point_light, lit by the constant sky alone.
Scene sphere_on_plane_under_sky() {
    Scene scene = plane_under_point_light({1, 1, 1}, {0.5f, 0.5f, 0.5f});
    scene.lights.clear();
    scene.output.background = {1, 1, 1};
    Mesh sphere = make_icosphere(3);
    transform_mesh(sphere, Mat4::translate({0.5f, 1, 0.5f}));
    append_mesh(scene.mesh, sphere);
    return scene;
}

TEST(PathTracer, SkyLightSamplesAgreeWithBsdfSamplingAndLowerItsVariance) {
    // The sphere occludes part of the sky around its contact point: no closed form, but the
    // MIS estimate (sky light samples + BSDF samples) and BSDF sampling alone have the same
    // expectation, here the mean over 256 pixels to within their noise (measured 0.3 %).
    Scene scene = sphere_on_plane_under_sky();
    trace::TraceSettings settings;
    settings.samples_per_pixel = 64;
    settings.max_depth = 3;
    const Image mis = trace::PathTracer(scene, settings).render({}).color;
    settings.sample_environment = false;
    const Image bsdf_only = trace::PathTracer(scene, settings).render({}).color;
    double sum_mis = 0, sum_bsdf = 0, error_mis = 0, error_bsdf = 0;
    // A 2048-spp BSDF-only render is the reference for the per-pixel error.
    settings.samples_per_pixel = 2048;
    const Image reference = trace::PathTracer(scene, settings).render({}).color;
    for (size_t i = 0; i < mis.pixels.size(); ++i) {
        sum_mis += mis.pixels[i].x;
        sum_bsdf += bsdf_only.pixels[i].x;
        error_mis += std::pow(mis.pixels[i].x - reference.pixels[i].x, 2);
        error_bsdf += std::pow(bsdf_only.pixels[i].x - reference.pixels[i].x, 2);
    }
    std::printf("sky: mean MIS %.5f, BSDF only %.5f; squared error MIS %.3g, BSDF only %.3g\n", sum_mis / 256,
                sum_bsdf / 256, error_mis, error_bsdf);
    EXPECT_NEAR(sum_mis, sum_bsdf, 0.01 * sum_bsdf);
    // Two samples toward the sky per vertex instead of one: the error falls (measured ~0.6x).
    EXPECT_LT(error_mis, 0.85 * error_bsdf);
}

TEST(PathTracerCli, RendersTheEnvironmentScene) {
    const std::string dir = test::scratch_dir();
    const std::string scene = "'" + test::source_dir() + "/scenes/environment.toml'";
    test::CommandResult r = test::run_senca("render " + scene + " -o '" + dir +
                                            "/env.exr' --backend trace --spp 4 --size 64x36 --quiet --filter gaussian");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Image image = read_image(dir + "/env.exr", OutputEncoding::Linear);
    // The top row is sky seen directly: blue above the pale horizon, as the map has it.
    const Color sky = image.at(32, 0);
    EXPECT_GT(sky.z, sky.x);
    EXPECT_GT(sky.z, 0.3f);
    // The floor in front (albedo 0.45) in the sun (irradiance 5.4 at 55 degrees from the
    // normal) gives 0.45 / pi 5.4 cos 55 = 0.44 and the sky adds ~0.15: the mean of the bottom
    // row (64 pixels of 4 samples, a standard error near 3 %) is between 0.5 and 0.7.
    double floor = 0;
    for (int x = 0; x < 64; ++x) floor += image.at(x, 35).x / 64;
    std::printf("environment scene: floor row mean %.4f\n", floor);
    EXPECT_GT(floor, 0.5);
    EXPECT_LT(floor, 0.7);
}

}  // namespace
