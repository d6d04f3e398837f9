// MTL refl maps: a sphere map (OpenGL's GL_SPHERE_MAP parameterisation) or six cube faces become
// the environment one material mirrors in place of the scene's, converted to the equirectangular
// map every environment is; unreadable or incomplete maps are warnings.
#include <gtest/gtest.h>

#include <cmath>

#include "core/image_file.h"
#include "raster/rasterizer.h"
#include "scene/environment.h"
#include "scene/obj_loader.h"
#include "scene/primitives.h"
#include "scene/sphere_map.h"
#include "shading/environment_map.h"
#include "test_support.h"

using namespace senca;

namespace {

const Color kRed{1, 0, 0}, kGreen{0, 1, 0}, kBlue{0, 0, 1}, kYellow{1, 1, 0};

// A sphere map of one flat colour per quadrant, as seen upright: top-left red, top-right green,
// bottom-left blue, bottom-right yellow. Written as 8-bit sRGB, whose 0 and 255 decode exactly.
Image quadrant_sphere_map(int size) {
    Image image(size, size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const bool right = x >= size / 2, bottom = y >= size / 2;
            image.at(x, y) = bottom ? (right ? kYellow : kBlue) : (right ? kGreen : kRed);
        }
    return image;
}

void write_png(const std::string& dir, const std::string& name, const Image& image) {
    write_image(dir + "/" + name, image, OutputEncoding::Srgb);
}

// One triangle with material `name` from `mtl` (the materials are what the tests look at).
ObjModel load_with_mtl(const std::string& dir, const std::string& mtl) {
    test::write_file(dir, "m.mtl", mtl);
    const std::string obj = test::write_file(dir, "m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl ball\nf 1 2 3\n");
    return load_obj(obj);
}

// A unit mirror sphere of material m at the origin, seen from (0, 0, 4) (40 degrees, Phong, one
// sample at each pixel's centre), under a scene environment of constant grey: what the sphere
// shows of its own map tells it from the scene's.
Scene mirror_sphere(const Material& m, int size) {
    Scene scene;
    scene.output.width = scene.output.height = size;
    scene.output.samples = 1;
    scene.camera.position = {0, 0, 4};
    scene.camera.look_at = {0, 0, 0};
    scene.camera.fov_y_degrees = 40;
    scene.camera.near = 0.1f;
    scene.camera.far = 100;
    scene.shading.global_ambient = Color(0.0f);
    scene.shading.clamp = false;
    scene.shading.method = ShadingMethod::Phong;
    scene.materials.push_back(m);
    scene.mesh = make_icosphere(5);
    Environment grey;
    grey.color = Color(0.5f);
    scene.environment = grey;
    return scene;
}

// The mirror direction of the camera ray through pixel (x + 1/2, y + 1/2) off the exact unit
// sphere (gluPerspective's and gluLookAt's formulas); false where the ray misses.
bool reflected(const Scene& scene, int x, int y, Vec3& r) {
    const Camera& c = scene.camera;
    const int size = scene.output.width;
    const Vec3 f = normalize(c.look_at - c.position), s = normalize(cross(f, c.up)), u = cross(s, f);
    const float t = std::tan(radians(c.fov_y_degrees) / 2);
    const Vec3 d = normalize(f + s * ((2.0f * (float(x) + 0.5f) / float(size) - 1.0f) * t) +
                             u * ((1.0f - 2.0f * (float(y) + 0.5f) / float(size)) * t));
    const Vec3 o = c.position;
    const float b = dot(o, d), disc = b * b - (dot(o, o) - 1.0f);
    if (disc <= 0) return false;
    const Vec3 n = o + d * (-b - std::sqrt(disc));
    r = d - n * (2.0f * dot(d, n));
    return true;
}

void expect_color_near(const Color& a, const Color& b, float tolerance, const std::string& where = "") {
    EXPECT_NEAR(a.x, b.x, tolerance) << where;
    EXPECT_NEAR(a.y, b.y, tolerance) << where;
    EXPECT_NEAR(a.z, b.z, tolerance) << where;
}

bool any_contains(const std::vector<std::string>& lines, const std::string& part) {
    for (const std::string& line : lines)
        if (line.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST(SphereMap, CoordinatesAreOpenGLsEquations) {
    // GL 2.1, eqs. 2.19 and 2.20: m = 2 sqrt(rx^2 + ry^2 + (rz + 1)^2), s = rx/m + 1/2, t = ry/m + 1/2.
    const Vec2 centre = sphere_map_coordinate({0, 0, 1});  // back toward the viewer: m = 4
    EXPECT_FLOAT_EQ(centre.x, 0.5f);
    EXPECT_FLOAT_EQ(centre.y, 0.5f);
    const float side = 0.5f + 1.0f / (2.0f * std::sqrt(2.0f));  // +x or +y: m = 2 sqrt(2)
    EXPECT_NEAR(sphere_map_coordinate({1, 0, 0}).x, side, 1e-6f);
    EXPECT_NEAR(sphere_map_coordinate({0, 1, 0}).y, side, 1e-6f);
    EXPECT_NEAR(sphere_map_coordinate({0, -1, 0}).y, 1.0f - side, 1e-6f);
    // Almost -z: on the rim, radius 1/2 from the centre.
    const Vec2 rim = sphere_map_coordinate(normalize(Vec3{1e-3f, 0, -1}));
    EXPECT_NEAR(std::hypot(rim.x - 0.5f, rim.y - 0.5f), 0.5f, 1e-4f);
}

TEST(SphereMap, ConvertsToTheEquirectangularMapByQuadrant) {
    // Directions with x < 0, y > 0 look up s < 1/2, t > 1/2: the upright picture's top-left.
    const Image equirect = equirect_from_sphere_map(quadrant_sphere_map(64));
    ASSERT_EQ(equirect.width, 128);
    ASSERT_EQ(equirect.height, 64);
    Environment e;
    e.image = equirect;
    const EnvironmentMap map(e);
    // Directions 45 degrees off the quadrant borders: several texels inside a flat quadrant, where
    // the bilinear lookups of both images reproduce its colour exactly (float rounding only).
    const float a = 0.6f, z = 0.53f;
    expect_color_near(map.radiance(normalize(Vec3{-a, a, z})), kRed, 1e-6f, "top-left");
    expect_color_near(map.radiance(normalize(Vec3{a, a, z})), kGreen, 1e-6f, "top-right");
    expect_color_near(map.radiance(normalize(Vec3{-a, -a, z})), kBlue, 1e-6f, "bottom-left");
    expect_color_near(map.radiance(normalize(Vec3{a, -a, -z})), kYellow, 1e-6f, "bottom-right, behind");
}

TEST(ReflectionMap, MirrorSphereReflectsItsSphereMap) {
    const std::string dir = test::scratch_dir();
    write_png(dir, "ball.png", quadrant_sphere_map(64));
    const ObjModel model = load_with_mtl(dir, "newmtl ball\nKa 0 0 0\nKd 0 0 0\nKs 1 1 1\nillum 3\n"
                                              "refl -type sphere ball.png\n");
    ASSERT_EQ(model.materials.size(), 1u);
    const Material& ball = model.materials[0];
    ASSERT_TRUE(ball.reflection_environment) << (model.warnings.empty() ? "" : model.warnings[0]);
    EXPECT_TRUE(model.warnings.empty()) << model.warnings[0];
    const int size = 96;
    const Scene scene = mirror_sphere(ball, size);
    const Image image = Rasterizer(scene).render({}).color;
    // Four pixels 15 pixels off the sphere's centre (its disc is 34 pixels in radius): each one's
    // reflected ray, worked out by hand on the exact sphere, points into one quadrant of the
    // map, well inside it (|r_x|, |r_y| > 0.5), so the pixel is the quadrant's colour. Tolerance
    // 1e-5: flat texels interpolate to themselves; the tessellation turns the normal by < 2e-4
    // rad (environment_map_test), far from any quadrant border.
    struct Probe {
        int x, y;
        Color expected;
    };
    for (const Probe& p : {Probe{33, 33, kRed}, Probe{63, 33, kGreen}, Probe{33, 63, kBlue}, Probe{63, 63, kYellow}}) {
        Vec3 r;
        ASSERT_TRUE(reflected(scene, p.x, p.y, r));
        ASSERT_GT(std::min(std::abs(r.x), std::abs(r.y)), 0.5f);
        ASSERT_EQ(r.x < 0, p.x < size / 2);
        ASSERT_EQ(r.y > 0, p.y < size / 2);
        expect_color_near(image.at(p.x, p.y), p.expected, 1e-5f, std::to_string(p.x) + ", " + std::to_string(p.y));
    }
    // The background is still the scene's environment.
    expect_color_near(image.at(2, 2), Color(0.5f), 1e-6f, "background");
}

TEST(ReflectionMap, ReflWithoutIllum3ReflectsWithKsAdded) {
    const std::string dir = test::scratch_dir();
    write_png(dir, "ball.png", quadrant_sphere_map(16));
    const ObjModel model = load_with_mtl(dir, "newmtl ball\nKd 0.2 0.2 0.2\nKs 0.5 0.4 0.3\nillum 2\n"
                                              "refl -type sphere ball.png\n");
    const Material& ball = model.materials.at(0);
    ASSERT_TRUE(ball.reflection_environment);
    EXPECT_EQ(ball.reflectivity, Color(0.5f, 0.4f, 0.3f));
    EXPECT_EQ(ball.reflection_mode, ReflectionMode::Add);
}

TEST(ReflectionMap, CubeFacesAreTheSixDirections) {
    // MTL's faces in OpenGL's order: right +x, left -x, top +y, bottom -y, front +z, back -z.
    const std::string dir = test::scratch_dir();
    const char* names[6] = {"right", "left", "top", "bottom", "front", "back"};
    const Color colours[6] = {kRed, kGreen, kBlue, kYellow, Color(1, 0, 1), Color(0, 1, 1)};
    std::string mtl = "newmtl ball\nKa 0 0 0\nKd 0 0 0\nKs 1 1 1\nillum 3\n";
    for (int i = 0; i < 6; ++i) {
        Image face(8, 8);
        for (Color& c : face.pixels) c = colours[i];
        write_png(dir, std::string(names[i]) + ".png", face);
        mtl += std::string("refl -type cube_") + names[i] + " " + names[i] + ".png\n";
    }
    const ObjModel model = load_with_mtl(dir, mtl);
    const Material& ball = model.materials.at(0);
    ASSERT_TRUE(ball.reflection_environment) << (model.warnings.empty() ? "" : model.warnings[0]);
    EXPECT_TRUE(model.warnings.empty());
    const EnvironmentMap map(*ball.reflection_environment);
    const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    // Along an axis, the middle of a flat face: its colour (the side axes exactly; the poles
    // read the mean of their row, all one face).
    for (int i = 0; i < 6; ++i) expect_color_near(map.radiance(axes[i]), colours[i], 1e-5f, names[i]);
    // Rendered: the centre pixel of the mirror sphere looks straight back, +z: the front face.
    const Scene scene = mirror_sphere(ball, 33);
    const Image image = Rasterizer(scene).render({}).color;
    expect_color_near(image.at(16, 16), colours[4], 1e-5f, "centre");
}

TEST(ReflectionMap, UnreadableOrIncompleteMapsAreWarnings) {
    const std::string dir = test::scratch_dir();
    test::write_file(dir, "broken.png", "not a png");
    {
        const ObjModel model = load_with_mtl(dir, "newmtl ball\nKs 1 1 1\n\nrefl -type sphere broken.png\n");
        const Material& ball = model.materials.at(0);
        EXPECT_FALSE(ball.reflection_environment);
        EXPECT_EQ(ball.reflectivity, Color(0.0f));  // drawn without it: no reflection at all
        EXPECT_TRUE(any_contains(model.warnings, "m.mtl:4: refl of material 'ball': cannot read sphere map"))
            << (model.warnings.empty() ? "" : model.warnings[0]);
    }
    {
        // Five faces of six.
        Image face(4, 4);
        write_png(dir, "f.png", face);
        std::string mtl = "newmtl ball\nKs 1 1 1\n";
        for (const char* name : {"right", "left", "top", "front", "back"})
            mtl += std::string("refl -type cube_") + name + " f.png\n";
        const ObjModel model = load_with_mtl(dir, mtl);
        EXPECT_FALSE(model.materials.at(0).reflection_environment);
        EXPECT_TRUE(any_contains(model.warnings, "m.mtl:7: refl of material 'ball': a cube map needs six faces; missing cube_bottom"))
            << (model.warnings.empty() ? "" : model.warnings[0]);
    }
    {
        // Faces of different sizes, and a refl without a -type.
        Image small(2, 2);
        write_png(dir, "small.png", small);
        const ObjModel model =
            load_with_mtl(dir, "newmtl ball\nrefl -type cube_right small.png\nrefl -type cube_left f.png\n"
                               "refl -type cube_top f.png\nrefl -type cube_bottom f.png\nrefl -type cube_front f.png\n"
                               "refl -type cube_back f.png\nnewmtl plain\nrefl f.png\n");
        ASSERT_EQ(model.materials.size(), 2u);
        EXPECT_FALSE(model.materials[0].reflection_environment);
        EXPECT_TRUE(any_contains(model.warnings, "m.mtl:7: refl of material 'ball': face nx is 4 x 4 pixels"));
        EXPECT_FALSE(model.materials[1].reflection_environment);
        EXPECT_TRUE(any_contains(model.warnings, "m.mtl:9: refl of material 'plain': needs -type sphere"));
    }
}
