// Shadow maps (raster/shadow_maps.h): a shadowed pixel keeps exactly the ambient term, shadows fall
// where the geometry puts them, percentage-closer filtering widens edges as documented, lit convex
// surfaces do not shadow themselves, point lights shadow in every direction, and a direct-light
// trace of a shadowed scene equals the raster image (divided by pi) away from shadow edges.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "raster/rasterizer.h"
#include "raster/shadow_maps.h"
#include "scene/scene_loader.h"
#include "test_support.h"
#include "trace/path_tracer.h"

namespace senca {
namespace {

// A 4 x 4 floor seen from straight above (orthographic, 16 pixels per world unit, image up = -z)
// with a cube of half-side 0.375 floating at height 1 over the origin. Pixel (px, py) sees the
// floor point x = (px + 0.5) / 16 - 2, z = (py + 0.5) / 16 - 2.
std::string floor_and_cube(const std::string& light, const std::string& method = "phong",
                           const std::string& shadows = "") {
    return "[output]\nwidth = 64\nheight = 64\nencoding = \"linear\"\nsamples = 1\n"
           "[camera]\nprojection = \"orthographic\"\nposition = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, -1]\n"
           "height = 4\nnear = 0.1\nfar = 20\n"
           "[shading]\nmethod = \"" + method + "\"\nglobal_ambient = [0.1, 0.1, 0.1]\nclamp = false\n" +
           shadows + "\n" + light +
           "\n[[material]]\nname = \"floor\"\nambient = [0.5, 0.4, 0.3]\ndiffuse = [0.8, 0.7, 0.6]\n"
           "specular = [0.3, 0.3, 0.3]\nshininess = 20\nemission = [0.01, 0.02, 0.03]\n"
           "[[object]]\nmesh = \"plane\"\ndivisions = 16\nscale = 2\nmaterial = \"floor\"\n"
           "[[object]]\nmesh = \"cube\"\nscale = 0.375\ntranslate = [0, 1, 0]\nmaterial = \"floor\"\n";
}

// Lights whose shadow of the cube covers the floor around (1, 0, 0), out of the cube's own view.
const std::string kSun = "[[light]]\ntype = \"directional\"\ndirection = [1, -1, 0]\nambient = [0.2, 0.1, 0.05]\n";
const std::string kBulb = "[[light]]\ntype = \"point\"\nposition = [-2, 3, 0]\nambient = [0.2, 0.1, 0.05]\n"
                          "attenuation = [1, 0, 0.05]\n";
const std::string kSpot = "[[light]]\ntype = \"spot\"\nposition = [-2, 3, 0]\ndirection = [3, -3, 0]\ncutoff = 40\n"
                          "exponent = 2\nambient = [0.2, 0.1, 0.05]\n";

Scene scene_from(const std::string& text, const std::string& name = "scene.toml") {
    return load_scene(test::write_file(test::scratch_dir(), name, text));
}

RenderOutput render_with_passes(const Scene& scene) {
    RenderOptions options;
    options.passes = true;
    return Rasterizer(scene).render(options);
}

Scene without_shadows(Scene scene) {
    scene.shadows.enabled = false;
    return scene;
}

TEST(ShadowMaps, ShadowedPixelReceivesExactlyTheAmbientTerm) {
    for (const std::string& light : {kSun, kBulb, kSpot})
        for (const std::string method : {"phong", "gouraud", "flat"}) {
            SCOPED_TRACE(method + " " + light);
            const Scene scene = scene_from(floor_and_cube(light, method));
            const RenderOutput shadowed = render_with_passes(scene);
            const RenderOutput lit = render_with_passes(without_shadows(scene));
            // (48, 32) sees the floor at (1.03, 0, 0.03), deep in the cube's shadow for every light.
            const int x = 48, y = 32;
            for (int c = 0; c < 3; ++c) {
                ASSERT_GT(lit.diffuse.at(x, y)[c], 0.05f) << "the light reaches the point when nothing blocks it";
                EXPECT_EQ(shadowed.diffuse.at(x, y)[c], 0.0f);
                EXPECT_EQ(shadowed.specular.at(x, y)[c], 0.0f);
                // The ambient terms (global and the light's own) and emission are the unshadowed ones, exactly.
                EXPECT_EQ(shadowed.ambient.at(x, y)[c], lit.ambient.at(x, y)[c]);
                EXPECT_EQ(shadowed.emission.at(x, y)[c], lit.emission.at(x, y)[c]);
                // The pixel is their sum (to the rounding of a sum taken in another order).
                EXPECT_FLOAT_EQ(shadowed.color.at(x, y)[c], lit.ambient.at(x, y)[c] + lit.emission.at(x, y)[c]);
            }
            // A point outside every shadow is lit exactly as without shadow maps: (16, 32) sees (-0.97, 0, 0.03).
            for (int c = 0; c < 3; ++c) EXPECT_EQ(shadowed.color.at(16, 32)[c], lit.color.at(16, 32)[c]);
        }
}

TEST(ShadowMaps, ShadowFallsWhereTheCubeProjects) {
    // Light along (1, -1, 0): the cube [-0.375, 0.375] x [0.625, 1.375] x [-0.375, 0.375] shadows
    // x in [0.25, 1.75], z in [-0.375, 0.375]. Pixel centres lie 1/32 world unit (about 15 map
    // texels, far beyond the filter's 2 and the offsets' 3.5) from those edges.
    const Scene scene = scene_from(floor_and_cube(kSun));
    const Image image = render_with_passes(scene).diffuse;
    auto in_shadow = [&](int x, int y) { return image.at(x, y).x == 0.0f; };
    EXPECT_TRUE(in_shadow(59, 32));   // x = 1.72
    EXPECT_FALSE(in_shadow(60, 32));  // x = 1.78
    EXPECT_TRUE(in_shadow(48, 26));   // z = -0.34
    EXPECT_FALSE(in_shadow(48, 25));  // z = -0.41
    EXPECT_TRUE(in_shadow(48, 37));   // z = 0.34
    EXPECT_FALSE(in_shadow(48, 38));  // z = 0.41
    // The shadow's visible part, in pixels: columns 38..59 (the cube's top hides columns 26..37 and
    // is itself lit) by rows 26..37.
    int shadowed = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 38; x < 64; ++x) shadowed += in_shadow(x, y);
    EXPECT_EQ(shadowed, (60 - 38) * (38 - 26));

    // The point light at L = (-2, 3, 0) magnifies the shadow. Floor point P = (1.03, 0, z) is in it
    // when P + s (L - P) meets the cube: y = 3 s in [0.625, 1.375] and x = 1.03 - 3.03 s in
    // [-0.375, 0.375] give s in [0.217, 0.458]; there |z| (1 - s) <= 0.375 for some s while
    // |z| <= 0.375 / (1 - 0.458) = 0.692. Rows 41 (z = 0.59) and 44 (z = 0.78) lie 0.1 world units
    // (about 12 cube-map texels) to either side.
    const Image bulb = render_with_passes(scene_from(floor_and_cube(kBulb))).diffuse;
    EXPECT_EQ(bulb.at(48, 41).x, 0.0f);
    EXPECT_GT(bulb.at(48, 44).x, 0.0f);
    EXPECT_EQ(bulb.at(48, 22).x, 0.0f);  // z = -0.59, the mirror image
    EXPECT_GT(bulb.at(48, 19).x, 0.0f);  // z = -0.78
}

TEST(ShadowMaps, PercentageCloserFilterWidthFollowsTheSetting) {
    for (int filter : {0, 1, 3, 5}) {
        SCOPED_TRACE("filter " + std::to_string(filter));
        // A normal offset past the filter's reach keeps the floor, lit at 45 degrees, from shadowing
        // itself (shadow_maps.h): (filter + 1) / 2 + 1 texels.
        const std::string settings = "[shadows]\nfilter = " + std::to_string(filter) + "\nresolution = 256\nnormal_offset = " +
                                     std::to_string(0.5 * (filter + 1) + 1) + "\n";
        const Scene scene = scene_from(floor_and_cube(kSun, "phong", settings));
        ShadowMaps maps;
        maps.build(scene, scene.mesh.positions, scene.mesh.indices);
        const ShadowMaps::View& view = maps.views(0).at(0);
        const float texel = 2 * view.half_extent / float(view.size);
        // Along the floor across the shadow's far edge at x = 1.75: visibility rises from 0 to 1,
        // never falling, over at most filter + 1 texels (the tent's support) plus one for where
        // the edge falls within a texel. A step along the floor's x moves cos 45 as far on the map.
        float previous = -1, first_partial = 1e9f, last_partial = -1e9f;
        for (int i = 0; i <= 800; ++i) {
            const float x = 1.55f + 0.4f * float(i) / 800;
            const float v = maps.visibility(0, {x, 0, 0}, {0, 1, 0});
            EXPECT_GE(v, previous - 1e-6f) << "x " << x;
            previous = v;
            if (filter == 0) {
                EXPECT_TRUE(v == 0.0f || v == 1.0f) << "filter 0 compares one texel";
            }
            if (v > 0.0f && v < 1.0f) {
                first_partial = std::min(first_partial, x);
                last_partial = std::max(last_partial, x);
            }
        }
        EXPECT_EQ(maps.visibility(0, {1.55f, 0, 0}, {0, 1, 0}), 0.0f);
        EXPECT_EQ(maps.visibility(0, {1.95f, 0, 0}, {0, 1, 0}), 1.0f);
        if (filter > 0) {
            const float width = (last_partial - first_partial) * std::sqrt(0.5f) / texel;
            EXPECT_LE(width, float(filter + 2));
            EXPECT_GE(width, float(filter - 1));
        }
    }
}

TEST(ShadowMaps, LitConvexSurfacesDoNotShadowThemselves) {
    // A sphere alone, and a floor lit 80 degrees from its normal: any difference between the images
    // with and without shadow maps would be self-shadowing ("acne"), which the default normal
    // offset and bias must prevent, to the last 8-bit code (the comparison is exact). The sphere is
    // finely tessellated (20,480 triangles): a coarse one really does shadow itself in a thin band at
    // its terminator, where its facets face away from the light (shadow_maps.h).
    const std::string sphere =
        "[output]\nwidth = 200\nheight = 200\nencoding = \"linear\"\n[camera]\nposition = [0, 0, 4]\nfov_y = 40\n"
        "[shading]\nmethod = \"phong\"\n[[light]]\ntype = \"directional\"\ndirection = [-0.3, -0.4, -1]\n"
        "[[material]]\nname = \"m\"\ndiffuse = [0.8, 0.6, 0.4]\nspecular = [0.4, 0.4, 0.4]\nshininess = 30\n"
        "[[object]]\nmesh = \"sphere\"\nsubdivisions = 5\nmaterial = \"m\"\n";
    const float grazing = radians(80.0f);
    const std::string floor =
        "[output]\nwidth = 200\nheight = 200\nencoding = \"linear\"\n[camera]\nposition = [0, 3, 3]\nfov_y = 50\n"
        "[shading]\nmethod = \"phong\"\n[[light]]\ntype = \"directional\"\ndirection = [" +
        std::to_string(std::sin(grazing)) + ", " + std::to_string(-std::cos(grazing)) +
        ", 0]\n[[object]]\nmesh = \"plane\"\nscale = 3\n";
    for (const std::string* text : {&sphere, &floor}) {
        const Scene scene = scene_from(*text);
        const Image with = Rasterizer(scene).render({}).color;
        const Image without = Rasterizer(without_shadows(scene)).render({}).color;
        int differing = 0;
        for (int y = 0; y < with.height; ++y)
            for (int x = 0; x < with.width; ++x)
                for (int c = 0; c < 3; ++c)
                    differing += std::lround(with.at(x, y)[c] * 255) != std::lround(without.at(x, y)[c] * 255);
        EXPECT_EQ(differing, 0) << (text == &sphere ? "sphere" : "floor");
    }
}

TEST(ShadowMaps, PointLightShadowsInEveryDirection) {
    // A point light at the origin; small cubes at distance 1 along each axis and one on the edge
    // between the +x and +y faces of the cube map. Points at distance 2 behind each are in shadow,
    // points between them are lit.
    std::string text = "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\n";
    const Vec3 blockers[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0.7071f, 0.7071f, 0}};
    for (const Vec3& b : blockers)
        text += "[[object]]\nmesh = \"cube\"\nscale = 0.1\ntranslate = [" + std::to_string(b.x) + ", " +
                std::to_string(b.y) + ", " + std::to_string(b.z) + "]\n";
    const Scene scene = scene_from(text);
    ShadowMaps maps;
    maps.build(scene, scene.mesh.positions, scene.mesh.indices);
    ASSERT_EQ(maps.views(0).size(), 6u);
    for (const Vec3& b : blockers) {
        const Vec3 behind = normalize(b) * 2.0f;
        EXPECT_EQ(maps.visibility(0, behind, -normalize(b)), 0.0f) << behind.x << " " << behind.y << " " << behind.z;
        // Well off the blocker's shadow: the cube reaches 8 degrees from its centre; this is 16 or more aside.
        const Vec3 aside = normalize(normalize(b) + Vec3{0.5f * (b.x == 0), 0.5f * (b.x != 0), 0}) * 2.0f;
        EXPECT_EQ(maps.visibility(0, aside, -normalize(aside)), 1.0f) << aside.x << " " << aside.y << " " << aside.z;
    }
    // Across the seam of the +x and +y faces the shadow is one: both sides of the diagonal.
    for (float t : {-0.03f, -0.01f, 0.01f, 0.03f}) {
        const Vec3 p = normalize(Vec3{0.7071f + t, 0.7071f - t, 0}) * 2.0f;
        EXPECT_EQ(maps.visibility(0, p, -normalize(p)), 0.0f) << t;
    }
}

TEST(ShadowMaps, MapsDoNotDependOnTheThreadCount) {
    const Scene scene = scene_from(floor_and_cube(kBulb + kSpot + kSun));
    ShadowMaps one, two;
    tbb::task_arena(1).execute([&] { one.build(scene, scene.mesh.positions, scene.mesh.indices); });
    tbb::task_arena(2).execute([&] { two.build(scene, scene.mesh.positions, scene.mesh.indices); });
    for (size_t light = 0; light < 3; ++light) {
        ASSERT_EQ(one.views(light).size(), two.views(light).size());
        for (size_t v = 0; v < one.views(light).size(); ++v) EXPECT_EQ(one.views(light)[v].depth, two.views(light)[v].depth);
    }
    EXPECT_EQ(one.views(0).size(), 6u);  // the point light: a cube map
    EXPECT_EQ(one.views(1).size(), 1u);  // the 40-degree spot: one perspective map
    EXPECT_EQ(one.views(2).size(), 1u);  // the sun: one orthographic map
}

TEST(ShadowMaps, LightsAndScenesCanTurnThemOff) {
    const Scene off = scene_from(floor_and_cube(kSun, "phong", "[shadows]\nenabled = false\n"));
    const Scene light_off = scene_from(floor_and_cube(kSun + "shadows = false\n"));
    EXPECT_FALSE(off.shadows.enabled);
    EXPECT_FALSE(light_off.lights[0].casts_shadows);
    for (const Scene* scene : {&off, &light_off}) {
        const Image image = render_with_passes(*scene).diffuse;
        EXPECT_GT(image.at(48, 32).x, 0.05f);
    }
}

TEST(ShadowMaps, BadSettingsAreOneLineErrors) {
    auto message_of = [](const std::string& text) {
        try {
            scene_from(text, "bad.toml");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message_of("[shadows]\nresolution = 9000\n").find("bad.toml:2:"), std::string::npos);
    EXPECT_NE(message_of("[shadows]\nfilter = -1\n").find("bad.toml:2:"), std::string::npos);
    EXPECT_NE(message_of("[shadows]\nsoft = true\n").find("unknown key"), std::string::npos);
    EXPECT_NE(message_of("[shadows]\nbias = nan\n").find("bad.toml:2:"), std::string::npos);
    // Eight point lights at 8192 texels: 8 x 6 x 4096^2 floats = 3 GiB, over a 1 GiB memory budget.
    std::string many = "[shadows]\nresolution = 8192\n";
    for (int i = 0; i < 8; ++i) many += "[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\n";
    setenv("SENCA_MEMORY_BUDGET_MIB", "1024", 1);
    const std::string message = message_of(many);
    unsetenv("SENCA_MEMORY_BUDGET_MIB");
    EXPECT_TRUE(message.ends_with("/bad.toml:2: the shadow maps of 8 lights at resolution 8192 would take 3.0 GiB of "
                                  "memory, over the budget of 1.0 GiB (SENCA_MEMORY_BUDGET_MIB); lower [shadows] "
                                  "resolution or set shadows = false on some lights"))
        << message;
}

TEST(ShadowMaps, DirectLightTraceEqualsTheShadowedRasterImageOverPi) {
    // The same shadowed scene by both backends: the tracer's direct light (max_depth 0, shadow
    // rays) times pi is the raster image's diffuse term with shadow maps (material.h says why pi).
    // Compared wherever the 3 x 3 neighbourhood is all in shadow or all lit, and off the cube's
    // outline: at shadow edges the two differ by the filter's blur, which is the approximation.
    std::string text = floor_and_cube(kBulb);
    text.replace(text.find("specular = [0.3, 0.3, 0.3]"), 26, "specular = [0, 0, 0]");
    text.replace(text.find("ambient = [0.5, 0.4, 0.3]"), 25, "ambient = [0, 0, 0]");
    text.replace(text.find("emission = [0.01, 0.02, 0.03]"), 29, "emission = [0, 0, 0]");
    text.replace(text.find("samples = 1"), 11, "samples = 16");
    const Scene scene = scene_from(text);
    const RenderOutput raster = render_with_passes(scene);
    const Image unshadowed = render_with_passes(without_shadows(scene)).diffuse;
    trace::TraceSettings settings;
    settings.samples_per_pixel = 64;
    settings.max_depth = 0;
    const Image traced = trace::PathTracer(scene, settings).render({}).color;
    auto state = [&](int x, int y) {  // 0 shadowed, 2 lit, 1 partial
        const float ratio = raster.diffuse.at(x, y).x / std::max(unshadowed.at(x, y).x, 1e-6f);
        return ratio < 1e-6f ? 0 : (ratio > 1 - 1e-6f ? 2 : 1);
    };
    int compared = 0, shadowed = 0;
    for (int y = 1; y < 63; ++y)
        for (int x = 1; x < 63; ++x) {
            bool uniform = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    uniform = uniform && state(x + dx, y + dy) == state(x, y) && state(x, y) != 1;
                    // Off the cube's outline: the floor and the cube top differ by far more than 20 %.
                    const float a = unshadowed.at(x + dx, y + dy).x, b = unshadowed.at(x, y).x;
                    uniform = uniform && std::fabs(a - b) <= 0.2f * std::max(a, b);
                }
            if (!uniform) continue;
            ++compared;
            shadowed += state(x, y) == 0;
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(traced.at(x, y)[c] * kPi, raster.color.at(x, y)[c], 0.01f * raster.color.at(x, y)[c] + 1e-4f)
                    << x << "," << y;
        }
    EXPECT_GT(compared, 64 * 64 * 3 / 4);
    EXPECT_GT(shadowed, 150);  // the umbra is part of the comparison
}

}  // namespace
}  // namespace senca
