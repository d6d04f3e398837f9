// The scene loader: every key into the Scene struct, objects into world space, and an
// InputError with the exact line for each kind of bad input.
#include "scene/scene_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "core/image_file.h"
#include "scene/key_suggestion.h"
#include "scene/obj_loader.h"
#include "test_support.h"

using namespace senca;

namespace {

const std::string& dir() {
    static const std::string d = test::scratch_dir();
    return d;
}

std::string write_scene(const std::string& text, const std::string& name = "scene.toml") {
    return test::write_file(dir(), name, text);
}

// load_scene must throw an InputError naming the file, with this line and this part of the message.
testing::AssertionResult fails_at(const std::string& path, int line, const std::string& part) {
    try {
        load_scene(path);
    } catch (const InputError& e) {
        if (e.file() != path) return testing::AssertionFailure() << "file is " << e.file() << ": " << e.what();
        if (e.line() != line)
            return testing::AssertionFailure() << "line " << e.line() << ", expected " << line << ": " << e.what();
        if (e.message().find(part) == std::string::npos)
            return testing::AssertionFailure() << "message \"" << e.message() << "\" lacks \"" << part << "\"";
        return testing::AssertionSuccess();
    }
    return testing::AssertionFailure() << "no InputError";
}

testing::AssertionResult scene_fails(const std::string& text, int line, const std::string& part) {
    return fails_at(write_scene(text), line, part);
}

void expect_near(const Vec3& a, const Vec3& b, float tolerance = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(a.z, b.z, tolerance);
}

// Every loaded scene keeps these promises to the renderers.
void expect_well_formed(const Scene& s) {
    ASSERT_FALSE(s.materials.empty());
    EXPECT_EQ(s.mesh.material_ids.size(), s.mesh.triangle_count());
    for (uint32_t id : s.mesh.material_ids) ASSERT_LT(id, s.materials.size());
    for (uint32_t i : s.mesh.indices) ASSERT_LT(i, s.mesh.vertex_count());
    if (s.mesh.triangle_count() > 0) {
        ASSERT_TRUE(s.mesh.has_normals());
        for (const Vec3& n : s.mesh.normals) ASSERT_NEAR(length(n), 1.0f, 1e-4f);
    }
}

const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

}  // namespace

// ---- Every key ----

TEST(SceneLoader, EveryKeyParsesIntoTheScene) {
    Scene s = load_scene(write_scene(R"(
[output]
width = 320
height = 200
background = [0.1, 0.2, 0.3]
encoding = "linear"
samples = 4

[camera]
projection = "orthographic"
position = [1, 2, 3]
look_at = [0, 0.5, 0]
up = [0, 0, 1]
fov_y = 60
height = 4.5
near = 0.5
far = 50

[shading]
method = "gouraud"
specular = "blinn"
local_viewer = false
global_ambient = [0.05, 0.06, 0.07]
two_sided = true
interpolation = "screen"
flat = "provoking-vertex"
cull = "back"
clamp = false

[fog]
mode = "exp2"
start = 2
end = 20
density = 0.25
color = [0.5, 0.6, 0.7]
distance = "radial"

[[light]]
type = "directional"
direction = [0, 0, -2]
ambient = [0.1, 0.1, 0.1]
diffuse = [0.9, 0.8, 0.7]
specular = [0.6, 0.5, 0.4]

[[light]]
type = "point"
position = [1, 2, 3]
attenuation = [1, 0.5, 0.25]

[[light]]
type = "spot"
position = [0, 5, 0]
direction = [0, -1, 0]
attenuation = [0, 0, 1]
cutoff = 25
exponent = 12

[[material]]
name = "red"
ambient = [0.1, 0, 0]
diffuse = [0.8, 0, 0]
specular = [1, 1, 1]
shininess = 64
emission = [0.01, 0.02, 0.03]
opacity = 0.5

[[material]]
name = "blue"
diffuse = [0, 0, 1]

[[object]]
mesh = "cube"
material = "blue"
translate = [1, 2, 3]
rotate = [0, 0, 0]
scale = 2
normals = "auto"
crease = 30
)"));
    EXPECT_EQ(s.output.width, 320);
    EXPECT_EQ(s.output.height, 200);
    expect_near(s.output.background, {0.1f, 0.2f, 0.3f});
    EXPECT_EQ(s.output.encoding, Encoding::Linear);
    EXPECT_EQ(s.output.samples, 4);

    EXPECT_EQ(s.camera.projection, Projection::Orthographic);
    expect_near(s.camera.position, {1, 2, 3});
    expect_near(s.camera.look_at, {0, 0.5f, 0});
    expect_near(s.camera.up, {0, 0, 1});
    EXPECT_FLOAT_EQ(s.camera.fov_y_degrees, 60);
    EXPECT_FLOAT_EQ(s.camera.ortho_height, 4.5f);
    EXPECT_FLOAT_EQ(s.camera.near, 0.5f);
    EXPECT_FLOAT_EQ(s.camera.far, 50);

    EXPECT_EQ(s.shading.method, ShadingMethod::Gouraud);
    EXPECT_EQ(s.shading.specular, SpecularModel::Blinn);
    EXPECT_FALSE(s.shading.local_viewer);
    expect_near(s.shading.global_ambient, {0.05f, 0.06f, 0.07f});
    EXPECT_TRUE(s.shading.two_sided);
    EXPECT_EQ(s.shading.interpolation, Interpolation::Screen);
    EXPECT_EQ(s.shading.flat, FlatSource::ProvokingVertex);
    EXPECT_EQ(s.shading.cull, Culling::Back);
    EXPECT_FALSE(s.shading.clamp);

    EXPECT_EQ(s.fog.mode, FogMode::Exp2);
    EXPECT_FLOAT_EQ(s.fog.start, 2);
    EXPECT_FLOAT_EQ(s.fog.end, 20);
    EXPECT_FLOAT_EQ(s.fog.density, 0.25f);
    expect_near(s.fog.color, {0.5f, 0.6f, 0.7f});
    EXPECT_EQ(s.fog.distance, FogDistance::Radial);

    ASSERT_EQ(s.lights.size(), 3u);
    const Light& d = s.lights[0];
    EXPECT_EQ(d.type, LightType::Directional);
    expect_near(d.direction, {0, 0, -1});  // stored normalised
    expect_near(d.ambient, {0.1f, 0.1f, 0.1f});
    expect_near(d.diffuse, {0.9f, 0.8f, 0.7f});
    expect_near(d.specular, {0.6f, 0.5f, 0.4f});
    const Light& p = s.lights[1];
    EXPECT_EQ(p.type, LightType::Point);
    expect_near(p.position, {1, 2, 3});
    EXPECT_FLOAT_EQ(p.constant_attenuation, 1);
    EXPECT_FLOAT_EQ(p.linear_attenuation, 0.5f);
    EXPECT_FLOAT_EQ(p.quadratic_attenuation, 0.25f);
    expect_near(p.ambient, {0, 0, 0});  // defaults
    expect_near(p.diffuse, {1, 1, 1});
    expect_near(p.specular, {1, 1, 1});
    const Light& sp = s.lights[2];
    EXPECT_EQ(sp.type, LightType::Spot);
    expect_near(sp.position, {0, 5, 0});
    expect_near(sp.direction, {0, -1, 0});
    EXPECT_FLOAT_EQ(sp.constant_attenuation, 0);
    EXPECT_FLOAT_EQ(sp.quadratic_attenuation, 1);
    EXPECT_FLOAT_EQ(sp.cutoff_degrees, 25);
    EXPECT_FLOAT_EQ(sp.exponent, 12);

    ASSERT_EQ(s.materials.size(), 2u);
    const Material& red = s.materials[0];
    EXPECT_EQ(red.name, "red");
    expect_near(red.ambient, {0.1f, 0, 0});
    expect_near(red.diffuse, {0.8f, 0, 0});
    expect_near(red.specular, {1, 1, 1});
    EXPECT_FLOAT_EQ(red.shininess, 64);
    expect_near(red.emission, {0.01f, 0.02f, 0.03f});
    EXPECT_FLOAT_EQ(red.opacity, 0.5f);
    const Material& blue = s.materials[1];
    expect_near(blue.ambient, {0.2f, 0.2f, 0.2f});  // the Material struct's (OpenGL's) defaults
    expect_near(blue.specular, {0, 0, 0});
    EXPECT_FLOAT_EQ(blue.shininess, 0);

    EXPECT_EQ(s.mesh.triangle_count(), 12u);
    for (uint32_t id : s.mesh.material_ids) EXPECT_EQ(id, 1u);
    Bounds b = mesh_bounds(s.mesh);
    expect_near(b.lo, {-1, 0, 1});
    expect_near(b.hi, {3, 4, 5});
    expect_well_formed(s);
}

TEST(SceneLoader, DefaultsWhenTablesAreAbsent) {
    std::string path = write_scene("[[object]]\nmesh = \"cube\"\n");
    Scene s = load_scene(path);
    EXPECT_EQ(s.source, path);
    OutputSettings o;
    ShadingSettings sh;
    EXPECT_EQ(s.output.width, o.width);
    EXPECT_EQ(s.output.height, o.height);
    EXPECT_EQ(s.output.encoding, Encoding::Srgb);
    EXPECT_EQ(s.output.samples, 1);
    EXPECT_EQ(s.shading.method, sh.method);
    EXPECT_EQ(s.fog.mode, FogMode::None);
    EXPECT_TRUE(s.lights.empty());
    // No [[material]]: the primitive gets the default grey plastic.
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].name, "default");
    expect_near(s.materials[0].diffuse, Vec3(0.6f));
    expect_near(s.materials[0].specular, Vec3(0.4f));
    EXPECT_FLOAT_EQ(s.materials[0].shininess, 32);
    expect_well_formed(s);
}

TEST(SceneLoader, IntegersAreAcceptedWhereNumbersAre) {
    Scene s = load_scene(write_scene("[output]\nbackground = [1, 0, 1]\n[camera]\nfov_y = 90\nnear = 1\nfar = 10\n"));
    expect_near(s.output.background, {1, 0, 1});
    EXPECT_FLOAT_EQ(s.camera.fov_y_degrees, 90);
    EXPECT_FLOAT_EQ(s.camera.near, 1);
}

TEST(SceneLoader, LightDefaultsPerType) {
    Scene s = load_scene(write_scene(
        "[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -3, 0]\n"
        "[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\n"
        "[[light]]\ntype = \"directional\"\ndirection = [1, 1, 0]\n"));
    ASSERT_EQ(s.lights.size(), 3u);
    EXPECT_FLOAT_EQ(s.lights[0].cutoff_degrees, 30);  // a spot light's default cone
    EXPECT_FLOAT_EQ(s.lights[0].exponent, 0);
    EXPECT_FLOAT_EQ(s.lights[0].constant_attenuation, 1);
    EXPECT_FLOAT_EQ(s.lights[0].linear_attenuation, 0);
    EXPECT_FLOAT_EQ(s.lights[0].quadratic_attenuation, 0);
    expect_near(s.lights[0].direction, {0, -1, 0});
    EXPECT_FLOAT_EQ(s.lights[1].cutoff_degrees, 180);  // OpenGL's "not a spot"
    expect_near(s.lights[2].direction, {std::sqrt(0.5f), std::sqrt(0.5f), 0});
}

TEST(SceneLoader, InlineTablesWorkLikeHeaders) {
    Scene s = load_scene(write_scene("output = { width = 100, height = 50 }\nlight = [{ type = \"point\", position = [1, 1, 1] }]\n"));
    EXPECT_EQ(s.output.width, 100);
    EXPECT_EQ(s.output.height, 50);
    ASSERT_EQ(s.lights.size(), 1u);
}

TEST(SceneLoader, ZeroObjectsIsAnEmptyScene) {
    Scene s = load_scene(write_scene("[output]\nbackground = [0.2, 0.2, 0.2]\n"));
    EXPECT_EQ(s.mesh.triangle_count(), 0u);
    EXPECT_FALSE(s.materials.empty());
}

TEST(SceneLoader, EmptyFileIsAnEmptyScene) {
    Scene s = load_scene(write_scene(""));
    EXPECT_EQ(s.mesh.triangle_count(), 0u);
    EXPECT_FALSE(s.materials.empty());
}

// docs/scene-format.md's complete example: tests/docs_examples_test.cpp loads and draws it.

// ---- Objects and transforms ----

TEST(SceneLoader, CubeScaledAndTranslatedHasTheExpectedBounds) {
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"cube\"\nscale = [2, 1, 1]\ntranslate = [1, 2, 3]\n"));
    Bounds b = mesh_bounds(s.mesh);
    expect_near(b.lo, {-1, 1, 2});
    expect_near(b.hi, {3, 3, 4});
    expect_well_formed(s);
}

TEST(SceneLoader, NormalsStayUnitAndPerpendicularAfterNonUniformScale) {
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"cube\"\nscale = [3, 1, 0.5]\nrotate = [30, 45, 60]\n"));
    expect_well_formed(s);
    for (size_t t = 0; t < s.mesh.triangle_count(); ++t) {
        Vec3 a = s.mesh.positions[s.mesh.indices[3 * t]];
        Vec3 b = s.mesh.positions[s.mesh.indices[3 * t + 1]];
        Vec3 c = s.mesh.positions[s.mesh.indices[3 * t + 2]];
        Vec3 face = normalize(cross(b - a, c - a));
        for (int k = 0; k < 3; ++k) {
            const Vec3& n = s.mesh.normals[s.mesh.indices[3 * t + k]];
            EXPECT_NEAR(length(n), 1.0f, 1e-5f);
            EXPECT_NEAR(dot(n, b - a), 0.0f, 1e-4f);  // perpendicular to the face's edges
            EXPECT_NEAR(dot(n, c - a), 0.0f, 1e-4f);
            EXPECT_GT(dot(n, face), 0.999f);  // and on its front side
        }
    }
}

TEST(SceneLoader, SphereNormalsFollowTheEllipsoid) {
    // A unit sphere scaled by (a, b, c): the exact normal at p is normalize(p.x/a^2, p.y/b^2, p.z/c^2).
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"sphere\"\nsubdivisions = 2\nscale = [2, 1, 0.5]\n"));
    expect_well_formed(s);
    for (size_t i = 0; i < s.mesh.vertex_count(); ++i) {
        Vec3 p = s.mesh.positions[i];
        Vec3 exact = normalize({p.x / 4, p.y / 1, p.z / 0.25f});
        EXPECT_GT(dot(s.mesh.normals[i], exact), 0.999f);
    }
}

TEST(SceneLoader, ScaleThenRotateThenTranslate) {
    // T * Rz * Ry * Rx * S: x is scaled first, then x rotates to y about z, then the translation.
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"cube\"\nscale = [2, 1, 1]\nrotate = [0, 0, 90]\ntranslate = [10, 0, 0]\n"));
    Bounds b = mesh_bounds(s.mesh);
    expect_near(b.lo, {9, -2, -1}, 1e-4f);
    expect_near(b.hi, {11, 2, 1}, 1e-4f);
}

TEST(SceneLoader, RotationsApplyAboutXThenYThenZ) {
    // The plane faces +y. Rx(90) turns +y to +z; Ry(90) then turns +z to +x; Rz(90) turns +x to +y.
    auto normal_after = [](const std::string& rotate) {
        Scene s = load_scene(write_scene("[[object]]\nmesh = \"plane\"\nrotate = " + rotate + "\n", "rotate.toml"));
        return s.mesh.normals.at(0);
    };
    expect_near(normal_after("[90, 0, 0]"), {0, 0, 1});
    expect_near(normal_after("[90, 90, 0]"), {1, 0, 0});
    expect_near(normal_after("[90, 90, 90]"), {0, 1, 0});
}

TEST(SceneLoader, ScaleAsOneNumberIsUniform) {
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"cube\"\nscale = 0.5\n"));
    Bounds b = mesh_bounds(s.mesh);
    expect_near(b.lo, Vec3(-0.5f));
    expect_near(b.hi, Vec3(0.5f));
}

TEST(SceneLoader, ObjectsAreConcatenatedWithTheirMaterials) {
    Scene s = load_scene(write_scene(
        "[[material]]\nname = \"a\"\n[[material]]\nname = \"b\"\n"
        "[[object]]\nmesh = \"cube\"\n"
        "[[object]]\nmesh = \"cube\"\nmaterial = \"b\"\ntranslate = [5, 0, 0]\n"));
    ASSERT_EQ(s.mesh.triangle_count(), 24u);
    for (size_t t = 0; t < 12; ++t) EXPECT_EQ(s.mesh.material_ids[t], 0u);  // no material: the scene's first
    for (size_t t = 12; t < 24; ++t) EXPECT_EQ(s.mesh.material_ids[t], 1u);
    EXPECT_EQ(s.materials.size(), 2u);
    expect_well_formed(s);
}

TEST(SceneLoader, ObjPathIsRelativeToTheSceneFile) {
    std::string d = test::scratch_dir();
    test::write_file(d, "scenes/meshes/tri.obj", kTriangleObj);
    Scene s = load_scene(test::write_file(d, "scenes/s.toml", "[[object]]\nmesh = \"meshes/tri.obj\"\n"));
    EXPECT_EQ(s.mesh.triangle_count(), 1u);
    expect_well_formed(s);  // no vn: normals were computed
    expect_near(s.mesh.normals[0], {0, 0, 1});
}

TEST(SceneLoader, ObjKeepsItsMtlMaterialsWithUniqueNames) {
    std::string d = test::scratch_dir();
    test::write_file(d, "m.mtl", "newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\n");
    test::write_file(d, "m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl green\nf 1 2 3\nusemtl red\nf 2 4 3\n");
    Scene s = load_scene(test::write_file(d, "s.toml",
                                          "[[material]]\nname = \"red\"\ndiffuse = [0.5, 0, 0]\n"
                                          "[[object]]\nmesh = \"m.obj\"\n"));
    expect_well_formed(s);
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_EQ(s.materials[0].name, "red");
    EXPECT_EQ(s.materials[1].name, "red#2");  // the MTL's red, renamed since the scene has one
    EXPECT_EQ(s.materials[2].name, "green");
    ASSERT_EQ(s.mesh.material_ids.size(), 2u);
    EXPECT_EQ(s.materials[s.mesh.material_ids[0]].name, "green");
    expect_near(s.materials[s.mesh.material_ids[0]].diffuse, {0, 1, 0});
    EXPECT_EQ(s.materials[s.mesh.material_ids[1]].name, "red#2");
    expect_near(s.materials[s.mesh.material_ids[1]].diffuse, {1, 0, 0});
}

TEST(SceneLoader, ObjectMaterialOverridesTheMtl) {
    std::string d = test::scratch_dir();
    test::write_file(d, "m.mtl", "newmtl red\nKd 1 0 0\n");
    test::write_file(d, "m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
    Scene s = load_scene(test::write_file(d, "s.toml", "[[material]]\nname = \"gold\"\n[[object]]\nmesh = \"m.obj\"\nmaterial = \"gold\"\n"));
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.mesh.material_ids, std::vector<uint32_t>{0});
}

TEST(SceneLoader, AutoNormalsKeepTheFilesAndOtherModesRecompute) {
    std::string d = test::scratch_dir();
    // A flat triangle whose file normals deliberately point sideways.
    test::write_file(d, "n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1 0 0\nf 1//1 2//1 3//1\n");
    Scene keep = load_scene(test::write_file(d, "auto.toml", "[[object]]\nmesh = \"n.obj\"\n"));
    expect_near(keep.mesh.normals[0], {1, 0, 0});
    for (const char* mode : {"uniform", "area", "angle"}) {
        Scene s = load_scene(test::write_file(d, "re.toml", std::string("[[object]]\nmesh = \"n.obj\"\nnormals = \"") + mode + "\"\n"));
        for (const Vec3& n : s.mesh.normals) expect_near(n, {0, 0, 1});
    }
}

TEST(SceneLoader, EveryPrimitiveLoads) {
    for (const char* mesh : {"sphere", "uv-sphere", "plane", "cube", "torus", "teapot"}) {
        SCOPED_TRACE(mesh);
        Scene s = load_scene(write_scene(std::string("[[object]]\nmesh = \"") + mesh + "\"\n", "primitive.toml"));
        EXPECT_GT(s.mesh.triangle_count(), 0u);
        expect_well_formed(s);
    }
    Scene s = load_scene(write_scene(
        "[[object]]\nmesh = \"sphere\"\nsubdivisions = 0\n"
        "[[object]]\nmesh = \"uv-sphere\"\nsegments = 8\nrings = 4\n"
        "[[object]]\nmesh = \"plane\"\ndivisions = 3\n"
        "[[object]]\nmesh = \"torus\"\nmajor = 2\nminor = 0.5\nsegments = 6\nsides = 5\n"
        "[[object]]\nmesh = \"teapot\"\ntessellation = 2\n",
        "parameters.toml"));
    expect_well_formed(s);
}

// ---- Bare meshes and framing ----

TEST(SceneLoader, ObjAsSceneIsLitFramedAndGrey) {
    std::string path = test::write_file(test::scratch_dir(), "bare.obj", kTriangleObj);
    Scene s = load_scene(path);
    expect_well_formed(s);
    ASSERT_EQ(s.materials.size(), 1u);
    expect_near(s.materials[0].ambient, Vec3(0.2f));
    expect_near(s.materials[0].diffuse, Vec3(0.6f));
    expect_near(s.materials[0].specular, Vec3(0.4f));
    EXPECT_FLOAT_EQ(s.materials[0].shininess, 32);
    ASSERT_EQ(s.lights.size(), 3u);
    for (const Light& l : s.lights) {
        EXPECT_EQ(l.type, LightType::Directional);
        EXPECT_NEAR(length(l.direction), 1.0f, 1e-5f);
    }
    // Key light: white and the brightest; it comes from the camera's side, so it lights what the camera sees.
    expect_near(s.lights[0].diffuse, {1, 1, 1});
    EXPECT_GT(s.lights[0].diffuse.x, s.lights[1].diffuse.x);
    EXPECT_GT(dot(s.lights[0].direction, s.camera.forward()), 0);
    EXPECT_LT(dot(s.lights[2].direction, s.camera.forward()), 0);  // the back light shines towards the camera
    EXPECT_LT(s.lights[2].direction.y, 0);                          // from above
    EXPECT_LT(s.shading.global_ambient.x, 0.2f);
    expect_near(s.camera.look_at, {0.5f, 0.5f, 0});
}

TEST(SceneLoader, ObjAsSceneKeepsMtlMaterials) {
    std::string d = test::scratch_dir();
    test::write_file(d, "c.mtl", "newmtl clay\nKd 0.7 0.4 0.3\n");
    Scene s = load_scene(test::write_file(d, "c.obj", std::string("mtllib c.mtl\nusemtl clay\n") + kTriangleObj));
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].name, "clay");
    expect_well_formed(s);
}

namespace {
// Every vertex projects inside the image and between near and far.
void expect_in_view(const Scene& s) {
    float aspect = float(s.output.width) / float(s.output.height);
    Mat4 clip = s.camera.projection_matrix(aspect) * s.camera.view();
    for (const Vec3& p : s.mesh.positions) {
        Vec4 c = clip * Vec4(p, 1);
        ASSERT_GT(c.w, 0);
        EXPECT_LE(std::fabs(c.x / c.w), 1.0f);
        EXPECT_LE(std::fabs(c.y / c.w), 1.0f);
        EXPECT_LE(std::fabs(c.z / c.w), 1.0f);
    }
}
}  // namespace

TEST(SceneLoader, FrameCameraPutsTheBoundingSphereInView) {
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"sphere\"\nscale = 3\ntranslate = [10, -4, 2]\n"));
    EXPECT_GT(s.camera.near, 0);
    EXPECT_LT(s.camera.near, s.camera.far);
    expect_near(s.camera.look_at, {10, -4, 2}, 1e-3f);
    expect_in_view(s);
    // The sphere fills the view: its angular radius is most of the half field of view.
    float distance = length(s.camera.position - s.camera.look_at);
    float angular = degrees(std::asin(3.0f / distance));
    EXPECT_LT(angular, s.camera.fov_y_degrees / 2);
    EXPECT_GT(angular, 0.8f * s.camera.fov_y_degrees / 2);
    // From the pleasant direction: in front, a little above and to the right.
    Vec3 from = normalize(s.camera.position - s.camera.look_at);
    expect_near(from, normalize(Vec3{0.35f, 0.25f, 1}), 1e-4f);
}

TEST(SceneLoader, FrameCameraFitsAPortraitImage) {
    Scene s = load_scene(write_scene("[output]\nwidth = 200\nheight = 800\n[[object]]\nmesh = \"torus\"\nscale = [5, 1, 5]\n"));
    expect_in_view(s);
}

TEST(SceneLoader, FrameCameraDirectly) {
    Scene s;
    s.mesh = load_obj(test::write_file(test::scratch_dir(), "far.obj", "v 100 0 0\nv 101 0 0\nv 100 1 0\nf 1 2 3\n")).mesh;
    frame_camera(s);
    expect_in_view(s);
    Scene empty;
    frame_camera(empty);  // nothing to frame: the camera stays as it was
    expect_near(empty.camera.position, Camera{}.position);
}

TEST(SceneLoader, TheBunnyAsASceneIsInView) {
    if (!test::file_exists(test::bunny_obj())) GTEST_SKIP() << "bunny not converted (ninja bunny)";
    Scene s = load_scene(test::bunny_obj());
    expect_well_formed(s);
    expect_in_view(s);
}

TEST(SceneLoader, ACameraTableIsNotReframed) {
    Scene s = load_scene(write_scene("[camera]\nposition = [0, 0, 9]\n[[object]]\nmesh = \"cube\"\ntranslate = [50, 0, 0]\n"));
    expect_near(s.camera.position, {0, 0, 9});
}

// ---- Key suggestions ----

TEST(KeySuggestion, EditDistanceCountsTranspositionsOnce) {
    EXPECT_EQ(edit_distance("diffuse", "diffuse"), 0u);
    EXPECT_EQ(edit_distance("difuse", "diffuse"), 1u);
    EXPECT_EQ(edit_distance("ouptut", "output"), 1u);
    EXPECT_EQ(edit_distance("", "abc"), 3u);
    EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

TEST(KeySuggestion, NearestOrNothing) {
    const std::string_view keys[] = {"ambient", "diffuse", "specular", "shininess"};
    EXPECT_EQ(nearest_key("difuse", keys), "diffuse");
    EXPECT_EQ(nearest_key("Specular", keys), "specular");
    EXPECT_EQ(nearest_key("shinyness", keys), "shininess");
    EXPECT_FALSE(nearest_key("colour", keys).has_value());
    EXPECT_EQ(nearest_key("spec", keys), "specular");  // a prefix, too far by edits
    const std::string_view types[] = {"directional", "point", "spot"};
    EXPECT_EQ(nearest_key("spotlight", types), "spot");
    EXPECT_FALSE(nearest_key("lamp", types).has_value());
}

// ---- Errors: files ----

TEST(SceneLoaderErrors, MissingSceneFile) {
    EXPECT_TRUE(fails_at(dir() + "/nowhere.toml", 0, "cannot open file"));
}

TEST(SceneLoaderErrors, UnsupportedInputType) {
    EXPECT_TRUE(fails_at(test::write_file(dir(), "mesh.xyz1", "ply\n"), 0, "unsupported input type '.xyz1'"));
    EXPECT_TRUE(fails_at(test::write_file(dir(), "mesh.ply", "ply\n"), 0, "cannot read mesh:"));
}

TEST(SceneLoaderErrors, MissingObjAsScene) { EXPECT_TRUE(fails_at(dir() + "/nowhere.obj", 0, "cannot open file")); }

TEST(SceneLoaderErrors, MessageIsFileColonLineColonWhat) {
    std::string path = write_scene("[output]\nwidth = \"big\"\n", "format.toml");
    try {
        load_scene(path);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), path + ":2: 'width' in [output] must be an integer, not a string");
    }
}

// ---- Errors: TOML and keys ----

TEST(SceneLoaderErrors, SyntaxError) {
    EXPECT_TRUE(scene_fails("[output]\nwidth = 640\nheight = \n", 3, "TOML syntax error"));
}

TEST(SceneLoaderErrors, DuplicateKeyIsASyntaxError) {
    EXPECT_TRUE(scene_fails("[output]\nwidth = 640\nwidth = 320\n", 3, "TOML syntax error"));
}

TEST(SceneLoaderErrors, UnknownKeySuggestsTheNearest) {
    EXPECT_TRUE(scene_fails("[[material]]\nname = \"m\"\ndifuse = [1, 0, 0]\n", 3,
                            "unknown key 'difuse' in [[material]]; did you mean 'diffuse'?"));
}

TEST(SceneLoaderErrors, UnknownKeyReportsTheEarliestInTheFile) {
    // Tables iterate in key order; the message must still point at the first mistake in the file.
    EXPECT_TRUE(scene_fails("[camera]\nzoom = 2\naperture = 1\n", 2, "unknown key 'zoom' in [camera]"));
}

TEST(SceneLoaderErrors, UnknownKeyWithoutASuggestionListsTheValidOnes) {
    EXPECT_TRUE(scene_fails("[fog]\nthickness = 2\n", 2, "unknown key 'thickness' in [fog] (valid keys: mode, start"));
}

TEST(SceneLoaderErrors, MisspeltTableName) {
    EXPECT_TRUE(scene_fails("# scene\n[ouptut]\nwidth = 640\n", 2, "unknown table 'ouptut'; did you mean 'output'?"));
}

TEST(SceneLoaderErrors, MisspeltArrayOfTablesName) {
    EXPECT_TRUE(scene_fails("[[lights]]\ntype = \"point\"\n", 1, "unknown table 'lights'; did you mean 'light'?"));
}

TEST(SceneLoaderErrors, KeyOutsideItsTable) {
    EXPECT_TRUE(scene_fails("width = 640\n[output]\nheight = 480\n", 1,
                            "unknown key 'width' at the top level; did you mean to put it under [output]?"));
}

TEST(SceneLoaderErrors, UnknownKeyInANestedTable) {
    EXPECT_TRUE(scene_fails("[output]\nwidth = 10\n[output.extra]\nx = 1\n", 3, "unknown key 'extra' in [output]"));
}

TEST(SceneLoaderErrors, SingleTableWhereAnArrayIsExpected) {
    EXPECT_TRUE(scene_fails("\n[light]\ntype = \"point\"\n", 2, "'light' must be an array of tables ([[light]]), not a table"));
}

TEST(SceneLoaderErrors, ArrayWhereATableIsExpected) {
    EXPECT_TRUE(scene_fails("output = 5\n", 1, "'output' must be a table ([output]), not an integer"));
}

// ---- Errors: types, lengths, ranges, NaN ----

TEST(SceneLoaderErrors, WrongTypeNamesKeyAndExpectedType) {
    EXPECT_TRUE(scene_fails("[output]\nwidth = \"big\"\n", 2, "'width' in [output] must be an integer, not a string"));
}

TEST(SceneLoaderErrors, FloatWhereAnIntegerIsExpected) {
    EXPECT_TRUE(scene_fails("[output]\nheight = 480.5\n", 2, "'height' in [output] must be an integer, not a floating-point number"));
}

TEST(SceneLoaderErrors, WrongTypeForAVector) {
    EXPECT_TRUE(scene_fails("[camera]\nposition = 5\n", 2, "'position' in [camera] must be an array of 3 numbers, not an integer"));
}

TEST(SceneLoaderErrors, WrongTypeForABoolean) {
    EXPECT_TRUE(scene_fails("[shading]\ntwo_sided = 1\n", 2, "'two_sided' in [shading] must be true or false, not an integer"));
}

TEST(SceneLoaderErrors, WrongTypeForAString) {
    EXPECT_TRUE(scene_fails("[shading]\nmethod = 3\n", 2, "'method' in [shading] must be a string, not an integer"));
}

TEST(SceneLoaderErrors, ArrayOfTheWrongLength) {
    EXPECT_TRUE(scene_fails("[camera]\nposition = [1, 2]\n", 2, "'position' in [camera] must be an array of 3 numbers (got 2 elements)"));
}

TEST(SceneLoaderErrors, ArrayElementOfTheWrongTypeOnItsOwnLine) {
    EXPECT_TRUE(scene_fails("[output]\nbackground = [\n  0.1,\n  0.2,\n  \"blue\",\n]\n", 5,
                            "'background' in [output] must be an array of 3 numbers; element 3 is a string"));
}

TEST(SceneLoaderErrors, WidthOutOfRange) {
    EXPECT_TRUE(scene_fails("[output]\nwidth = 0\n", 2, "'width' in [output] must be an integer in 1..16384 (got 0)"));
    EXPECT_TRUE(scene_fails("[output]\nheight = 16385\n", 2, "must be an integer in 1..16384 (got 16385)"));
}

TEST(SceneLoaderErrors, TooManyPixels) {
    EXPECT_TRUE(scene_fails("[output]\nwidth = 16384\nheight = 8192\n", 3, "is over 67108864 pixels"));
}

TEST(SceneLoaderErrors, SamplesMustBe1Or4Or16) {
    EXPECT_TRUE(scene_fails("[output]\nsamples = 2\n", 2, "'samples' in [output] must be 1, 4 or 16 (got 2)"));
}

TEST(SceneLoaderErrors, EnumValueWithSuggestion) {
    EXPECT_TRUE(scene_fails("[shading]\nmethod = \"phog\"\n", 2,
                            "'method' in [shading] must be \"flat\", \"gouraud\" or \"phong\" (got \"phog\"); did you mean \"phong\"?"));
}

TEST(SceneLoaderErrors, FovOutOfRange) {
    EXPECT_TRUE(scene_fails("[camera]\nfov_y = 180\n", 2, "'fov_y' in [camera] must be > 0 and < 180 (got 180)"));
    EXPECT_TRUE(scene_fails("[camera]\nfov_y = 0\n", 2, "must be > 0 and < 180 (got 0)"));
}

TEST(SceneLoaderErrors, NearMustBePositive) {
    EXPECT_TRUE(scene_fails("[camera]\nnear = 0\n", 2, "'near' in [camera] must be > 0 (got 0)"));
}

TEST(SceneLoaderErrors, FarMustExceedNear) {
    EXPECT_TRUE(scene_fails("[camera]\nnear = 5\nfar = 5\n", 3, "'far' in [camera] must be greater than 'near'"));
}

TEST(SceneLoaderErrors, OrthographicHeightMustBePositive) {
    EXPECT_TRUE(scene_fails("[camera]\nheight = -1\n", 2, "'height' in [camera] must be > 0 (got -1)"));
}

TEST(SceneLoaderErrors, CameraPositionEqualsLookAt) {
    EXPECT_TRUE(scene_fails("[camera]\nposition = [1, 1, 1]\nlook_at = [1, 1, 1]\n", 3, "'position' and 'look_at' in [camera] must differ"));
}

TEST(SceneLoaderErrors, CameraUpParallelToView) {
    EXPECT_TRUE(scene_fails("[camera]\nposition = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 2, 0]\n", 4,
                            "'up' in [camera] must not be zero or parallel to the view direction"));
}

TEST(SceneLoaderErrors, NanNumber) {
    EXPECT_TRUE(scene_fails("[camera]\nfov_y = nan\n", 2, "'fov_y' in [camera] must be a finite number (got nan)"));
}

TEST(SceneLoaderErrors, InfinityInAVector) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"cube\"\ntranslate = [0, -inf, 0]\n", 3,
                            "'translate' in [[object]] must be a finite number (got -inf)"));
}

TEST(SceneLoaderErrors, NumberBeyondFloatRange) {
    EXPECT_TRUE(scene_fails("[fog]\nstart = 1e300\n", 2, "'start' in [fog] must be a finite number (got 1e+300)"));
}

TEST(SceneLoaderErrors, NegativeColour) {
    EXPECT_TRUE(scene_fails("[output]\nbackground = [0, -0.5, 0]\n", 2, "'background' in [output] components must be in [0, 1e+06] (got -0.5)"));
}

TEST(SceneLoaderErrors, LinearFogNeedsDistinctStartAndEnd) {
    EXPECT_TRUE(scene_fails("[fog]\nmode = \"linear\"\nstart = 3\nend = 3\n", 4, "'end' and 'start' in [fog] must differ for linear fog"));
}

TEST(SceneLoaderErrors, NegativeFogDensity) {
    EXPECT_TRUE(scene_fails("[fog]\nmode = \"exp\"\ndensity = -1\n", 3, "'density' in [fog] must be in [0, 1e+06] (got -1)"));
}

// ---- Errors: lights ----

TEST(SceneLoaderErrors, LightWithoutType) {
    EXPECT_TRUE(scene_fails("\n[[light]]\nposition = [0, 1, 0]\n", 2, "[[light]] needs a 'type'"));
}

TEST(SceneLoaderErrors, UnknownLightType) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"spotlight\"\n", 2, "(got \"spotlight\"); did you mean \"spot\"?"));
}

TEST(SceneLoaderErrors, PointLightWithoutPosition) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"point\"\n", 1, "a point light needs a 'position'"));
}

TEST(SceneLoaderErrors, SpotLightWithoutDirection) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\n", 1, "a spot light needs a 'direction'"));
}

TEST(SceneLoaderErrors, ZeroDirection) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"directional\"\ndirection = [0, 0, 0]\n", 3,
                            "'direction' in [[light]] must not be the zero vector"));
}

TEST(SceneLoaderErrors, AttenuationOnADirectionalLight) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\nattenuation = [1, 0, 0]\n", 4,
                            "'attenuation' does not apply to a directional light"));
}

TEST(SceneLoaderErrors, PositionOnADirectionalLight) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\nposition = [1, 0, 0]\n", 4,
                            "'position' does not apply to a directional light"));
}

TEST(SceneLoaderErrors, CutoffOnAPointLight) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\ncutoff = 20\n", 4,
                            "'cutoff' does not apply to a point light (only spot lights have a cone)"));
}

TEST(SceneLoaderErrors, DirectionOnAPointLight) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\n", 4,
                            "'direction' does not apply to a point light"));
}

TEST(SceneLoaderErrors, AttenuationAllZero) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\nattenuation = [0, 0, 0]\n", 4,
                            "'attenuation' in [[light]] must not be all zero"));
}

TEST(SceneLoaderErrors, NegativeAttenuation) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\nattenuation = [1, -0.1, 0]\n", 4,
                            "'attenuation' in [[light]] components must be >= 0 (got -0.1)"));
}

TEST(SceneLoaderErrors, SpotCutoffOutOfRange) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\ncutoff = 91\n", 5,
                            "'cutoff' in [[light]] must be in [0, 90] (got 91)"));
}

TEST(SceneLoaderErrors, SpotInnerCutoff) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\ncutoff = 20\n"
                            "inner_cutoff = 25\n", 6,
                            "'inner_cutoff' in [[light]] must be smaller than 'cutoff' (20): the penumbra lies between them"));
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\ninner_cutoff = 5\n", 4,
                            "'inner_cutoff' does not apply to a point light (only spot lights have a cone)"));
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\n"
                            "inner_cutoff = -1\n", 5, "'inner_cutoff' in [[light]] must be in [0, 90] (got -1)"));
}

TEST(SceneLoaderErrors, HeightFogKeys) {
    EXPECT_TRUE(scene_fails("[fog]\nmode = \"exp\"\nfalloff = 0.5\n", 3,
                            "'falloff' in [fog] applies to mode = \"height\" only"));
    EXPECT_TRUE(scene_fails("[fog]\nmode = \"height\"\nstart = 2\n", 3,
                            "'start' in [fog] does not apply to height fog"));
    EXPECT_TRUE(scene_fails("[fog]\nmode = \"height\"\nfalloff = -1\n", 3, "'falloff' in [fog] must be in [0, 1e+06]"));
    Scene s = load_scene(write_scene("[fog]\nmode = \"height\"\nheight = 2\nfalloff = 0.25\ndensity = 0.1\n"));
    EXPECT_EQ(s.fog.mode, FogMode::Height);
    EXPECT_FLOAT_EQ(s.fog.height, 2);
    EXPECT_FLOAT_EQ(s.fog.falloff, 0.25f);
}

TEST(SceneLoaderErrors, MetallicNeedsMetallicRoughness) {
    EXPECT_TRUE(scene_fails("[[material]]\nname = \"m\"\nbsdf = \"conductor\"\nmetallic = 1\n", 4,
                            "'metallic' applies to bsdf = \"metallic-roughness\" only"));
    EXPECT_TRUE(scene_fails("[[material]]\nname = \"m\"\nbsdf = \"metallic-roughness\"\nmetallic = 2\n", 4,
                            "'metallic' in [[material]] must be in [0, 1] (got 2)"));
    Scene s = load_scene(write_scene("[[material]]\nname = \"m\"\nbsdf = \"metallic-roughness\"\nmetallic = 0.5\n"
                                     "[[material]]\nname = \"n\"\nbsdf = \"oren-nayar\"\n"));
    EXPECT_EQ(s.materials[0].bsdf, ScatteringModel::MetallicRoughness);
    EXPECT_FLOAT_EQ(s.materials[0].metallic, 0.5f);
    EXPECT_EQ(s.materials[1].bsdf, ScatteringModel::OrenNayar);
}

TEST(SceneLoader, SpotInnerCutoff) {
    Scene s = load_scene(write_scene("[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\ncutoff = 40\n"
                                     "inner_cutoff = 25\n"));
    EXPECT_FLOAT_EQ(s.lights[0].inner_cutoff_degrees, 25);
    EXPECT_TRUE(s.lights[0].has_penumbra());
}

TEST(SceneLoaderErrors, SpotExponentOutOfRange) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\nexponent = 129\n", 5,
                            "'exponent' in [[light]] must be in [0, 128] (got 129)"));
}

TEST(SceneLoaderErrors, ErrorInTheSecondLightPointsAtIt) {
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\n\n[[light]]\ntype = \"point\"\nposition = [0, 1]\n", 7,
                            "'position' in [[light]] must be an array of 3 numbers (got 2 elements)"));
}

// ---- Errors: materials ----

TEST(SceneLoaderErrors, MaterialWithoutName) {
    EXPECT_TRUE(scene_fails("[[material]]\ndiffuse = [1, 0, 0]\n", 1, "[[material]] needs a 'name'"));
}

TEST(SceneLoaderErrors, DuplicateMaterial) {
    EXPECT_TRUE(scene_fails("[[material]]\nname = \"red\"\n[[material]]\nname = \"red\"\n", 4,
                            "duplicate material name 'red' (first defined on line 2)"));
}

TEST(SceneLoaderErrors, NegativeShininess) {
    EXPECT_TRUE(scene_fails("[[material]]\nname = \"m\"\nshininess = -1\n", 3, "'shininess' in [[material]] must be >= 0 (got -1)"));
}

// ---- Errors: objects ----

TEST(SceneLoaderErrors, ObjectWithoutMesh) {
    EXPECT_TRUE(scene_fails("[[object]]\ntranslate = [1, 2, 3]\n", 1, "[[object]] needs a 'mesh'"));
}

TEST(SceneLoaderErrors, UnknownPrimitiveSuggestsTheNearest) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"spher\"\n", 2, "unknown mesh \"spher\"; did you mean \"sphere\"?"));
}

TEST(SceneLoaderErrors, MissingMeshFile) {
    EXPECT_TRUE(scene_fails("[[object]]\n\nmesh = \"missing.obj\"\n", 3, "cannot open mesh file 'missing.obj'"));
}

TEST(SceneLoaderErrors, UnknownMaterial) {
    EXPECT_TRUE(scene_fails("[[material]]\nname = \"gold\"\n[[object]]\nmesh = \"cube\"\nmaterial = \"glod\"\n", 5,
                            "unknown material 'glod'; did you mean 'gold'?"));
}

TEST(SceneLoaderErrors, UnknownMaterialWithNoneDefined) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"cube\"\nmaterial = \"gold\"\n", 3,
                            "unknown material 'gold' (the scene defines no [[material]])"));
}

TEST(SceneLoaderErrors, KeyOfAnotherPrimitive) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"cube\"\nsubdivisions = 2\n", 3,
                            "'subdivisions' does not apply to mesh \"cube\" (it takes no parameters)"));
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"sphere\"\ntessellation = 2\n", 3,
                            "'tessellation' does not apply to mesh \"sphere\" (it takes subdivisions)"));
}

TEST(SceneLoaderErrors, PrimitiveKeyOnAFile) {
    test::write_file(dir(), "tri.obj", kTriangleObj);
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"tri.obj\"\nsegments = 8\n", 3, "only built-in primitives take parameters"));
}

TEST(SceneLoaderErrors, SubdivisionsOutOfRange) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"sphere\"\nsubdivisions = 9\n", 3,
                            "'subdivisions' in [[object]] must be an integer in 0..8 (got 9)"));
}

TEST(SceneLoaderErrors, TeapotTessellationOutOfRange) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"teapot\"\ntessellation = 0\n", 3, "must be an integer in 1..64 (got 0)"));
}

TEST(SceneLoaderErrors, TorusMinorNotBelowMajor) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"torus\"\nmajor = 1\nminor = 1\n", 4, "'minor' in [[object]] must be less than 'major'"));
}

TEST(SceneLoaderErrors, ZeroScale) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"cube\"\nscale = [1, 0, 1]\n", 3, "'scale' in [[object]] must not be zero in any component"));
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"cube\"\nscale = 0\n", 3, "must not be zero"));
}

TEST(SceneLoaderErrors, ScaleOfTheWrongType) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"cube\"\nscale = \"big\"\n", 3,
                            "'scale' in [[object]] must be a number or an array of 3 numbers, not a string"));
}

TEST(SceneLoaderErrors, UnknownNormalsMode) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"cube\"\nnormals = \"smooth\"\n", 3,
                            "'normals' in [[object]] must be \"auto\", \"uniform\", \"area\" or \"angle\""));
}

TEST(SceneLoaderErrors, CreaseOutOfRange) {
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"cube\"\ncrease = 200\n", 3, "'crease' in [[object]] must be in [0, 180] (got 200)"));
}

TEST(SceneLoaderErrors, TransformOutOfTheSupportedRange) {
    // A scale that takes the cube's corners (+-1) to 3e38: finite floats, outside +-1e18.
    EXPECT_TRUE(scene_fails("\n[[object]]\nmesh = \"cube\"\nscale = 3e38\n", 2,
                            "the transform of this [[object]] (translate, rotate, scale) takes its vertex 0 out of range: "
                            "it is at (3e+38, -3e+38, 3e+38), outside the supported range (every coordinate "
                            "within +-1e18)"));
    // Beyond float range: infinite.
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"cube\"\nscale = 3e38\nrotate = [0, 45, 0]\n", 1, "is infinite"));
    EXPECT_TRUE(scene_fails("\n[[object]]\nmesh = \"cube\"\ntranslate = [1e30, 0, 0]\n", 4,
                            "'translate' in [[object]] components must be in [-1e+18, 1e+18] (got 1e+30)"));
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"sphere\"\nscale = 1e-30\n", 1,
                            "the transform of this [[object]] (translate, rotate, scale) leaves the normal of its vertex 0 "
                            "(0, -0, -0), not a direction (a scale too close to zero?)"));
    EXPECT_TRUE(scene_fails("[[object]]\nmesh = \"sphere\"\ntexcoords = \"planar\"\nuv_scale = 1e30\n", 4,
                            "'uv_scale' in [[object]] takes a texture coordinate of vertex 0 out of range: it is 5e+29, "
                            "outside the supported range (every coordinate within +-1e18)"));
    EXPECT_TRUE(scene_fails("[[material]]\nname = \"m\"\ndisplacement = 1e30\n[[object]]\nmesh = \"sphere\"\n"
                            "material = \"m\"\n",
                            3, "material 'm': the displacement moves vertex 0 out of range: it is at (0, -5.25731e+29, "
                               "-8.50651e+29), outside the supported range (every coordinate within +-1e18); lower "
                               "'displacement_scale' or the map's values"));
    EXPECT_TRUE(scene_fails("[camera]\nposition = [0, 0, -1e19]\n", 2,
                            "'position' in [camera] components must be in [-1e+18, 1e+18] (got -1e+19)"));
    EXPECT_TRUE(scene_fails("[camera]\nlook_at = [0, 2e18, 0]\n", 2, "'look_at' in [camera] components must be in"));
    EXPECT_TRUE(scene_fails("[[light]]\ntype = \"point\"\nposition = [0, 0, 1e20]\n", 3,
                            "'position' in [[light]] components must be in [-1e+18, 1e+18] (got 1e+20)"));
}

TEST(SceneLoaderErrors, ColoursAndHeightFogOutOfTheSupportedRange) {
    EXPECT_TRUE(scene_fails("[[material]]\nname = \"m\"\ndiffuse = [1, 2e6, 1]\n", 3,
                            "'diffuse' in [[material]] components must be in [0, 1e+06] (got 2e+06)"));
    EXPECT_TRUE(scene_fails("[environment]\ncolor = [1, 1, 1]\nintensity = 3e38\n", 3,
                            "'intensity' in [environment] must be in [0, 1e+06] (got 3e+38)"));
    // A unit sphere seen from 5 above it (the camera at (0, 5, 5)): heights within 6 of the eye,
    // so falloff may be 700 / 6 = 116.7.
    const std::string fog = "[camera]\nposition = [0, 5, 5]\n[fog]\nmode = \"height\"\ndensity = 1\nfalloff = 200\n"
                            "[[object]]\nmesh = \"sphere\"\n";
    EXPECT_TRUE(scene_fails(fog, 6, "'falloff' in [fog] is 200, and the scene spans 6 in height from the eye or the "
                                    "fog's height: e^(falloff x height) overflows; 'falloff' must be at most 116.666664 here"));
}

TEST(SceneLoaderErrors, TheCommandRefusesOutOfRangeTransformsInBothBackends) {
    const std::string path = write_scene("[[object]]\nmesh = \"sphere\"\n\ntranslate = [0, 0, 1e30]\n", "far.toml");
    EXPECT_EQ(test::refusal_by_both_backends(
                  path, path + ":4: 'translate' in [[object]] components must be in [-1e+18, 1e+18] (got 1e+30)"),
              "");
    const std::string scaled = write_scene("[[object]]\nmesh = \"plane\"\nscale = [1e20, 1, 1]\n", "scaled.toml");
    EXPECT_EQ(test::refusal_by_both_backends(
                  scaled, scaled + ":1: the transform of this [[object]] (translate, rotate, scale) takes its vertex 0 out "
                                   "of range: it is at (-1e+20, 0, -1), outside the supported range (every coordinate "
                                   "within +-1e18)"),
              "");
}

TEST(SceneLoaderErrors, TextureImagesWithNonFiniteTexels) {
    Image image(2, 2, Color(0.5f));
    image.at(1, 0) = {0.5f, std::nanf(""), 0.5f};
    write_image(dir() + "/nan-texels.exr", image, OutputEncoding::Linear);
    const std::string path =
        write_scene("[[material]]\nname = \"m\"\ndiffuse = { texture = \"image\", file = \"nan-texels.exr\" }\n"
                    "[[object]]\nmesh = \"cube\"\n",
                    "nan-texture.toml");
    EXPECT_TRUE(fails_at(path, 3, "cannot read texture image: " + dir() + "/nan-texels.exr: pixel (1, 0) channel G is NaN"));
    EXPECT_EQ(test::refusal_by_both_backends(path, path + ":3: cannot read texture image: " + dir() +
                                                       "/nan-texels.exr: pixel (1, 0) channel G is NaN (every value must "
                                                       "be finite)"),
              "");
    // An environment image with an infinite texel.
    image.at(1, 0) = {0.5f, 0.5f, std::numeric_limits<float>::infinity()};
    write_image(dir() + "/inf-sky.exr", image, OutputEncoding::Linear);
    EXPECT_TRUE(scene_fails("[environment]\nimage = \"inf-sky.exr\"\n", 2,
                            "cannot read environment image 'inf-sky.exr': pixel (1, 0) channel B is infinite"));
}

TEST(SceneLoaderErrors, OutputOverTheMemoryBudget) {
    // 4000 x 3000 pixels at 48 bytes each are 549 MiB, over a 256 MiB budget.
    setenv("SENCA_MEMORY_BUDGET_MIB", "256", 1);
    EXPECT_TRUE(scene_fails("[output]\nwidth = 4000\nheight = 3000\n", 3,
                            "an image of 4000 x 3000 pixels would take 550 MiB of memory, over the budget of 256 MiB "
                            "(SENCA_MEMORY_BUDGET_MIB); lower [output] width and height (or --size)"));
    const std::string small = write_scene("[[object]]\nmesh = \"cube\"\n", "small.toml");
    const test::CommandResult r =
        test::run_senca("render '" + small + "' -o '" + dir() + "/big.png' --size 4000x3000 --passes --quiet");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.output, "senca: " + small + ": an image of 4000 x 3000 pixels with its four passes would take 2.7 GiB of "
                        "memory, over the budget of 256 MiB (SENCA_MEMORY_BUDGET_MIB); lower [output] width and height "
                        "(or --size), or leave out --passes\n");
    EXPECT_FALSE(test::file_exists(dir() + "/big.png"));
    unsetenv("SENCA_MEMORY_BUDGET_MIB");
}

TEST(SceneLoaderErrors, BadObjReportsTheObjFileAndLine) {
    std::string obj = test::write_file(dir(), "bad-index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
    try {
        load_scene(write_scene("[[object]]\nmesh = \"bad-index.obj\"\n"));
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), obj);
        EXPECT_EQ(e.line(), 4);
        EXPECT_NE(e.message().find("face vertex index 7 is out of range"), std::string::npos) << e.what();
    }
}

TEST(SceneLoaderErrors, ObjWithNanVertexThroughAScene) {
    std::string obj = test::write_file(dir(), "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_TRUE(fails_at(obj, 2, "non-finite vertex coordinate 'nan'"));
}

// ---------------------------------------------------------------------------------------------
// [environment]

TEST(SceneLoaderEnvironment, AbsentLeavesTheBackgroundSky) {
    Scene s = load_scene(write_scene("[output]\nbackground = [0.2, 0.2, 0.2]\n"));
    EXPECT_FALSE(s.environment.has_value());
}

TEST(SceneLoaderEnvironment, ConstantColourWithIntensityAndRotation) {
    Scene s = load_scene(write_scene("[environment]\ncolor = [0.5, 1, 2]\nintensity = 3\nrotation = -45\n"));
    ASSERT_TRUE(s.environment.has_value());
    EXPECT_FALSE(s.environment->has_image());
    expect_near(s.environment->color, {0.5f, 1, 2});
    EXPECT_FLOAT_EQ(s.environment->intensity, 3);
    EXPECT_FLOAT_EQ(s.environment->rotation_degrees, -45);
    Scene d = load_scene(write_scene("[environment]\ncolor = [1, 1, 1]\n"));
    EXPECT_FLOAT_EQ(d.environment->intensity, 1);
    EXPECT_FLOAT_EQ(d.environment->rotation_degrees, 0);
}

TEST(SceneLoaderEnvironment, ImageRelativeToTheSceneFile) {
    const std::string sub = dir() + "/env-scene";
    std::filesystem::create_directories(sub + "/maps");
    Image map(4, 2, Color(0.25f, 0.5f, 2.0f));
    map.at(3, 1) = {8, 0, 0};
    write_image(sub + "/maps/sky.exr", map, OutputEncoding::Linear);
    const std::string path = test::write_file(sub, "scene.toml", "[environment]\nimage = \"maps/sky.exr\"\nintensity = 0.5\n");
    Scene s = load_scene(path);
    ASSERT_TRUE(s.environment && s.environment->has_image());
    EXPECT_EQ(s.environment->image.width, 4);
    EXPECT_EQ(s.environment->image.at(3, 1).x, 8.0f);  // EXR floats as stored
    EXPECT_EQ(s.environment->image.at(0, 0).z, 2.0f);
    EXPECT_FLOAT_EQ(s.environment->intensity, 0.5f);
    EXPECT_NE(s.environment->image_path.find("maps"), std::string::npos);
}

TEST(SceneLoaderEnvironment, TheShippedSkyLoads) {
    Scene s = load_scene(test::source_dir() + "/scenes/environment.toml");
    ASSERT_TRUE(s.environment && s.environment->has_image());
    EXPECT_EQ(s.environment->image.width, 512);
    EXPECT_EQ(s.environment->image.height, 256);
}

TEST(SceneLoaderErrors, EnvironmentValues) {
    EXPECT_TRUE(scene_fails("[environment]\ncolor = [1, 1, 1]\nintensity = -1\n", 3,
                            "'intensity' in [environment] must be in [0, 1e+06] (got -1)"));
    EXPECT_TRUE(scene_fails("[environment]\ncolor = [1, 1, 1]\nintensity = nan\n", 3,
                            "'intensity' in [environment] must be a finite number"));
    EXPECT_TRUE(scene_fails("[environment]\n\ncolor = [1, -0.5, 1]\n", 3,
                            "'color' in [environment] components must be in [0, 1e+06] (got -0.5)"));
    EXPECT_TRUE(scene_fails("[environment]\ncolor = [1, 1, inf]\n", 2, "'color' in [environment] must be a finite number"));
    EXPECT_TRUE(scene_fails("[environment]\ncolor = [1, 1, 1]\nrotation = \"east\"\n", 3,
                            "'rotation' in [environment] must be a number, not a string"));
    EXPECT_TRUE(scene_fails("[environment]\ncolor = [1, 1, 1]\nrotation = nan\n", 3, "must be a finite number"));
    EXPECT_TRUE(scene_fails("[environment]\ncolour = [1, 1, 1]\n", 2,
                            "unknown key 'colour' in [environment]; did you mean 'color'?"));
    EXPECT_TRUE(scene_fails("[output]\nwidth = 8\n\n[environment]\nintensity = 2\n", 4,
                            "[environment] needs 'color = [r, g, b]' (a constant sky) or 'image = \"FILE\"'"));
    EXPECT_TRUE(scene_fails("[environment]\nimage = \"sky.hdr\"\ncolor = [1, 1, 1]\n", 3,
                            "[environment] takes either 'color' or 'image', not both"));
    EXPECT_TRUE(scene_fails("[environment]\nimage = 3\n", 2, "'image' in [environment] must be a string, not an integer"));
    EXPECT_TRUE(scene_fails("environment = 1\n", 1, "'environment' must be a table ([environment])"));
}

TEST(SceneLoaderErrors, EnvironmentImageFiles) {
    EXPECT_TRUE(scene_fails("[environment]\n\nimage = \"sky.tga\"\n", 3,
                            "'image' in [environment] must be an .hdr, .exr, .png or .jpg file (got \"sky.tga\")"));
    EXPECT_TRUE(scene_fails("[environment]\nimage = \"no-such-sky.hdr\"\n", 2,
                            "cannot open environment image 'no-such-sky.hdr' (looked for "));
    test::write_file(dir(), "corrupt-sky.hdr", "#?RADIANCE\nnot really\n");
    EXPECT_TRUE(scene_fails("[environment]\nintensity = 1\nimage = \"corrupt-sky.hdr\"\n", 3,
                            "cannot read environment image 'corrupt-sky.hdr': cannot read image"));
    Image negative(2, 2, Color(1, 1, 1));
    negative.at(1, 1) = {1, -2, 1};
    write_image(dir() + "/negative-sky.exr", negative, OutputEncoding::Linear);
    EXPECT_TRUE(scene_fails("[environment]\nimage = \"negative-sky.exr\"\n", 2,
                            "environment image 'negative-sky.exr' has a negative or non-finite value at pixel (1, 1)"));
}
