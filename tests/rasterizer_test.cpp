// The scan-conversion renderer on hand-built scenes whose images can be computed exactly.
#include <gtest/gtest.h>

#include "raster/rasterizer.h"
#include "scene/primitives.h"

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

TEST(Rasterizer, BlockPathGivesTheGeneralPathsImage) {
    // A dense sphere (triangles of one to a few pixels, one block each) and a coarse one
    // (triangles of several blocks), across tile edges, rendered with the block path and with every triangle through the general scan: the
    // same samples covered with the same depths, so the same image, bit for bit, for each
    // sample count and shading method. Both faces are drawn (no culling), so the depth test
    // decides between overlapping triangles at every pixel.
    Scene scene = empty_scene(160, 120);
    light_by_normal_z(scene);
    scene.camera.position = {0.3f, 0.2f, 1.6f};
    scene.camera.look_at = {0, 0, 0};
    scene.mesh = make_uv_sphere(180, 90);
    // And a coarse sphere beside it, of triangles several blocks across.
    const Mesh coarse = make_uv_sphere(14, 7);
    const uint32_t base = uint32_t(scene.mesh.positions.size());
    for (size_t v = 0; v < coarse.positions.size(); ++v) {
        scene.mesh.positions.push_back(coarse.positions[v] * 0.6f + Vec3{-1.1f, 0.4f, -0.3f});
        scene.mesh.normals.push_back(coarse.normals[v]);
    }
    for (uint32_t index : coarse.indices) scene.mesh.indices.push_back(base + index);
    scene.mesh.material_ids.assign(scene.mesh.triangle_count(), 0);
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
            size_t differing = 0, lit = 0;
            for (size_t i = 0; i < block.pixels.size(); ++i) {
                const Color &a = block.pixels[i], &b = general.pixels[i];
                differing += a.x != b.x || a.y != b.y || a.z != b.z;
                lit += a.x > 0;
            }
            EXPECT_EQ(differing, 0u) << samples << " samples, method " << int(method);
            EXPECT_GT(lit, block.pixels.size() / 4);  // the sphere fills a good part of the image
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
