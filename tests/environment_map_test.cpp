// Environment maps in the rasterizer: the map's lookups (against the path tracer's), its
// prefiltered levels, the reflection in the lighting model (modes, Fresnel, mirrors), mirror
// spheres and backgrounds rendered by the rasterizer against lookups computed by hand, cube maps,
// and the scene and MTL keys that reach them.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "core/error.h"
#include "core/image_file.h"
#include "raster/rasterizer.h"
#include "scene/cube_map.h"
#include "scene/obj_loader.h"
#include "scene/primitives.h"
#include "scene/scene_loader.h"
#include "shading/environment_map.h"
#include "shading/lighting.h"
#include "shading/lighting_lanes.h"
#include "shading/surface.h"
#include "test_support.h"
#include "trace/environment_light.h"

using namespace senca;

namespace {

// A smooth map: texel (x, y) holds 0.5 + 0.3 d (per channel x, y, z of its centre's direction
// d). Its radiance changes by at most 0.3 per radian of direction in any channel, and so does
// its bilinear interpolant (the texels are samples of that function), away from the poles too.
Image smooth_map(int width, int height) {
    Image image(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const Vec3 d = environment_direction({(float(x) + 0.5f) / float(width), (float(y) + 0.5f) / float(height)});
            image.at(x, y) = Color(0.5f) + d * 0.3f;
        }
    return image;
}

Environment map_environment(Image image, float intensity = 1.0f, float rotation = 0.0f) {
    Environment e;
    e.image = std::move(image);
    e.intensity = intensity;
    e.rotation_degrees = rotation;
    return e;
}

// The solid angle of a texel of row y of an equirectangular map w x h (exact: a band of a sphere).
double texel_solid_angle(int y, int w, int h) {
    return 2.0 * M_PI / w * (std::cos(M_PI * y / h) - std::cos(M_PI * (y + 1) / h));
}

// The total solid-angle weighted energy of one channel.
double energy(const Image& image) {
    double sum = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) sum += image.at(x, y).x * texel_solid_angle(y, image.width, image.height);
    return sum;
}

// The share of an image's energy within `radius` radians of direction c.
double energy_within(const Image& image, const Vec3& c, double radius) {
    double inside = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const Vec3 d = environment_direction(
                {(float(x) + 0.5f) / float(image.width), (float(y) + 0.5f) / float(image.height)});
            if (std::acos(std::clamp(double(dot(d, c)), -1.0, 1.0)) <= radius)
                inside += image.at(x, y).x * texel_solid_angle(y, image.width, image.height);
        }
    return inside / energy(image);
}

// An all-black local model: no lights, no ambient, no emission.
Material black_material() {
    Material m;
    m.ambient = m.diffuse = m.specular = m.emission = Color(0.0f);
    return m;
}

Camera camera_at(const Vec3& position, const Vec3& target, float fov_y = 40.0f) {
    Camera c;
    c.position = position;
    c.look_at = target;
    c.fov_y_degrees = fov_y;
    c.near = 0.1f;
    c.far = 100.0f;
    return c;
}

ShadingSettings no_ambient() {
    ShadingSettings s;
    s.global_ambient = Color(0.0f);
    s.clamp = false;
    return s;
}

void expect_color_near(const Color& a, const Color& b, float tolerance, const std::string& where = "") {
    EXPECT_NEAR(a.x, b.x, tolerance) << where;
    EXPECT_NEAR(a.y, b.y, tolerance) << where;
    EXPECT_NEAR(a.z, b.z, tolerance) << where;
}

}  // namespace

// ---- The map ----------------------------------------------------------------------------

TEST(EnvironmentMap, RadianceIsThePathTracersLookup) {
    // A map with detail everywhere, turned and scaled: the rasterizer's and the path tracer's
    // lookups are the same formula (direction convention, rotation, bilinear, intensity).
    Image image(48, 24);
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 48; ++x) image.at(x, y) = Color(float((x * 7 + y * 3) % 11), float(y), float(x % 5) + 0.5f);
    const Environment environment = map_environment(image, 2.5f, 37.0f);
    const EnvironmentMap map(environment);
    const trace::EnvironmentLight light(environment);
    std::mt19937 engine(7);
    std::normal_distribution<float> normal;
    for (int i = 0; i < 1000; ++i) {
        const Vec3 d = normalize(Vec3(normal(engine), normal(engine), normal(engine)));
        const Color a = map.radiance(d), b = light.radiance(d);
        expect_color_near(a, b, 1e-5f * std::max(1.0f, std::max({b.x, b.y, b.z})));
        // Roughness 0 is the map itself.
        EXPECT_EQ(map.prefiltered(d, 0.0f), a);
    }
}

TEST(EnvironmentMap, ConstantSkyIsItsColourEverywhere) {
    Environment e;
    e.color = {0.2f, 0.4f, 0.8f};
    e.intensity = 1.5f;
    const EnvironmentMap map(e);
    const EnvironmentMap background(Color(0.1f, 0.2f, 0.3f));
    EXPECT_TRUE(map.is_constant());
    for (float roughness : {0.0f, 0.3f, 1.0f})
        for (const Vec3& d : {Vec3(1, 0, 0), Vec3(0, -1, 0), normalize(Vec3(1, 2, 3))}) {
            EXPECT_EQ(map.prefiltered(d, roughness), Color(0.3f, 0.6f, 1.2f));
            EXPECT_EQ(background.prefiltered(d, roughness), Color(0.1f, 0.2f, 0.3f));
        }
}

TEST(EnvironmentMap, LobeExponentFollowsWaltersCorrespondence) {
    // n = 2 / alpha^2 - 2, alpha = roughness^2: roughness 0.5 is alpha 1/4, n = 30; 1 is n = 0.
    EXPECT_FLOAT_EQ(EnvironmentMap::lobe_exponent(0.5f), 30.0f);
    EXPECT_FLOAT_EQ(EnvironmentMap::lobe_exponent(1.0f), 0.0f);
    EXPECT_TRUE(std::isinf(EnvironmentMap::lobe_exponent(0.0f)));
    EXPECT_FLOAT_EQ(EnvironmentMap::level_roughness(EnvironmentMap::kLevels - 1), 1.0f);
}

TEST(EnvironmentMap, ConstantMapStaysConstantAtEveryRoughness) {
    // The lobe is divided by its own discrete integral, so every level of a constant map is that
    // constant up to rounding (double sums, float results: far below 1e-4).
    const Color c{0.3f, 0.6f, 0.9f};
    const Environment environment = map_environment(Image(256, 128, c));
    const EnvironmentMap map(environment);
    for (int k = 1; k < EnvironmentMap::kLevels; ++k)
        for (const Color& texel : map.level(k).pixels) expect_color_near(texel, c, 1e-5f, "level " + std::to_string(k));
    std::mt19937 engine(3);
    std::normal_distribution<float> normal;
    for (float roughness : {0.0f, 0.5f, 1.0f, 0.1f, 0.77f})
        for (int i = 0; i < 200; ++i) {
            const Vec3 d = normalize(Vec3(normal(engine), normal(engine), normal(engine)));
            expect_color_near(map.prefiltered(d, roughness), c, 1e-4f);
        }
}

TEST(EnvironmentMap, BrightSpotSpreadsWithRoughnessAndKeepsItsEnergy) {
    // A disk of radius 6 degrees and radiance 100 at 20 degrees elevation on black.
    const int w = 256, h = 128;
    const Vec3 centre = normalize(Vec3(0.4f, std::tan(radians(20.0f)) * std::sqrt(0.4f * 0.4f + 0.6f * 0.6f), 0.6f));
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Vec3 d = environment_direction({(float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h)});
            if (dot(d, centre) >= std::cos(radians(6.0f))) image.at(x, y) = Color(100.0f);
        }
    const Environment environment = map_environment(image);
    const EnvironmentMap map(environment);
    const double e0 = energy(image);
    ASSERT_GT(e0, 0.0);
    double previous_share = 2.0;
    for (int k = 1; k < EnvironmentMap::kLevels; ++k) {
        const Image& level = map.level(k);
        // The symmetric normalised lobe keeps the total; what is left is the discretisation (the
        // lobe's sum over texels differs a little from row to row) and the 2x2 reductions'
        // clamping of nothing here (256 and 128 halve evenly): within 0.2% (measured: 2e-4).
        EXPECT_NEAR(energy(level) / e0, 1.0, 2e-3) << "level " << k;
        std::printf("level %d (%d x %d): energy ratio %.5f\n", k, level.width, level.height, energy(level) / e0);
        // Ever less of the energy stays within 10 degrees of the spot's centre.
        const double share = energy_within(level, centre, radians(10.0f));
        EXPECT_LT(share, previous_share) << "level " << k;
        previous_share = share;
    }
    EXPECT_LT(previous_share, 0.1);  // roughness 1 spreads it over the hemisphere
    // Looked up: the peak falls and a direction 30 degrees away brightens as roughness grows.
    const Vec3 away = normalize(rotate_about_y(centre, radians(30.0f) / std::cos(radians(20.0f))));
    EXPECT_NEAR(std::acos(dot(away, centre)), radians(30.0f), radians(1.0f));
    float last_peak = 1e9f, last_away = -1.0f;
    for (float roughness : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
        const float peak = map.prefiltered(centre, roughness).x, off = map.prefiltered(away, roughness).x;
        EXPECT_LT(peak, last_peak) << roughness;
        // (Up to the lobe whose width is about 30 degrees; wider ones thin it out again.)
        if (roughness <= 0.75f) {
            EXPECT_GE(off, last_away) << roughness;
        }
        last_peak = peak;
        last_away = off;
    }
    EXPECT_FLOAT_EQ(map.prefiltered(centre, 0.0f).x, 100.0f);
    EXPECT_EQ(map.prefiltered(away, 0.0f).x, 0.0f);
    EXPECT_GT(map.prefiltered(away, 0.5f).x, 0.1f);
}

TEST(EnvironmentMap, PrefilteringA2kMapIsFast) {
    // Once per Rasterizer: a 2048 x 1024 map is prefiltered in well under a second even on a
    // loaded machine (a few tens of milliseconds on one core of a 2020s x86).
    const Environment environment = map_environment(smooth_map(2048, 1024));
    const auto start = std::chrono::steady_clock::now();
    const EnvironmentMap map(environment);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::printf("prefiltering 2048 x 1024: %.1f ms\n", ms);
    EXPECT_LT(ms, 1500.0);
    // The smooth map stays within its range, and the blur of a linear function (in d) keeps its
    // centre value toward the poles' direction only scaled: the mean of 0.5 + 0.3 d over a lobe.
    for (float roughness : {0.3f, 1.0f}) {
        const Color c = map.prefiltered({0, 1, 0}, roughness);
        EXPECT_GT(c.y, 0.5f);
        EXPECT_LE(c.y, 0.8f + 1e-4f);
    }
}

// ---- The lighting model -----------------------------------------------------------------

TEST(EnvironmentReflection, ModesCombineTheLocalColourAndTheEnvironment) {
    // L = emission (0.2, 0.4, 0.6) alone; E = (2, 1, 0.5) from a constant sky; rho = (0.5, 0.25, 1).
    const EnvironmentMap sky(Color(2.0f, 1.0f, 0.5f));
    const LightingModel model({}, no_ambient(), camera_at({0, 0, 5}, {0, 0, 0}), nullptr, &sky);
    Material m = black_material();
    m.emission = {0.2f, 0.4f, 0.6f};
    m.reflectivity = {0.5f, 0.25f, 1.0f};
    const Color L = m.emission, E{2.0f, 1.0f, 0.5f}, w = m.reflectivity;
    const Color one(1.0f);
    struct Case {
        ReflectionMode mode;
        Color expected;
    };
    for (const Case& c : {Case{ReflectionMode::Mix, L * (one - w) + E * w}, Case{ReflectionMode::Add, L + E * w},
                          Case{ReflectionMode::Multiply, L * (one - w) + L * E * w}}) {
        m.reflection_mode = c.mode;
        const LightingTerms t = model.evaluate({0, 0, 0}, {0, 0, 1}, m);
        expect_color_near(t.sum(), c.expected, 1e-6f);
        expect_color_near(model.shade({0, 0, 0}, {0, 0, 1}, m), c.expected, 1e-6f);
        // The terms add up: the local part as weighted, and the reflection.
        const Color keep = c.mode == ReflectionMode::Add ? one : one - w;
        expect_color_near(t.emission, L * keep, 1e-6f);
        expect_color_near(t.reflection, c.mode == ReflectionMode::Multiply ? L * E * w : E * w, 1e-6f);
    }
    // Without an environment the material is its local colour.
    const LightingModel plain({}, no_ambient(), camera_at({0, 0, 5}, {0, 0, 0}));
    EXPECT_EQ(plain.evaluate({0, 0, 0}, {0, 0, 1}, m).sum(), L);
}

TEST(EnvironmentReflection, FresnelIsF0AtNormalIncidenceAndRisesToOneAtGrazing) {
    const EnvironmentMap sky(Color(1.0f));
    const LightingModel model({}, no_ambient(), camera_at({0, 0, 5}, {0, 0, 0}), nullptr, &sky);
    Material m = black_material();
    m.reflectivity = {0.25f, 0.04f, 0.9f};
    m.fresnel = true;
    // The eye is along +z from the origin: a normal tilted by a from +z has n.v = cos a.
    const Color at_normal = model.evaluate({0, 0, 0}, {0, 0, 1}, m).sum();
    expect_color_near(at_normal, m.reflectivity, 1e-6f);
    Color last = at_normal;
    for (float degrees : {30.0f, 60.0f, 80.0f, 89.0f, 90.0f}) {
        const float a = radians(degrees);
        const Color c = model.evaluate({0, 0, 0}, {std::sin(a), 0, std::cos(a)}, m).sum();
        // Schlick: F0 + (1 - F0) (1 - cos a)^5.
        const float s = std::pow(1.0f - std::max(0.0f, std::cos(a)), 5.0f);
        expect_color_near(c, m.reflectivity + (Color(1.0f) - m.reflectivity) * s, 1e-5f, std::to_string(degrees));
        EXPECT_GT(c.y, last.y);
        last = c;
    }
    expect_color_near(last, Color(1.0f), 1e-5f);  // grazing: a perfect mirror
}

TEST(EnvironmentReflection, ReflectsAlongTheMirrorDirectionOfTheEyeRay) {
    // A map with distinct colours around: the point (1, 0, 0) seen from (0, 0, 5) with normal
    // n reflects the eye ray d = normalize(p - eye) to d - 2 (d.n) n, whatever local_viewer says.
    const Environment environment = map_environment(smooth_map(64, 32));
    const EnvironmentMap map(environment);
    Material m = black_material();
    m.reflectivity = Color(1.0f);
    const Vec3 p{1, 0, 0}, eye{0, 0, 5};
    for (bool local_viewer : {true, false}) {
        ShadingSettings settings = no_ambient();
        settings.local_viewer = local_viewer;
        const LightingModel model({}, settings, camera_at(eye, {0, 0, 0}), nullptr, &map);
        for (const Vec3& n : {Vec3(0, 0, 1), normalize(Vec3(1, 0, 1)), normalize(Vec3(0.2f, 0.7f, 0.5f))}) {
            const Vec3 d = normalize(p - eye);
            const Vec3 r = d - n * (2.0f * dot(d, n));
            expect_color_near(model.evaluate(p, n, m).sum(), map.radiance(r), 1e-5f);
        }
    }
    // Orthographic: the eye ray is the view direction everywhere.
    Camera ortho = camera_at(eye, {0, 0, 0});
    ortho.projection = Projection::Orthographic;
    const LightingModel model({}, no_ambient(), ortho, nullptr, &map);
    const Vec3 n = normalize(Vec3(1, 0, 1));
    const Vec3 d{0, 0, -1};
    expect_color_near(model.evaluate(p, n, m).sum(), map.radiance(d - n * (2.0f * dot(d, n))), 1e-5f);
    // Rough: the prefiltered map at the material's roughness.
    m.reflection_roughness = 0.6f;
    expect_color_near(model.evaluate(p, n, m).sum(), map.prefiltered(d - n * (2.0f * dot(d, n)), 0.6f), 1e-5f);
}

TEST(EnvironmentReflection, MirrorWithoutReflectivityReflectsWithItsSpecularColour) {
    const EnvironmentMap sky(Color(0.5f, 1.0f, 2.0f));
    const LightingModel model({}, no_ambient(), camera_at({0, 0, 5}, {0, 0, 0}), nullptr, &sky);
    Material mirror = black_material();
    mirror.bsdf = ScatteringModel::Mirror;
    mirror.specular = {0.9f, 0.5f, 0.25f};
    expect_color_near(model.evaluate({0, 0, 0}, {0, 0, 1}, mirror).sum(), Color(0.45f, 0.5f, 0.5f), 1e-6f);
    // A reflectivity given wins; an auto material with a specular colour reflects nothing.
    mirror.reflectivity = Color(0.5f);
    expect_color_near(model.evaluate({0, 0, 0}, {0, 0, 1}, mirror).sum(), Color(0.25f, 0.5f, 1.0f), 1e-6f);
    Material shiny = black_material();
    shiny.specular = Color(1.0f);
    EXPECT_EQ(model.evaluate({0, 0, 0}, {0, 0, 1}, shiny).sum(), Color(0.0f));
    // A zero normal mirrors nothing.
    mirror.reflectivity = Color(1.0f);
    EXPECT_EQ(model.evaluate({0, 0, 0}, {0, 0, 0}, mirror).sum(), Color(0.0f));
}

TEST(EnvironmentReflection, LanesGiveTheSameBitsAsOnePoint) {
    const Environment environment = map_environment(smooth_map(64, 32), 1.3f, 20.0f);
    const EnvironmentMap map(environment);
    Light light;
    light.type = LightType::Point;
    light.position = {2, 3, 4};
    light.diffuse = light.specular = {1, 0.9f, 0.8f};
    const LightingModel model({light}, no_ambient(), camera_at({0, 1, 5}, {0, 0, 0}), nullptr, &map);
    Material m;
    m.specular = Color(0.5f);
    m.shininess = 20;
    m.reflectivity = {0.3f, 0.5f, 0.7f};
    m.reflection_roughness = 0.4f;
    for (ReflectionMode mode : {ReflectionMode::Mix, ReflectionMode::Add, ReflectionMode::Multiply})
        for (bool fresnel : {false, true}) {
            m.reflection_mode = mode;
            m.fresnel = fresnel;
            Vec3Of<FloatLanes> p{}, n{};
            Vec3 ps[kLanes], ns[kLanes];
            for (int i = 0; i < kLanes; ++i) {
                ps[i] = {0.1f * float(i), -0.2f * float(i), 0.05f * float(i)};
                ns[i] = i == 3 ? Vec3{} : normalize(Vec3(0.3f * float(i) - 1.0f, 0.5f, 1.0f));
                p.x[i] = ps[i].x, p.y[i] = ps[i].y, p.z[i] = ps[i].z;
                n.x[i] = ns[i].x, n.y[i] = ns[i].y, n.z[i] = ns[i].z;
            }
            const LightingTermsOf<FloatLanes> batch = LightingLanes::evaluate(model, p, n, m);
            for (int i = 0; i < kLanes; ++i) {
                const LightingTerms one = model.evaluate(ps[i], ns[i], m), from_batch = lane(batch, i);
                EXPECT_EQ(one.reflection, from_batch.reflection) << i;
                EXPECT_EQ(one.diffuse, from_batch.diffuse) << i;
                EXPECT_EQ(one.sum(), from_batch.sum()) << i;
            }
        }
}

// ---- The rasterizer ---------------------------------------------------------------------

namespace {

// A unit mirror sphere (icosphere, 5 subdivisions) at the origin under a smooth map, seen from
// (0, 0, 4) with Phong shading, one sample per pixel at the pixel centre.
Scene mirror_sphere_scene(int size) {
    Scene scene;
    scene.output.width = scene.output.height = size;
    scene.output.samples = 1;
    scene.camera = camera_at({0, 0, 4}, {0, 0, 0}, 40.0f);
    scene.shading = no_ambient();
    scene.shading.method = ShadingMethod::Phong;
    Material m = black_material();
    m.reflectivity = Color(1.0f);
    scene.materials.push_back(m);
    scene.mesh = make_icosphere(5);
    scene.environment = map_environment(smooth_map(256, 128), 1.0f, 25.0f);
    return scene;
}

// The camera ray through pixel (x + 0.5, y + 0.5), by gluPerspective's and gluLookAt's formulas.
Vec3 pixel_ray(const Camera& c, int size, int x, int y) {
    const Vec3 f = normalize(c.look_at - c.position);
    const Vec3 s = normalize(cross(f, c.up)), u = cross(s, f);
    const float t = std::tan(radians(c.fov_y_degrees) / 2);
    const float ndc_x = (2.0f * (float(x) + 0.5f) / float(size)) - 1.0f;
    const float ndc_y = 1.0f - 2.0f * (float(y) + 0.5f) / float(size);
    return normalize(f + s * (ndc_x * t) + u * (ndc_y * t));
}

}  // namespace

TEST(EnvironmentRaster, MirrorSphereShowsTheMapInTheReflectedDirection) {
    const int size = 96;
    const Scene scene = mirror_sphere_scene(size);
    const Image image = Rasterizer(scene).render({}).color;
    const EnvironmentMap map(*scene.environment);
    int checked = 0;
    float worst = 0;
    float spread_lo = 1e9f, spread_hi = -1e9f;
    for (int y = 8; y < size; y += 7)
        for (int x = 8; x < size; x += 7) {
            // The exact sphere's hit point and normal for the pixel's ray from the eye o.
            const Vec3 o = scene.camera.position, d = pixel_ray(scene.camera, size, x, y);
            const float b = dot(o, d), c = dot(o, o) - 1.0f, disc = b * b - c;
            if (disc <= 0) continue;
            const Vec3 n = o + d * (-b - std::sqrt(disc));  // unit sphere: the normal is the point
            // Away from the silhouette (incidence under 60 degrees), where the tessellation's
            // error stays small: see below.
            if (-dot(d, n) < 0.5f) continue;
            const Vec3 r = d - n * (2.0f * dot(d, n));
            // The mesh's normals are its vertex positions on the unit sphere, so the interpolated
            // normal is the direction of the flat triangle's point, which lies inside the sphere
            // by at most the sagitta 1 - cos(edge / 2) ~ 6e-5 (edges ~1.1 degrees): along a ray at
            // incidence under 60 degrees that turns the normal by < 2e-4 rad (snapping to 1/256
            // pixel adds ~5e-5), the reflection by twice that; the map changes by at most 0.3 per
            // radian: < 2e-4 per channel. 1e-3 leaves room for float rounding.
            expect_color_near(image.at(x, y), map.radiance(r), 1e-3f, std::to_string(x) + ", " + std::to_string(y));
            const Color error = image.at(x, y) - map.radiance(r);
            worst = std::max({worst, std::abs(error.x), std::abs(error.y), std::abs(error.z)});
            spread_lo = std::min(spread_lo, image.at(x, y).y);
            spread_hi = std::max(spread_hi, image.at(x, y).y);
            ++checked;
        }
    EXPECT_GT(checked, 50);
    std::printf("mirror sphere: %d pixels, largest difference %.2g\n", checked, worst);
    EXPECT_GT(spread_hi - spread_lo, 0.3f);  // the pixels really show different parts of the map
}

TEST(EnvironmentRaster, BackgroundIsTheMapAlongEachPixelsRay) {
    const int size = 64;
    Scene scene = mirror_sphere_scene(size);
    scene.mesh = Mesh();
    scene.output.background = {9, 9, 9};  // not drawn where there is an [environment]
    const Image image = Rasterizer(scene).render({}).color;
    const EnvironmentMap map(*scene.environment);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
            expect_color_near(image.at(x, y), map.radiance(pixel_ray(scene.camera, size, x, y)), 1e-5f,
                              std::to_string(x) + ", " + std::to_string(y));
    // Four samples: the mean of the four rays' lookups; orthographic: the view direction.
    scene.output.samples = 4;
    const Image four = Rasterizer(scene).render({}).color;
    EXPECT_NEAR(four.at(10, 20).x, image.at(10, 20).x, 0.01f);
    EXPECT_NE(four.at(10, 20), image.at(10, 20));
    scene.camera.projection = Projection::Orthographic;
    scene.camera.ortho_height = 3;
    const Image ortho = Rasterizer(scene).render({}).color;
    for (const Color& c : ortho.pixels) expect_color_near(c, map.radiance({0, 0, -1}), 1e-6f);
    // Without an [environment], the constant background as before.
    scene.environment.reset();
    for (const Color& c : Rasterizer(scene).render({}).color.pixels) EXPECT_EQ(c, Color(9.0f));
}

TEST(EnvironmentRaster, SceneWithoutEnvironmentMirrorsTheBackground) {
    // As the path tracer's mirror sees [output] background where there is no [environment].
    Scene scene = mirror_sphere_scene(32);
    scene.environment.reset();
    scene.output.background = {0.25f, 0.5f, 0.75f};
    const Image image = Rasterizer(scene).render({}).color;
    expect_color_near(image.at(16, 16), Color(0.25f, 0.5f, 0.75f), 1e-6f);
}

TEST(EnvironmentRaster, GouraudAndFlatReflectToo) {
    // The reflection is part of the lighting model: at the sphere's centre pixel every method
    // sees nearly the map straight behind the eye (+z, reflected from the front of the sphere).
    for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
        Scene scene = mirror_sphere_scene(33);
        scene.shading.method = method;
        const Image image = Rasterizer(scene).render({}).color;
        const EnvironmentMap map(*scene.environment);
        expect_color_near(image.at(16, 16), map.radiance({0, 0, 1}), 0.02f);
    }
}

// ---- Cube maps --------------------------------------------------------------------------

namespace {

const Color kFaceColours[6] = {{1, 0, 0}, {0, 1, 1}, {0, 1, 0}, {1, 0, 1}, {0, 0, 1}, {1, 1, 0}};

CubeFaces flat_faces(int n) {
    CubeFaces faces;
    for (int i = 0; i < 6; ++i) faces[size_t(i)] = Image(n, n, kFaceColours[i]);
    return faces;
}

}  // namespace

TEST(CubeMap, FaceSelectionIsOpenGLsTable) {
    // GL 4.6 table 8.19 at the centre of each face and at a point off-centre.
    struct Case {
        Vec3 d;
        CubeFace face;
        float s, t;
    };
    for (const Case& c : {Case{{1, 0, 0}, CubeFace::PositiveX, 0.5f, 0.5f}, Case{{1, 0.5f, 0.25f}, CubeFace::PositiveX, 0.375f, 0.25f},
                          Case{{-1, 0.5f, 0.25f}, CubeFace::NegativeX, 0.625f, 0.25f},
                          Case{{0.25f, 1, 0.5f}, CubeFace::PositiveY, 0.625f, 0.75f},
                          Case{{0.25f, -1, 0.5f}, CubeFace::NegativeY, 0.625f, 0.25f},
                          Case{{0.25f, 0.5f, 1}, CubeFace::PositiveZ, 0.625f, 0.25f},
                          Case{{0.25f, 0.5f, -1}, CubeFace::NegativeZ, 0.375f, 0.25f}}) {
        const CubeCoordinate got = cube_coordinate(c.d);
        EXPECT_EQ(got.face, c.face);
        EXPECT_FLOAT_EQ(got.s, c.s);
        EXPECT_FLOAT_EQ(got.t, c.t);
    }
}

TEST(CubeMap, FlatFacesConvertToTheirColoursAlongTheAxes) {
    const Environment environment = map_environment(equirect_from_cube(flat_faces(16)));
    EXPECT_EQ(environment.image.width, 64);
    EXPECT_EQ(environment.image.height, 32);
    const EnvironmentMap map(environment);
    const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int i = 0; i < 6; ++i) {
        expect_color_near(map.radiance(axes[i]), kFaceColours[i], 1e-6f, "face " + std::to_string(i));
        // 30 degrees off the axis is still well inside the face (45 degrees to its edges).
        const Vec3 off = normalize(axes[i] + (i < 2 ? Vec3(0, 0.5f, 0.3f) : Vec3(0.3f, 0, 0.5f)) * 0.7f);
        expect_color_near(map.radiance(off), kFaceColours[i], 1e-6f, "face " + std::to_string(i) + " off-axis");
    }
}

TEST(CubeMap, FacesKeepTheirOrientation) {
    // +x face 16 x 16: its top 4 rows (t < 1/4) and its left 4 columns (s < 1/4) bright, so
    // looking along +x and up (t = 0.1) sees the top, and toward +z (s = (-rz + 1) / 2 = 0.1) the
    // left. The 64 x 32 map's texels (5.6 degrees) around those directions all fall in the bands.
    CubeFaces faces = flat_faces(16);
    for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 4; ++j) {
            faces[0].at(i, j) = Color(5, 5, 5);
            faces[0].at(j, i) = Color(7, 7, 7);
        }
    const Environment environment = map_environment(equirect_from_cube(faces));
    const EnvironmentMap map(environment);
    EXPECT_NEAR(map.radiance(normalize(Vec3(1, 0.8f, 0.0f))).x, 5.0f, 1e-4f);   // up on the +x face
    EXPECT_NEAR(map.radiance(normalize(Vec3(1, 0.0f, 0.8f))).x, 7.0f, 1e-4f);   // toward +z on it
    EXPECT_NEAR(map.radiance(normalize(Vec3(1, -0.8f, 0.0f))).x, 1.0f, 1e-4f);  // the face's own colour below
    EXPECT_NEAR(map.radiance(normalize(Vec3(1, 0.0f, -0.8f))).x, 1.0f, 1e-4f);  // and toward -z
}

TEST(CubeMap, SizeProblemsAreFound) {
    CubeFaces faces = flat_faces(8);
    EXPECT_EQ(cube_faces_problem(faces), "");
    faces[3] = Image(8, 4);
    EXPECT_EQ(cube_faces_problem(faces), "face ny is 8 x 4 pixels; cube faces must be square");
    EXPECT_THROW(equirect_from_cube(faces), std::invalid_argument);
    faces[3] = Image(4, 4);
    EXPECT_EQ(cube_faces_problem(faces), "face ny is 4 x 4 pixels and face px 8 x 8; all six faces must be the same size");
}

namespace {

// Writes six flat PNG faces of the given sizes into dir as px.png ... nz.png.
void write_faces(const std::string& dir, const std::array<int, 6>& widths, const std::array<int, 6>& heights) {
    const char* names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
    for (int i = 0; i < 6; ++i)
        write_image(dir + "/" + names[i] + ".png", Image(widths[size_t(i)], heights[size_t(i)], kFaceColours[i] * 0.5f),
                    OutputEncoding::Linear);
}

// Loads a scene file with the text; the InputError's line and message, or line -1 when it loads.
std::pair<int, std::string> load_error(const std::string& dir, const std::string& text) {
    const std::string path = test::write_file(dir, "scene.toml", text);
    try {
        load_scene(path);
    } catch (const InputError& e) {
        return {e.line(), e.message()};
    }
    return {-1, ""};
}

}  // namespace

TEST(CubeMap, SceneFileLoadsSixFaces) {
    const std::string dir = test::scratch_dir();
    write_faces(dir, {8, 8, 8, 8, 8, 8}, {8, 8, 8, 8, 8, 8});
    const std::string path = test::write_file(dir, "scene.toml",
                                              "[environment]\ncube = [\"px.png\", \"nx.png\", \"py.png\", \"ny.png\", "
                                              "\"pz.png\", \"nz.png\"]\nintensity = 2\n");
    const Scene scene = load_scene(path);
    ASSERT_TRUE(scene.environment && scene.environment->has_image());
    EXPECT_EQ(scene.environment->image.width, 32);
    EXPECT_EQ(scene.environment->image.height, 16);
    // 8-bit faces are decoded as sRGB; written linear, 0.5 encodes as 128: srgb_to_linear(128/255).
    const float half = srgb_to_linear(128.0f / 255.0f);
    const EnvironmentMap map(*scene.environment);
    expect_color_near(map.radiance({0, 0, -1}), kFaceColours[5] * (2 * half), 1e-5f);
    // The path tracer's sky is the same map.
    expect_color_near(trace::EnvironmentLight(*scene.environment).radiance({0, 1, 0}), kFaceColours[2] * (2 * half), 1e-5f);
}

TEST(CubeMap, SceneFileErrorsNameTheLine) {
    const std::string dir = test::scratch_dir();
    write_faces(dir, {8, 8, 8, 8, 8, 8}, {8, 8, 8, 8, 8, 8});
    write_image(dir + "/small.png", Image(4, 4), OutputEncoding::Linear);
    write_image(dir + "/wide.png", Image(8, 4), OutputEncoding::Linear);
    auto contains = [](const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; };
    {
        auto [line, message] = load_error(dir, "[environment]\n\ncube = [\"px.png\", \"nx.png\"]\n");
        EXPECT_EQ(line, 3);
        EXPECT_TRUE(contains(message, "'cube' in [environment] must name 6 faces in OpenGL's order px, nx, py, ny, pz, nz (got 2)"))
            << message;
    }
    {
        auto [line, message] = load_error(dir, "[environment]\ncube = [\"px.png\", \"nx.png\", \"py.png\",\n"
                                               "  \"small.png\", \"pz.png\", \"nz.png\"]\n");
        EXPECT_EQ(line, 3);
        EXPECT_TRUE(contains(message, "face ny is 4 x 4 pixels and face px 8 x 8; all six faces must be the same size"))
            << message;
    }
    {
        auto [line, message] = load_error(dir, "[environment]\ncube = [\"px.png\", \"nx.png\", \"py.png\", \"ny.png\",\n"
                                               "\n\"wide.png\", \"nz.png\"]\n");
        EXPECT_EQ(line, 4);
        EXPECT_TRUE(contains(message, "face pz is 8 x 4 pixels; cube faces must be square")) << message;
    }
    {
        auto [line, message] = load_error(dir, "[environment]\ncube = [\"px.png\", \"nx.png\", \"py.png\", \"ny.png\", "
                                               "\"pz.png\", \"gone.png\"]\n");
        EXPECT_EQ(line, 2);
        EXPECT_TRUE(contains(message, "cannot open cube face nz 'gone.png'")) << message;
    }
    {
        auto [line, message] = load_error(dir, "[environment]\ncube = \"px.png\"\n");
        EXPECT_EQ(line, 2);
        EXPECT_TRUE(contains(message, "must be an array of 6 image files")) << message;
    }
    {
        auto [line, message] = load_error(dir, "[environment]\nimage = \"px.png\"\n"
                                               "cube = [\"px.png\", \"nx.png\", \"py.png\", \"ny.png\", \"pz.png\", \"nz.png\"]\n");
        EXPECT_EQ(line, 3);
        EXPECT_TRUE(contains(message, "[environment] takes either 'image' or 'cube', not both")) << message;
    }
}

// ---- Scene and MTL keys -----------------------------------------------------------------

TEST(EnvironmentKeys, MaterialReflectionKeysAreRead) {
    const std::string dir = test::scratch_dir();
    const std::string path = test::write_file(dir, "scene.toml",
                                              "[[material]]\nname = \"a\"\nreflectivity = [0.5, 0.25, 1]\nfresnel = true\n"
                                              "reflection_roughness = 0.3\nreflection_mode = \"multiply\"\n"
                                              "[[material]]\nname = \"b\"\n"
                                              "reflectivity = { texture = \"checker\", scale = 2, a = [1, 1, 1], b = [0, 0, 0] }\n");
    const Scene scene = load_scene(path);
    ASSERT_GE(scene.materials.size(), 2u);
    const Material& a = scene.materials[0];
    EXPECT_EQ(a.reflectivity, Color(0.5f, 0.25f, 1.0f));
    EXPECT_TRUE(a.fresnel);
    EXPECT_FLOAT_EQ(a.reflection_roughness, 0.3f);
    EXPECT_EQ(a.reflection_mode, ReflectionMode::Multiply);
    const Material& b = scene.materials[1];
    ASSERT_TRUE(b.textures.reflectivity);
    // material_at puts the node's value in place of the constant.
    Color seen[2];
    for (int i = 0; i < 2; ++i) {
        ShadingPoint point;
        point.lookup.uv = {0.1f + 0.5f * float(i), 0.1f};
        seen[i] = material_at(b, point).reflectivity;
    }
    EXPECT_NE(seen[0], seen[1]);
    EXPECT_TRUE(seen[0] == Color(1.0f) || seen[0] == Color(0.0f));

    auto [line, message] = load_error(dir, "[[material]]\nname = \"a\"\n\nreflectivity = [1.5, 0, 0]\n");
    EXPECT_EQ(line, 4);
    EXPECT_NE(message.find("'reflectivity' in [[material]] components must be"), std::string::npos) << message;
    auto [line2, message2] = load_error(dir, "[[material]]\nname = \"a\"\nreflection_mode = \"mixx\"\n");
    EXPECT_EQ(line2, 3);
    EXPECT_NE(message2.find("did you mean \"mix\"?"), std::string::npos) << message2;
    auto [line3, message3] = load_error(dir, "[[material]]\nname = \"a\"\nreflection_roughness = 2\n");
    EXPECT_EQ(line3, 3);
}

TEST(EnvironmentKeys, MtlIllum3ReflectsWithKsAdded) {
    const std::string dir = test::scratch_dir();
    test::write_file(dir, "m.mtl",
                     "newmtl shiny\nKd 0.2 0.2 0.2\nKs 0.5 0.4 0.3\nillum 3\n"
                     "newmtl plain\nKd 0.2 0.2 0.2\nKs 0.5 0.4 0.3\nillum 2\n");
    const std::string obj = test::write_file(dir, "m.obj",
                                             "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                             "usemtl shiny\nf 1 2 3\nusemtl plain\nf 2 4 3\n");
    const ObjModel model = load_obj(obj);
    ASSERT_EQ(model.materials.size(), 2u);
    EXPECT_EQ(model.materials[0].reflectivity, Color(0.5f, 0.4f, 0.3f));
    EXPECT_EQ(model.materials[0].reflection_mode, ReflectionMode::Add);
    EXPECT_EQ(model.materials[1].reflectivity, Color(0.0f));
    EXPECT_EQ(model.materials[1].reflection_mode, ReflectionMode::Mix);
}
