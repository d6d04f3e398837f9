// The scan-conversion renderer on hand-built scenes whose images can be computed exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "raster/rasterizer.h"
#include "scene/primitives.h"
#include "scene/scene_loader.h"
#include "shading/lighting.h"
#include "shading/surface.h"
#include "test_support.h"
#include "texture/node.h"

using namespace senca;

namespace {

// A scene with one material, a camera at the origin looking down -z (fov 90), no lights.
Scene empty_scene(int width, int height) {
    Scene scene;
    scene.output.width = width;
    scene.output.height = height;
    scene.output.background = {0, 0, 0};
    scene.camera.position = {0, 0, 0};
    scene.camera.look_at = {0, 0, -1};
    scene.camera.fov_y_degrees = 90;
    scene.camera.near = 0.1f;
    scene.camera.far = 100;
    scene.shading.global_ambient = {0, 0, 0};
    Material m;
    m.ambient = m.diffuse = m.specular = {0, 0, 0};
    m.emission = {0, 0, 0};
    scene.materials.push_back(m);
    return scene;
}

void add_triangle(Mesh& mesh, Vec3 a, Vec3 b, Vec3 c, Vec3 na, Vec3 nb, Vec3 nc, uint32_t material = 0) {
    uint32_t base = uint32_t(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), {a, b, c});
    mesh.normals.insert(mesh.normals.end(), {na, nb, nc});
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2});
    mesh.material_ids.push_back(material);
}

// A directional light along -z and a purely diffuse white material: a vertex's Gouraud
// colour is exactly max(0, n.z), so normals encode the colours we want at vertices.
void light_by_normal_z(Scene& scene) {
    Light light;
    light.type = LightType::Directional;
    light.direction = {0, 0, -1};
    light.diffuse = {1, 1, 1};
    light.specular = {0, 0, 0};
    scene.lights = {light};
    scene.materials[0].diffuse = {1, 1, 1};
}

Vec3 normal_for(float value) { return {std::sqrt(1 - value * value), 0, value}; }

RenderOutput render(const Scene& scene, int threads = 0, bool passes = false) {
    Rasterizer r(scene);
    RenderOptions options;
    options.threads = threads;
    options.passes = passes;
    return r.render(options);
}

}  // namespace

TEST(Rasterizer, EmptySceneIsBackground) {
    Scene scene = empty_scene(17, 9);
    scene.output.background = {0.25f, 0.5f, 1.0f};
    Image image = render(scene).color;
    for (const Color& c : image.pixels) EXPECT_EQ(c, Color(0.25f, 0.5f, 1.0f));
}

TEST(Rasterizer, ScreenFillingQuadCoversEveryPixelOnce) {
    // A quad exactly filling the view at z = -1 (fov 90, square image) in two triangles;
    // emission only, so each pixel is exactly the emission colour.
    Scene scene = empty_scene(64, 64);
    scene.materials[0].emission = {0.5f, 0.25f, 0.125f};
    Vec3 n{0, 0, 1};
    add_triangle(scene.mesh, {-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, n, n, n);
    add_triangle(scene.mesh, {-1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, n, n, n);
    scene.shading.method = ShadingMethod::Flat;
    Image image = render(scene).color;
    for (const Color& c : image.pixels) ASSERT_EQ(c, Color(0.5f, 0.25f, 0.125f));
}

TEST(Rasterizer, PerspectiveCorrectAgainstScreenLinearInterpolation) {
    // A quad receding from z = -1 (left edge, colour 0) to z = -3 (right edge, colour 1),
    // spanning the image horizontally. At screen fraction s across it, screen-linear
    // interpolation gives s (the notes' I_p formula); perspective-correct gives the colour
    // of the world point seen there: (s / w_R) / ((1 - s) / w_L + s / w_R) with w_L = 1, w_R = 3.
    const int w = 128, h = 64;
    Scene scene = empty_scene(w, h);
    scene.camera.fov_y_degrees = 2 * degrees(std::atan(0.5f));  // y in [-0.5, 0.5] at z = -1 fills the height
    light_by_normal_z(scene);
    scene.shading.method = ShadingMethod::Gouraud;
    // Aspect 2: x/|z| in [-1, 1] fills the width.
    Vec3 l_lo{-1, -0.25f, -1}, l_hi{-1, 0.25f, -1}, r_lo{3, -0.75f, -3}, r_hi{3, 0.75f, -3};
    Vec3 n0 = normal_for(0), n1 = normal_for(1);
    add_triangle(scene.mesh, l_lo, r_lo, r_hi, n0, n1, n1);
    add_triangle(scene.mesh, l_lo, r_hi, l_hi, n0, n1, n0);
    for (Interpolation mode : {Interpolation::Perspective, Interpolation::Screen}) {
        scene.shading.interpolation = mode;
        Image image = render(scene).color;
        for (int x = 0; x < w; ++x) {
            float s = (x + 0.5f) / w;
            float expected = mode == Interpolation::Screen ? s : (s / 3) / ((1 - s) + s / 3);
            // Tolerance: vertices snap to 1/256 pixel, which shifts s by at most 1/(256 w).
            EXPECT_NEAR(image.at(x, h / 2).x, expected, 2e-3f) << "x = " << x;
        }
        // At the middle column the two modes differ by a quarter: 0.5 against 0.25.
        float middle = image.at(w / 2, h / 2).x;
        EXPECT_NEAR(middle, mode == Interpolation::Screen ? 0.504f : 0.253f, 0.01f);
    }
}

TEST(Rasterizer, GouraudColourAtAVertexIsTheVertexColour) {
    // A fan of 6 triangles around a vertex exactly at a pixel centre, with colour 0.7 there
    // and 0.1 at the rim: that pixel's colour is the vertex's colour.
    const int size = 33;
    Scene scene = empty_scene(size, size);
    light_by_normal_z(scene);
    scene.shading.method = ShadingMethod::Gouraud;
    // fov 90, z = -1: x_ndc = x. Pixel 16's centre is at ndc 0.
    Vec3 centre{0, 0, -1};
    for (int i = 0; i < 6; ++i) {
        float a0 = i * kPi / 3, a1 = (i + 1) * kPi / 3;
        Vec3 p0{0.8f * std::cos(a0), 0.8f * std::sin(a0), -1}, p1{0.8f * std::cos(a1), 0.8f * std::sin(a1), -1};
        add_triangle(scene.mesh, centre, p0, p1, normal_for(0.7f), normal_for(0.1f), normal_for(0.1f));
    }
    Image image = render(scene).color;
    EXPECT_NEAR(image.at(16, 16).x, 0.7f, 1e-5f);
    // Everywhere else inside, between the two.
    for (int y = 10; y < 23; ++y)
        for (int x = 10; x < 23; ++x) {
            EXPECT_GE(image.at(x, y).x, 0.1f - 1e-5f);
            EXPECT_LE(image.at(x, y).x, 0.7f + 1e-5f);
        }
}

TEST(Rasterizer, FlatCentroidAgainstProvokingVertex) {
    Scene scene = empty_scene(32, 32);
    light_by_normal_z(scene);
    scene.shading.method = ShadingMethod::Flat;
    // Face normal +z (colour 1 at the centroid); the last vertex's normal gives 0.3.
    add_triangle(scene.mesh, {-1, -1, -1}, {1, -1, -1}, {0, 1, -1}, normal_for(0.9f), normal_for(0.6f), normal_for(0.3f));
    scene.shading.flat = FlatSource::Centroid;
    EXPECT_NEAR(render(scene).color.at(16, 16).x, 1.0f, 1e-6f);
    scene.shading.flat = FlatSource::ProvokingVertex;
    EXPECT_NEAR(render(scene).color.at(16, 16).x, 0.3f, 1e-6f);
}

TEST(Rasterizer, TwoSidedLightingAndCulling) {
    // A triangle wound clockwise as seen from the camera: its back faces us.
    Scene scene = empty_scene(32, 32);
    light_by_normal_z(scene);
    scene.shading.method = ShadingMethod::Phong;
    Vec3 away{0, 0, -1};  // its normal points away from the light and the viewer
    add_triangle(scene.mesh, {-1, -1, -1}, {0, 1, -1}, {1, -1, -1}, away, away, away);
    EXPECT_EQ(render(scene).color.at(16, 16).x, 0.0f);  // one-sided: lit from behind, black
    scene.shading.two_sided = true;
    EXPECT_NEAR(render(scene).color.at(16, 16).x, 1.0f, 1e-6f);  // flipped normal faces the light
    scene.materials[0].emission = {0.5f, 0.5f, 0.5f};
    scene.shading.cull = Culling::Back;
    EXPECT_EQ(render(scene).color.at(16, 16).x, 0.0f);  // culled: background
    scene.shading.cull = Culling::Front;
    EXPECT_GT(render(scene).color.at(16, 16).x, 0.5f);
}

TEST(Rasterizer, DepthTestKeepsTheNearestSurface) {
    Scene scene = empty_scene(16, 16);
    scene.materials.push_back(scene.materials[0]);
    scene.materials[0].emission = {1, 0, 0};
    scene.materials[1].emission = {0, 1, 0};
    Vec3 n{0, 0, 1};
    // Green at z = -2 drawn first, red at z = -3 drawn second: green stays in front.
    add_triangle(scene.mesh, {-4, -4, -2}, {4, -4, -2}, {0, 4, -2}, n, n, n, 1);
    add_triangle(scene.mesh, {-6, -6, -3}, {6, -6, -3}, {0, 6, -3}, n, n, n, 0);
    EXPECT_EQ(render(scene).color.at(8, 8), Color(0, 1, 0));
}

TEST(Rasterizer, GroundPlaneCrossingTheCameraPlaneHasNoArtefacts) {
    // A huge floor at y = -1 reaching behind the camera: its triangles cross the plane
    // z = 0 of the eye. After near clipping, exactly the pixels below the horizon are
    // drawn (the horizon is the middle row for a level camera), none above.
    const int size = 64;
    Scene scene = empty_scene(size, size);
    scene.materials[0].emission = {1, 1, 1};
    scene.camera.far = 1000;
    Vec3 up{0, 1, 0};
    add_triangle(scene.mesh, {-50, -1, 50}, {50, -1, 50}, {50, -1, -500}, up, up, up);
    add_triangle(scene.mesh, {-50, -1, 50}, {50, -1, -500}, {-50, -1, -500}, up, up, up);
    Image image = render(scene).color;
    for (int y = 0; y < size / 2; ++y)
        for (int x = 0; x < size; ++x) ASSERT_EQ(image.at(x, y).x, 0.0f) << x << "," << y;
    // Rows well below the horizon are fully covered (the floor ends at z = -500, far away).
    for (int y = size / 2 + 2; y < size; ++y)
        for (int x = 0; x < size; ++x) ASSERT_EQ(image.at(x, y).x, 1.0f) << x << "," << y;
}

TEST(Rasterizer, FarPlaneClipsWhatLiesBeyond) {
    Scene scene = empty_scene(16, 16);
    scene.materials[0].emission = {1, 1, 1};
    scene.camera.far = 10;
    Vec3 n{0, 0, 1};
    add_triangle(scene.mesh, {-40, -40, -20}, {40, -40, -20}, {0, 40, -20}, n, n, n);
    for (const Color& c : render(scene).color.pixels) ASSERT_EQ(c.x, 0.0f);
}

TEST(Rasterizer, SameImageForAnyThreadCount) {
    // Many overlapping triangles with Phong shading and four samples.
    Scene scene = empty_scene(200, 150);
    light_by_normal_z(scene);
    scene.output.samples = 4;
    uint32_t seed = 7;
    auto next = [&seed] {
        seed = seed * 1664525u + 1013904223u;
        return (seed >> 8) / float(1 << 24);
    };
    for (int i = 0; i < 3000; ++i) {
        Vec3 c{next() * 4 - 2, next() * 3 - 1.5f, -2 - next() * 3};
        Vec3 a = c + Vec3{next() - 0.5f, next() - 0.5f, next() - 0.5f};
        Vec3 b = c + Vec3{next() - 0.5f, next() - 0.5f, next() - 0.5f};
        add_triangle(scene.mesh, c, a, b, normal_for(next()), normal_for(next()), normal_for(next()));
    }
    Image one = render(scene, 1).color, two = render(scene, 2).color, three = render(scene, 3).color;
    ASSERT_EQ(one.pixels.size(), two.pixels.size());
    EXPECT_TRUE(one.pixels == two.pixels);
    EXPECT_TRUE(one.pixels == three.pixels);
}

namespace {

// A dense sphere (triangles of one to a few pixels) at the origin and a coarse one (triangles
// of several 4x4 blocks) at coarse_centre, seen from (0.3, 0.2, 1.6), lit by normal z.
Scene dense_and_coarse_spheres(Vec3 look_at, Vec3 coarse_centre) {
    Scene scene = empty_scene(160, 120);
    light_by_normal_z(scene);
    scene.camera.position = {0.3f, 0.2f, 1.6f};
    scene.camera.look_at = look_at;
    scene.mesh = make_uv_sphere(180, 90);
    const Mesh coarse = make_uv_sphere(14, 7);
    const uint32_t base = uint32_t(scene.mesh.positions.size());
    for (size_t v = 0; v < coarse.positions.size(); ++v) {
        scene.mesh.positions.push_back(coarse.positions[v] * 0.6f + coarse_centre);
        scene.mesh.normals.push_back(coarse.normals[v]);
    }
    for (uint32_t index : coarse.indices) scene.mesh.indices.push_back(base + index);
    scene.mesh.material_ids.assign(scene.mesh.triangle_count(), 0);
    return scene;
}

// Pixels whose colours differ at all between two images of one size.
size_t differing_pixels(const Image& a, const Image& b) {
    size_t differing = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        const Color &p = a.pixels[i], &q = b.pixels[i];
        differing += p.x != q.x || p.y != q.y || p.z != q.z;
    }
    return differing;
}

size_t lit_pixels(const Image& image) {
    size_t lit = 0;
    for (const Color& c : image.pixels) lit += c.x > 0;
    return lit;
}

}  // namespace

TEST(Rasterizer, BlockPathGivesTheGeneralPathsImage) {
    // A dense sphere (triangles of one to a few pixels, one block each) and a coarse one
    // (triangles of several blocks), across tile edges, rendered with the block path and with
    // every triangle through the general scan: the same samples covered with the same depths,
    // so the same image, bit for bit, for each sample count and shading method. Both faces are
    // drawn (no culling), so the depth test decides between overlapping triangles at every pixel.
    Scene scene = dense_and_coarse_spheres({0, 0, 0}, {-1.1f, 0.4f, -0.3f});
    for (int samples : {1, 4, 16})
        for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
            scene.output.samples = samples;
            scene.shading.method = method;
            Rasterizer r(scene);
            RenderOptions options;
            options.threads = 2;
            Image block = r.render(options).color;
            options.block_path = false;
            Image general = r.render(options).color;
            ASSERT_EQ(block.pixels.size(), general.pixels.size());
            EXPECT_EQ(differing_pixels(block, general), 0u) << samples << " samples, method " << int(method);
            EXPECT_GT(lit_pixels(block), block.pixels.size() / 4);  // the sphere fills a good part of the image
        }
}

TEST(Rasterizer, LaneSetupGivesTheOneByOneRecords) {
    // Setup takes a SIMD register's worth of triangles at once where a group allows it (none
    // needs clipping, all small) and one at a time otherwise: both must make the same records.
    // A dense sphere cut by the image's edges (groups mixing visible triangles, triangles
    // wholly outside a plane and culled ones), a coarse one (triangles too big for lanes),
    // and a floor through the near plane (clipped triangles amid the groups; without it no
    // vertex needs clipping, and setup skips the outcodes), for every culling mode and
    // shading method: the same image, bit for bit, and the same count of triangles reaching
    // the tiles.
    Scene scene = dense_and_coarse_spheres({0.9f, 0.1f, 0}, {1.6f, 0.4f, -0.3f});
    const Scene spheres = scene;
    const Vec3 up{0, 1, 0};
    for (int strip = 0; strip < 8; ++strip) {
        const float x0 = -4.0f + float(strip), x1 = x0 + 1.0f;
        add_triangle(scene.mesh, {x0, -0.8f, -6}, {x0, -0.8f, 6}, {x1, -0.8f, 6}, up, up, up);
        add_triangle(scene.mesh, {x0, -0.8f, -6}, {x1, -0.8f, 6}, {x1, -0.8f, -6}, up, up, up);
    }
    for (bool floor : {true, false})
        for (Culling cull : {Culling::None, Culling::Back, Culling::Front})
            for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
                Scene drawn = floor ? scene : spheres;
                drawn.mesh.material_ids.assign(drawn.mesh.triangle_count(), 0);
                drawn.shading.cull = cull;
                drawn.shading.method = method;
                Rasterizer r(drawn);
                RenderOptions options;
                options.threads = 2;
                const RenderOutput lanes = r.render(options);
                options.lane_setup = false;
                const RenderOutput one_by_one = r.render(options);
                ASSERT_EQ(lanes.color.pixels.size(), one_by_one.color.pixels.size());
                SCOPED_TRACE(::testing::Message()
                             << "floor " << floor << ", cull " << int(cull) << ", method " << int(method));
                EXPECT_EQ(differing_pixels(lanes.color, one_by_one.color), 0u);
                EXPECT_EQ(lanes.stats.screen_triangles, one_by_one.stats.screen_triangles);
                // Not vacuous: thousands of triangles drawn, a good part of the image lit (the
                // outside of the sphere with back faces culled or none, its inside with front faces).
                EXPECT_GT(lanes.stats.screen_triangles, 2000u);
                EXPECT_GT(lit_pixels(lanes.color), lanes.color.pixels.size() / 10);
            }
}

TEST(Rasterizer, DepthTiesAndCutOutsPickTheSameTriangleOnEveryPath) {
    // Two coplanar layers of small triangles on a plane tilted in depth, the second shifted by
    // a fraction of a triangle and of another colour: nearly every covered sample is a depth tie
    // or a near-tie between the layers, which the block path and the general scan must break
    // alike (depth_at's bits, the same on both: no fused multiply-add in one and not the other).
    // A cut-out material that keeps every sample (alpha_cutoff 0, opacity 1) sends the block
    // path's records through the general scan, which takes their vertices from the shade record
    // (the raster record of such a triangle holds its edges instead).
    Scene scene = empty_scene(96, 64);
    scene.materials[0].emission = {1, 0, 0};
    Material green = scene.materials[0];
    green.emission = {0, 1, 0};
    scene.materials.push_back(green);
    const Vec3 n{0, 0, 1};
    auto on_plane = [](float x, float y) { return Vec3{x, y, -3.0f - 0.4f * x + 0.2f * y}; };
    const float size = 0.085f;
    for (uint32_t layer = 0; layer < 2; ++layer) {
        const float shift = float(layer) * 0.013f;
        for (int j = 0; j < 24; ++j)
            for (int i = 0; i < 36; ++i) {
                const float x0 = -1.5f + float(i) * size + shift, y0 = -1.0f + float(j) * size + shift * 0.7f;
                const float x1 = x0 + size, y1 = y0 + size;
                add_triangle(scene.mesh, on_plane(x0, y0), on_plane(x1, y0), on_plane(x1, y1), n, n, n, layer);
                add_triangle(scene.mesh, on_plane(x0, y0), on_plane(x1, y1), on_plane(x0, y1), n, n, n, layer);
            }
    }
    for (int samples : {1, 4, 16}) {
        scene.output.samples = samples;
        scene.materials[0].alpha_cutoff = scene.materials[1].alpha_cutoff = -1.0f;
        RenderOptions options;
        options.threads = 2;
        const Image block = Rasterizer(scene).render(options).color;
        options.block_path = false;
        const Image general = Rasterizer(scene).render(options).color;
        scene.materials[0].alpha_cutoff = scene.materials[1].alpha_cutoff = 0.0f;
        options.block_path = true;
        const Image cut_out = Rasterizer(scene).render(options).color;
        SCOPED_TRACE(::testing::Message() << samples << " samples");
        EXPECT_EQ(differing_pixels(block, general), 0u);
        EXPECT_EQ(differing_pixels(block, cut_out), 0u);
        // Not vacuous: both layers win somewhere.
        size_t red = 0, green_pixels = 0;
        for (const Color& c : block.pixels) red += c.x > 0.5f, green_pixels += c.y > 0.5f;
        EXPECT_GT(red, 50u);
        EXPECT_GT(green_pixels, 50u);
    }
}

TEST(Rasterizer, PassesAddUpToTheImageWithReflectionsAndTheSky) {
    // The environment-reflection scene (mirrors, rough and Fresnel reflections, an "add"
    // mirror, the sky as background; clamp off, no fog): the six pass images add up to the
    // image at every pixel, for every method and sample count.
    Scene scene = load_scene(test::source_dir() + "/scenes/environment-reflection.toml");
    ASSERT_FALSE(scene.shading.clamp);
    ASSERT_EQ(scene.fog.mode, FogMode::None);
    scene.output.width = 160;
    scene.output.height = 60;
    for (int samples : {1, 4})
        for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
            scene.output.samples = samples;
            scene.shading.method = method;
            const RenderOutput out = render(scene, 2, true);
            SCOPED_TRACE(::testing::Message() << samples << " samples, method " << int(method));
            size_t reflecting = 0, sky = 0, worst = 0;
            float worst_error = 0;
            for (size_t i = 0; i < out.color.pixels.size(); ++i) {
                const Color sum = out.ambient.pixels[i] + out.diffuse.pixels[i] + out.specular.pixels[i] +
                                  out.emission.pixels[i] + out.reflection.pixels[i] + out.background.pixels[i];
                const Color& c = out.color.pixels[i];
                for (float d : {sum.x - c.x, sum.y - c.y, sum.z - c.z}) {
                    const float error = std::abs(d) / std::max(1.0f, std::max({c.x, c.y, c.z}));
                    if (error > worst_error) worst_error = error, worst = i;
                }
                reflecting += out.reflection.pixels[i].x > 0.01f;
                sky += out.background.pixels[i].x > 0.01f;
            }
            EXPECT_LT(worst_error, 1e-5f) << "at pixel " << worst;
            // Not vacuous: the spheres mirror the sky, and the sky fills the rest.
            EXPECT_GT(reflecting, out.color.pixels.size() / 20);
            EXPECT_GT(sky, out.color.pixels.size() / 2);
        }
}

TEST(Rasterizer, SupersamplingAveragesCoverage) {
    // Left half white: with 16 samples a pixel cut by a vertical edge through its middle
    // gets the exact fraction of its samples that lie left of the edge.
    const int w = 16, h = 16;
    Scene scene = empty_scene(w, h);
    scene.materials[0].emission = {1, 1, 1};
    scene.output.samples = 16;
    Vec3 n{0, 0, 1};
    // x_ndc = 1/16 is at pixel 8.5: the edge halves pixel column 8.
    float edge = 1.0f / 16;
    add_triangle(scene.mesh, {-1, -1, -1}, {edge, -1, -1}, {edge, 1, -1}, n, n, n);
    add_triangle(scene.mesh, {-1, -1, -1}, {edge, 1, -1}, {-1, 1, -1}, n, n, n);
    Image image = render(scene).color;
    EXPECT_EQ(image.at(7, 5).x, 1.0f);
    EXPECT_EQ(image.at(9, 5).x, 0.0f);
    EXPECT_NEAR(image.at(8, 5).x, 0.5f, 1e-6f);  // 8 of the 16 n-rooks columns lie left of centre
}

TEST(Rasterizer, PassesAddUpToTheUnclampedImage) {
    Scene scene = empty_scene(32, 32);
    light_by_normal_z(scene);
    scene.shading.global_ambient = {0.1f, 0.1f, 0.1f};
    scene.materials[0].ambient = {1, 1, 1};
    scene.materials[0].emission = {0.05f, 0, 0};
    scene.materials[0].specular = {0.3f, 0.3f, 0.3f};
    scene.materials[0].shininess = 8;
    scene.lights[0].specular = {1, 1, 1};
    add_triangle(scene.mesh, {-1, -1, -1}, {1, -1, -1}, {0, 1, -1}, normal_for(0.99f), normal_for(0.97f), normal_for(0.95f));
    scene.shading.clamp = false;
    for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
        scene.shading.method = method;
        RenderOutput out = render(scene, 0, true);
        Color sum = out.ambient.at(16, 16) + out.diffuse.at(16, 16) + out.specular.at(16, 16) + out.emission.at(16, 16);
        Color c = out.color.at(16, 16);
        EXPECT_NEAR(sum.x, c.x, 1e-5f);
        EXPECT_NEAR(sum.y, c.y, 1e-5f);
        EXPECT_NEAR(out.ambient.at(16, 16).x, 0.1f, 1e-6f);
        EXPECT_NEAR(out.emission.at(16, 16).x, 0.05f, 1e-6f);
        EXPECT_GT(out.specular.at(16, 16).x, 0.0f) << int(method);
    }
}

TEST(Rasterizer, FogUsesTheInterpolatedEyeDistance) {
    // An emissive wall at z = -3 with linear fog from 1 to 5: f = 1/2 on the axis (planar).
    Scene scene = empty_scene(16, 16);
    scene.materials[0].emission = {1, 1, 1};
    scene.fog.mode = FogMode::Linear;
    scene.fog.start = 1;
    scene.fog.end = 5;
    scene.fog.color = {0, 0, 1};
    Vec3 n{0, 0, 1};
    add_triangle(scene.mesh, {-10, -10, -3}, {10, -10, -3}, {0, 10, -3}, n, n, n);
    for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
        scene.shading.method = method;
        Color c = render(scene).color.at(3, 12);  // planar: the same at every pixel
        EXPECT_NEAR(c.x, 0.5f, 1e-5f);
        EXPECT_NEAR(c.z, 1.0f, 1e-5f);
    }
}

TEST(Rasterizer, ScreenLinearInterpolationSurvivesGuardBandClipping) {
    // A triangle reaching far past the guard band (its apex projects 300 NDC units up), so it
    // is clipped into pieces; screen-linear interpolation across the pieces must still be
    // linear on the screen over the whole original triangle. With A, B on y_ndc = -1 (colour 0)
    // and C at y_ndc = 300 (colour 1), the colour at a pixel is (y_ndc + 1) / 301.
    const int size = 64;
    Scene scene = empty_scene(size, size);
    light_by_normal_z(scene);
    scene.shading.method = ShadingMethod::Gouraud;
    scene.shading.interpolation = Interpolation::Screen;
    scene.camera.far = 1000;
    add_triangle(scene.mesh, {-1, -1, -1}, {1, -1, -1}, {0, 30000, -100}, normal_for(0), normal_for(0), normal_for(1));
    Image image = render(scene).color;
    for (int y = 0; y < size; ++y) {
        float y_ndc = 1.0f - 2.0f * (y + 0.5f) / size;
        float expected = (y_ndc + 1) / 301;
        // Tolerance: float rounding of the clipped vertices' screen weights, far below 1/255.
        EXPECT_NEAR(image.at(size / 2, y).x, expected, 2e-5f) << "row " << y;
    }
}

// ---- Textured materials ----

namespace {

// The 2x2 checker plane of surface_test seen from straight above (orthographic, `height` world
// units across a size x size image) under a sun straight down: diffuse 0.8 where (u, v) falls in
// cells (0, 0) and (1, 1), 0.2 in the others. Pixel (x, y) sees u = (x + 0.5) / size and
// v = 1 - (y + 0.5) / size when height = 2 (make_plane: u along +x, v along -z; image up is -z).
Scene checker_plane(int size, float height, int checker_scale, int divisions = 1) {
    const std::string dir = test::scratch_dir();
    const std::string path = test::write_file(dir, "checker-plane.toml", R"([[light]]
type = "directional"
direction = [0, -1, 0]
[[material]]
name = "board"
diffuse = { texture = "checker", scale = )" + std::to_string(checker_scale) + R"(, a = [0.8, 0.8, 0.8], b = [0.2, 0.2, 0.2] }
[[object]]
mesh = "plane"
divisions = )" + std::to_string(divisions) + "\n");
    Scene scene = load_scene(path);
    scene.output.width = scene.output.height = size;
    scene.camera = test::looking_down(height);
    return scene;
}

// What the lighting model gives the plane's upward normal with the board's constant diffuse
// grey `diffuse` in place of its texture.
float lit_grey(const Scene& scene, float diffuse) {
    Material m = scene.materials.at(0);
    m.textures = {};
    m.diffuse = Color(diffuse);
    const LightingModel lighting(scene);
    return lighting.finish(lighting.evaluate({0, 0, 0}, {0, 1, 0}, m)).x;
}

}  // namespace

TEST(RasterizerTextures, PhongDrawsTheCheckerAtEverySample) {
    const int size = 32;
    Scene scene = checker_plane(size, 2, 2);
    ASSERT_EQ(scene.shading.method, ShadingMethod::Phong);
    const float light = lit_grey(scene, 0.8f), dark = lit_grey(scene, 0.2f);
    ASSERT_GT(light - dark, 0.1f);
    const Image image = render(scene).color;
    // Top-left (u < 1/2, v > 1/2) is cell (0, 1): b; top-right cell (1, 1): a; and so on.
    // Tolerance 1e-6: a pixel's footprint (1/32 in uv) lies wholly inside one cell away from
    // the cell edges, where the filtered checker is exactly its input, so only float rounding
    // of the same lighting formula remains.
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            if (std::abs(2 * x + 1 - size) < 4 || std::abs(2 * y + 1 - size) < 4) continue;  // next to a cell edge
            const bool right = x >= size / 2, bottom = y >= size / 2;
            const float expected = right != bottom ? light : dark;
            ASSERT_NEAR(image.at(x, y).x, expected, 1e-6f) << x << ", " << y;
        }
}

TEST(RasterizerTextures, TrianglesWithoutTextureCoordinatesUseTheOrigin) {
    // The same plane with its texture coordinates removed: everywhere the checker at (0, 0), a.
    Scene scene = checker_plane(16, 2, 2);
    scene.mesh.texcoords.clear();
    const float light = lit_grey(scene, 0.8f);
    for (const Color& c : render(scene).color.pixels) ASSERT_NEAR(c.x, light, 1e-6f);
}

TEST(RasterizerTextures, FineCheckerFiltersToItsMean) {
    // 200 x 200 cells over 64 pixels (3.125 cells per pixel): the derivatives of uv widen the
    // filtered checker's box to the pixel, so every pixel reads close to the mean albedo 0.5.
    const int size = 64;
    Scene scene = checker_plane(size, 2, 200);
    const Image image = render(scene).color;
    const float mean_grey = lit_grey(scene, 0.5f), contrast = lit_grey(scene, 0.8f) - lit_grey(scene, 0.2f);
    double sum = 0, sum_sq = 0;
    for (const Color& c : image.pixels) sum += c.x, sum_sq += double(c.x) * c.x;
    const double mean = sum / image.pixels.size();
    const double deviation = std::sqrt(std::max(0.0, sum_sq / image.pixels.size() - mean * mean));
    // A box of 3.125 cells holds 3 whole cells and a part, so a pixel strays from the mean by
    // the part's share at most; measured: the mean exact to 1e-6, the deviation 0.010 against
    // 0.6 contrast. Bounds: the mean within 1% of the contrast, the deviation below 3% of it.
    EXPECT_NEAR(mean, mean_grey, 0.01 * contrast);
    EXPECT_LT(deviation, 0.03 * contrast);
    // The same pixels point-sampled (no footprint) alias: their deviation is many times larger,
    // so the bound above tells filtering from none.
    double point_sum = 0, point_sum_sq = 0;
    const LightingModel lighting(scene);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            ShadingPoint point;
            point.lookup.uv = {(x + 0.5f) / size, 1 - (y + 0.5f) / size};
            const float grey = lighting.finish(lighting.evaluate({0, 0, 0}, {0, 1, 0}, material_at(scene.materials[0], point))).x;
            point_sum += grey, point_sum_sq += double(grey) * grey;
        }
    const double point_mean = point_sum / image.pixels.size();
    EXPECT_GT(std::sqrt(point_sum_sq / image.pixels.size() - point_mean * point_mean), 0.2 * contrast);
}

TEST(RasterizerTextures, PerspectiveDerivativesFollowTheDepth) {
    // The fine checker on a plane receding from a camera just above it: 200 x 200 cells of 0.01
    // units, about one pixel across at the bottom of the image and a tenth of one at the
    // horizon. Derivatives that follow the perspective division keep the near cells (a box
    // about a cell wide leaves them much of their contrast) and average the far ones away.
    // Screen-linear derivatives, constant over a triangle, would blur both alike (measured: a
    // deviation of 0.010 in the near rows against 0.16 here).
    const int size = 96;
    Scene scene = checker_plane(size, 2, 200);
    scene.camera = Camera{};
    scene.camera.position = {0, 0.4f, 1.2f};
    scene.camera.look_at = {0, 0, -0.6f};
    scene.camera.fov_y_degrees = 60;
    scene.output.background = {-1, -1, -1};  // tells the plane's pixels from the sky
    const Image image = render(scene).color;
    const float mean_grey = lit_grey(scene, 0.5f), contrast = lit_grey(scene, 0.8f) - lit_grey(scene, 0.2f);
    // Mean and standard deviation of the plane's pixels in rows [y0, y1).
    auto band = [&](int y0, int y1) {
        double sum = 0, sum_sq = 0;
        int count = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < size; ++x) {
                const float c = image.at(x, y).x;
                if (c < 0) continue;
                sum += c, sum_sq += double(c) * c, ++count;
            }
        const double mean = sum / count;
        return std::pair{mean, std::sqrt(std::max(0.0, sum_sq / count - mean * mean))};
    };
    int far_edge = 0;  // the first row of the plane
    while (far_edge < size && image.at(size / 2, far_edge).x < 0) ++far_edge;
    ASSERT_LT(far_edge, size / 2);
    // Far (the plane's first 8 rows): measured deviation 0.001 of 0.6 contrast; bound 2%.
    const auto [far_mean, far_deviation] = band(far_edge, far_edge + 8);
    EXPECT_NEAR(far_mean, mean_grey, 0.01 * contrast);
    EXPECT_LT(far_deviation, 0.02 * contrast);
    // Near (the last 8 rows): measured 0.16; bound 10% of the contrast, far above the blurred 0.010.
    const auto [near_mean, near_deviation] = band(size - 8, size);
    EXPECT_NEAR(near_mean, mean_grey, 0.05 * contrast);
    EXPECT_GT(near_deviation, 0.1 * contrast);
}

TEST(RasterizerTextures, GouraudLooksTexturesUpAtTheVertices) {
    // A 4 x 4 plane, 33 pixels showing 2.0625 units: pixel i's centre is at -1 + i/16, so the
    // vertices at x, z = -0.5, 0, 0.5 lie on the centres of pixels 8, 16, 24. The vertices with
    // uv (1/4 or 3/4, 1/4 or 3/4) lie mid-cell of the 2x2 checker: at (-0.5, -0.5), uv (1/4, 3/4),
    // b; at (0.5, -0.5) a; and so on. Their pixels are the vertices' colours.
    Scene scene = checker_plane(33, 2.0625f, 2, 4);
    scene.shading.method = ShadingMethod::Gouraud;
    const float light = lit_grey(scene, 0.8f), dark = lit_grey(scene, 0.2f);
    const Image image = render(scene).color;
    // Tolerance 1e-5: the barycentrics of a vertex pixel are 1, 0, 0 up to float rounding.
    EXPECT_NEAR(image.at(8, 8).x, dark, 1e-5f);
    EXPECT_NEAR(image.at(24, 8).x, light, 1e-5f);
    EXPECT_NEAR(image.at(8, 24).x, light, 1e-5f);
    EXPECT_NEAR(image.at(24, 24).x, dark, 1e-5f);
    // Colours, not textures, are interpolated: halfway along the edge from vertex (8, 8) to the
    // vertex on the cell boundary at (16, 8) (u = 1/2: cell (1, 1), a) the colour is their mean,
    // where Phong would draw the cell's own b.
    const float edge_vertex = image.at(16, 8).x;
    EXPECT_NEAR(edge_vertex, light, 1e-5f);
    EXPECT_NEAR(image.at(12, 8).x, 0.5f * (dark + edge_vertex), 1e-5f);
}

TEST(RasterizerTextures, FlatLooksTexturesUpAtTheCentroid) {
    // 2 x 2 plane over 32 pixels: each triangle's centroid lies in one cell, whose colour fills it.
    Scene scene = checker_plane(32, 2, 2, 2);
    scene.shading.method = ShadingMethod::Flat;
    const float light = lit_grey(scene, 0.8f), dark = lit_grey(scene, 0.2f);
    const Image image = render(scene).color;
    // Quadrant centres: the triangles there have centroids in the quadrant's cell.
    EXPECT_NEAR(image.at(4, 12).x, dark, 1e-6f);
    EXPECT_NEAR(image.at(27, 12).x, light, 1e-6f);
    EXPECT_NEAR(image.at(4, 20).x, light, 1e-6f);
    EXPECT_NEAR(image.at(27, 20).x, dark, 1e-6f);
}

// A height rising along u: 0.25 u (no node kind is linear in u).
class RampInU final : public TextureNode {
public:
    Color evaluate(const ShadingPoint& p) const override { return Color(0.25f * p.lookup.uv.x); }
};

TEST(RasterizerTextures, PhongTiltsTheNormalByTheBumpMap) {
    // The plane (u = (x + 1) / 2) with heights bump_scale 4 x 0.25 u = x / 2 + const: the surface
    // y = x / 2 has the normal (-0.5, 1, 0) / |.|. A sun from up and +x (towards (-1, -1, 0))
    // tells the tilt from its mirror image (-0.5 against +0.5 in x) and from none.
    Scene scene = checker_plane(16, 2, 2);
    scene.lights.at(0).direction = normalize(Vec3{-1, -1, 0});
    Material& board = scene.materials[0];
    board.textures.diffuse = std::make_shared<ConstantNode>(Color(0.8f));
    board.textures.bump = std::make_shared<RampInU>();
    board.textures.bump_scale = 4;
    Material flat = board;
    flat.textures = {};
    const LightingModel lighting(scene);
    auto lit = [&](Vec3 n) { return lighting.finish(lighting.evaluate({0, 0, 0}, normalize(n), flat)).x; };
    const float tilted = lit({-0.5f, 1, 0}), mirrored = lit({0.5f, 1, 0}), level = lit({0, 1, 0});
    ASSERT_GT(level - tilted, 0.05f);
    ASSERT_GT(mirrored - level, 0.05f);
    // Tolerance 1e-3: the bump's central differences of float heights lose about 3 digits.
    for (const Color& c : render(scene).color.pixels) ASSERT_NEAR(c.x, tilted, 1e-3f);
    // Gouraud tilts each vertex's normal, flat the triangle's: on this even slope, the same
    // colour everywhere (the same bound; every vertex and centroid sees the slope 1/2).
    for (ShadingMethod method : {ShadingMethod::Gouraud, ShadingMethod::Flat}) {
        scene.shading.method = method;
        for (const Color& c : render(scene).color.pixels) ASSERT_NEAR(c.x, tilted, 1e-3f);
    }
    // Without the bump map, the level plane's colour: the tilt comes from the map alone.
    board.textures.bump = nullptr;
    for (ShadingMethod method : {ShadingMethod::Gouraud, ShadingMethod::Flat})
        for (const Color& c : render(scene).color.pixels) ASSERT_NEAR(c.x, level, 1e-6f) << int(method);
}

// A height rising with the square of u: 0.25 u^2, so its slope changes across a triangle.
class ParabolaInU final : public TextureNode {
public:
    Color evaluate(const ShadingPoint& p) const override { return Color(0.25f * p.lookup.uv.x * p.lookup.uv.x); }
};

namespace {

// The checker plane under the sun of PhongTiltsTheNormalByTheBumpMap, diffuse 0.8 and the heights
// bump_scale 4 x 0.25 u^2 = u^2 over u = (x + 1) / 2: the surface's slope dy/dx = u and normal
// (-u, 1, 0) / |.|, which `lit_slope` lights by hand.
struct ParabolaPlane {
    Scene scene;
    Material flat;
    float lit_slope(float u) const {
        const LightingModel lighting(scene);
        return lighting.finish(lighting.evaluate({0, 0, 0}, normalize(Vec3{-u, 1, 0}), flat)).x;
    }
};
ParabolaPlane parabola_plane(int size, float height, int divisions) {
    ParabolaPlane p{checker_plane(size, height, 2, divisions), {}};
    p.scene.lights.at(0).direction = normalize(Vec3{-1, -1, 0});
    Material& board = p.scene.materials[0];
    board.textures.diffuse = std::make_shared<ConstantNode>(Color(0.8f));
    board.textures.bump = std::make_shared<ParabolaInU>();
    board.textures.bump_scale = 4;
    p.flat = board;
    p.flat.textures = {};
    return p;
}

}  // namespace

TEST(RasterizerTextures, GouraudTiltsEachVertexByTheBumpMapThere) {
    // The 4 x 4 plane of GouraudLooksTexturesUpAtTheVertices: vertices at x = -0.5, 0, 0.5 lie on
    // pixel centres 8, 16, 24, at u = 1/4, 1/2, 3/4, where the slope is u. A vertex's pixel is
    // its colour, lit with the hand normal (-u, 1, 0); between vertices the colours interpolate.
    ParabolaPlane p = parabola_plane(33, 2.0625f, 4);
    p.scene.shading.method = ShadingMethod::Gouraud;
    ASSERT_GT(p.lit_slope(0.25f) - p.lit_slope(0.75f), 0.05f);  // the slopes tell apart
    const Image image = render(p.scene).color;
    // Tolerance 1e-3: the bump's central differences (as in PhongTiltsTheNormalByTheBumpMap).
    for (int row : {8, 16, 24}) {
        EXPECT_NEAR(image.at(8, row).x, p.lit_slope(0.25f), 1e-3f) << row;
        EXPECT_NEAR(image.at(16, row).x, p.lit_slope(0.5f), 1e-3f) << row;
        EXPECT_NEAR(image.at(24, row).x, p.lit_slope(0.75f), 1e-3f) << row;
    }
    // Halfway between two vertices of a row: their colours' mean, not the lighting at u = 3/8.
    EXPECT_NEAR(image.at(12, 16).x, 0.5f * (p.lit_slope(0.25f) + p.lit_slope(0.5f)), 1e-3f);
}

TEST(RasterizerTextures, FlatTiltsTheNormalAtTheCentroid) {
    // One quad, two triangles: whichever diagonal splits it, the triangle along the u = 0 edge
    // has its centroid at u = 1/3 and the one along u = 1 at u = 2/3, so each is lit with the
    // slope there, not with a vertex's (0 or 1) nor the level normal.
    ParabolaPlane p = parabola_plane(32, 2, 1);
    p.scene.shading.method = ShadingMethod::Flat;
    const Image image = render(p.scene).color;
    ASSERT_GT(p.lit_slope(1.0f / 3.0f) - p.lit_slope(2.0f / 3.0f), 0.03f);
    // Tolerance 1e-3, as above. Pixels at u ~ 0.05 and 0.95, halfway down (v = 1/2).
    EXPECT_NEAR(image.at(1, 16).x, p.lit_slope(1.0f / 3.0f), 1e-3f);
    EXPECT_NEAR(image.at(30, 16).x, p.lit_slope(2.0f / 3.0f), 1e-3f);
    // OpenGL's provoking vertex: the triangle's last vertex and its normal, tilted there.
    p.scene.shading.flat = FlatSource::ProvokingVertex;
    const Image provoking = render(p.scene).color;
    for (int x : {1, 30}) {
        const float c = provoking.at(x, 16).x;
        const bool at_vertex = std::abs(c - p.lit_slope(0)) < 1e-3f || std::abs(c - p.lit_slope(1)) < 1e-3f;
        EXPECT_TRUE(at_vertex) << x << ": " << c;
    }
}

TEST(RasterizerTextures, NeutralNormalMapChangesNothingInGouraudAndFlat) {
    // A normal map of (0.5, 0.5, 1) is t = (0, 0, 1): the normal itself. A tilted sun lights the
    // plane unevenly enough that a wrong frame would show. Tolerance 1e-6: normalising a unit
    // normal again rounds in the last bit.
    for (ShadingMethod method : {ShadingMethod::Gouraud, ShadingMethod::Flat}) {
        Scene scene = checker_plane(24, 2, 2, 3);
        scene.shading.method = method;
        scene.lights.at(0).direction = normalize(Vec3{-1, -2, 0.5f});
        const Image plain = render(scene).color;
        scene.materials[0].textures.normal = std::make_shared<ConstantNode>(Color(0.5f, 0.5f, 1.0f));
        const Image mapped = render(scene).color;
        for (size_t i = 0; i < plain.pixels.size(); ++i) ASSERT_NEAR(mapped.pixels[i].x, plain.pixels[i].x, 1e-6f) << i;
        // A map that does tilt (c = (0.75, 0.5, 1): t = (0.5, 0, 1), 27 degrees toward the tangent) changes it.
        scene.materials[0].textures.normal = std::make_shared<ConstantNode>(Color(0.75f, 0.5f, 1.0f));
        const Image tilted = render(scene).color;
        float largest = 0;
        for (size_t i = 0; i < plain.pixels.size(); ++i)
            largest = std::max(largest, std::abs(tilted.pixels[i].x - plain.pixels[i].x));
        EXPECT_GT(largest, 0.05f) << int(method);
    }
}

TEST(RasterizerTextures, SameImageForAnyThreadCount) {
    // Every kind of textured material of scenes/textures.toml, in perspective, four samples.
    Scene scene = load_scene(test::source_dir() + "/scenes/textures.toml");
    scene.output.width = 200;
    scene.output.height = 120;
    scene.output.samples = 4;
    for (ShadingMethod method : {ShadingMethod::Phong, ShadingMethod::Gouraud, ShadingMethod::Flat}) {
        scene.shading.method = method;
        const Image one = render(scene, 1).color, two = render(scene, 2).color;
        EXPECT_TRUE(one.pixels == two.pixels) << int(method);
    }
}

namespace {

// The gallery scene (textures, normal and bump maps, mirrors of the sky, shadows, fog) small.
Scene small_gallery() {
    Scene scene = load_scene(test::source_dir() + "/scenes/gallery.toml");
    scene.output.width = 96;
    scene.output.height = 54;
    scene.output.samples = 1;
    scene.shadows.resolution = 256;
    return scene;
}

}  // namespace

TEST(RasterizerFrames, EachFrameReadsTheSceneAsItIsThen) {
    // One Rasterizer, the scene changed between its frames: every frame equals a new
    // Rasterizer's of the changed scene, bit for bit, for each method. Changed: a material's
    // diffuse colour (Gouraud lights it at the vertices), a bump map given to a material that
    // had none (Gouraud's vertex frames are made when first needed), the background (what
    // the mirrors reflect without the sky), a light, the camera, the image size and samples.
    for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
        Scene scene = small_gallery();
        scene.shading.method = method;
        auto material = [&](const std::string& name) -> Material& {
            for (Material& m : scene.materials)
                if (m.name == name) return m;
            throw std::runtime_error("no material " + name);
        };
        const std::shared_ptr<const TextureNode> bump = material("bricks").textures.bump;
        ASSERT_TRUE(bump);
        const std::shared_ptr<const TextureNode> normal_map = material("tiles").textures.normal;
        ASSERT_TRUE(normal_map);
        material("bricks").textures.bump = material("tiles").textures.normal = nullptr;  // none perturbs normals yet
        ASSERT_FALSE(std::any_of(scene.materials.begin(), scene.materials.end(),
                                 [](const Material& m) { return m.textures.perturbs_normal(); }));
        const Rasterizer reused(scene);
        RenderOptions options;
        options.threads = 2;
        auto expect_fresh = [&](const char* what) {
            const Image again = reused.render(options).color;
            const Image fresh = Rasterizer(scene).render(options).color;
            ASSERT_EQ(again.pixels.size(), fresh.pixels.size()) << what;
            EXPECT_EQ(differing_pixels(again, fresh), 0u) << what << ", method " << int(method);
        };
        const Image first = reused.render(options).color;
        material("frame").diffuse = Color{0.8f, 0.1f, 0.0f};
        expect_fresh("diffuse colour");
        EXPECT_GT(differing_pixels(first, reused.render(options).color), 10u) << "the change shows";
        material("bricks").textures.bump = bump;
        material("tiles").textures.normal = normal_map;
        expect_fresh("bump and normal maps");
        scene.environment.reset();
        expect_fresh("no environment");
        scene.output.background = {0.2f, 0.5f, 0.9f};
        expect_fresh("background");
        scene.lights[0].diffuse = scene.lights[0].diffuse * 0.5f;
        expect_fresh("light");
        scene.camera.position = scene.camera.position + Vec3{0.3f, 0.1f, 0};
        expect_fresh("camera");
        scene.output.width = 80, scene.output.samples = 4;
        expect_fresh("size and samples");
    }
}

TEST(RasterizerFrames, UpdateMeshTakesTheChangedMesh) {
    Scene scene = dense_and_coarse_spheres({0, 0, 0}, {-1.1f, 0.4f, -0.3f});
    scene.shading.method = ShadingMethod::Gouraud;
    Rasterizer reused(scene);
    const Image before = reused.render(RenderOptions{}).color;
    for (Vec3& p : scene.mesh.positions) p = p * 0.8f;
    reused.update_mesh();
    const Image after = reused.render(RenderOptions{}).color;
    EXPECT_GT(differing_pixels(before, after), 0u);
    EXPECT_EQ(differing_pixels(after, Rasterizer(scene).render(RenderOptions{}).color), 0u);
}

TEST(RasterizerFrames, AMeshWhoseArraysMovedIsSplitAgain) {
    // The split reads the mesh's arrays in place: a mesh replaced without update_mesh() (its
    // arrays elsewhere, of other sizes) is split again by the next frame, not read where it was.
    Scene scene = dense_and_coarse_spheres({0, 0, 0}, {-1.1f, 0.4f, -0.3f});
    scene.shading.method = ShadingMethod::Gouraud;
    const Rasterizer reused(scene);
    const Image before = reused.render(RenderOptions{}).color;
    Mesh smaller = make_uv_sphere(90, 45);
    smaller.material_ids.assign(smaller.triangle_count(), 0);
    scene.mesh = std::move(smaller);
    const Image after = reused.render(RenderOptions{}).color;
    EXPECT_GT(differing_pixels(before, after), 0u);
    EXPECT_EQ(differing_pixels(after, Rasterizer(scene).render(RenderOptions{}).color), 0u);
}

TEST(MaterialVertexSplit, ReadsTheMeshInPlaceWhereItSplitsNoVertex) {
    Mesh mesh = make_uv_sphere(16, 8);
    mesh.texcoords.clear();  // none: the split has none either (no zeros made)
    mesh.material_ids.assign(mesh.triangle_count(), 1);
    const MaterialVertexSplit split = split_vertices_by_material(mesh);
    EXPECT_EQ(split.positions.data(), mesh.positions.data());
    EXPECT_EQ(split.normals.data(), mesh.normals.data());
    EXPECT_EQ(split.indices.data(), mesh.indices.data());
    EXPECT_TRUE(split.texcoords.empty());
    EXPECT_TRUE(split.made_of(mesh));
    ASSERT_EQ(split.vertex_material.size(), mesh.vertex_count());
    for (uint32_t m : split.vertex_material) EXPECT_EQ(m, 1u);
    mesh.positions.push_back({});
    EXPECT_FALSE(split.made_of(mesh));
}

TEST(MaterialVertexSplit, CopiesTheVerticesOfTrianglesOfDifferentMaterials) {
    // Alternate triangles of two materials share vertices: each shared vertex gets a copy per
    // further material, and every triangle's vertices have its material and its attributes.
    const Mesh mesh = [] {
        Mesh m = make_uv_sphere(16, 8);
        for (size_t t = 0; t < m.triangle_count(); ++t) m.material_ids[t] = uint32_t(t % 2);
        return m;
    }();
    MaterialVertexSplit moved = split_vertices_by_material(mesh);
    const MaterialVertexSplit split = std::move(moved);  // its own arrays move with it
    EXPECT_NE(split.positions.data(), mesh.positions.data());
    EXPECT_GT(split.vertex_count(), mesh.vertex_count());
    ASSERT_EQ(split.triangle_count(), mesh.triangle_count());
    ASSERT_EQ(split.vertex_material.size(), split.vertex_count());
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = split.indices[3 * t + k], original = mesh.indices[3 * t + k];
            EXPECT_EQ(split.vertex_material[v], mesh.material_ids[t]);
            EXPECT_EQ(split.positions[v], mesh.positions[original]);
            EXPECT_EQ(split.normals[v], mesh.normals[original]);
            EXPECT_TRUE(split.texcoords[v].x == mesh.texcoords[original].x &&
                        split.texcoords[v].y == mesh.texcoords[original].y);
            EXPECT_EQ(split.tangents.size(), mesh.tangents.empty() ? 0 : split.vertex_count());
        }
}

TEST(RasterizerFrames, ConcurrentFramesOnOneRasterizer) {
    // Frames rendered at the same time on one Rasterizer (four threads, each with its own
    // options and output) equal the frame rendered alone.
    for (ShadingMethod method : {ShadingMethod::Gouraud, ShadingMethod::Phong}) {
        Scene scene = small_gallery();
        scene.shading.method = method;
        const Rasterizer rasterizer(scene);
        RenderOptions options;
        options.threads = 1;
        const Image alone = rasterizer.render(options).color;
        std::vector<Image> images(8);
        std::vector<std::thread> threads;
        for (int t = 0; t < 4; ++t)
            threads.emplace_back([&, t] {
                RenderOptions own;
                own.threads = 1 + t % 2;
                for (int frame = 0; frame < 2; ++frame) images[size_t(2 * t + frame)] = rasterizer.render(own).color;
            });
        for (std::thread& thread : threads) thread.join();
        for (const Image& image : images) EXPECT_EQ(differing_pixels(alone, image), 0u) << int(method);
    }
}
