// The OBJ/MTL loader: geometry, normals, materials, and an error (with its line) for each kind of bad file.
#include "scene/obj_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <utility>

#include "core/error.h"
#include "core/image_file.h"
#include "shading/surface.h"
#include "texture/node.h"
#include "test_support.h"

using namespace senca;

namespace {

std::string write_obj(const std::string& text, const std::string& name = "mesh.obj") {
    static const std::string dir = test::scratch_dir();
    return test::write_file(dir, name, text);
}

// The InputError load_obj throws, checked for the exact line and a part of its message.
testing::AssertionResult fails_with(const std::string& path, int line, const std::string& part) {
    try {
        load_obj(path);
    } catch (const InputError& e) {
        if (e.file() != path) return testing::AssertionFailure() << "file is " << e.file() << ", expected " << path;
        if (e.line() != line) return testing::AssertionFailure() << "line " << e.line() << ", expected " << line << ": " << e.what();
        if (e.message().find(part) == std::string::npos)
            return testing::AssertionFailure() << "message \"" << e.message() << "\" lacks \"" << part << "\"";
        return testing::AssertionSuccess();
    }
    return testing::AssertionFailure() << "no InputError";
}

float triangle_area(const Mesh& m, size_t t) {
    Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
    return 0.5f * length(cross(b - a, c - a));
}

Vec3 triangle_normal(const Mesh& m, size_t t) {
    Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
    return normalize(cross(b - a, c - a));
}

void expect_vec3_near(const Vec3& a, const Vec3& b, float tolerance = 1e-6f) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(a.z, b.z, tolerance);
}

}  // namespace

// ---- Geometry and normals ----

TEST(ObjLoader, TriangleWithNormalsUsesThemNormalised) {
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nf 1//1 2//1 3//1\n"));
    EXPECT_TRUE(m.normals_from_file);
    ASSERT_EQ(m.mesh.vertex_count(), 3u);
    ASSERT_EQ(m.mesh.triangle_count(), 1u);
    ASSERT_TRUE(m.mesh.has_normals());
    for (const Vec3& n : m.mesh.normals) expect_vec3_near(n, {0, 0, 1});  // vn 0 0 2 comes back unit length
    expect_vec3_near(m.mesh.positions[m.mesh.indices[1]], {1, 0, 0});
    expect_vec3_near(m.mesh.positions[m.mesh.indices[2]], {0, 1, 0});
}

TEST(ObjLoader, WithoutNormalsLeavesThemEmpty) {
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    EXPECT_FALSE(m.normals_from_file);
    EXPECT_TRUE(m.mesh.normals.empty());
    EXPECT_EQ(m.mesh.vertex_count(), 3u);
}

TEST(ObjLoader, NormalsOnOnlySomeCornersAreDropped) {
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 2 4 3\n"));
    EXPECT_FALSE(m.normals_from_file);
    EXPECT_TRUE(m.mesh.normals.empty());
    EXPECT_EQ(m.mesh.vertex_count(), 4u);  // without normals, one vertex per position
}

TEST(ObjLoader, ZeroLengthNormalMeansRecompute) {
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n"));
    EXPECT_FALSE(m.normals_from_file);
    EXPECT_TRUE(m.mesh.normals.empty());
}

TEST(ObjLoader, QuadIsTriangulatedKeepingAreaAndWinding) {
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n"));
    ASSERT_EQ(m.mesh.triangle_count(), 2u);
    EXPECT_EQ(m.mesh.vertex_count(), 4u);
    EXPECT_NEAR(triangle_area(m.mesh, 0) + triangle_area(m.mesh, 1), 2.0f, 1e-6f);
    for (size_t t = 0; t < 2; ++t) expect_vec3_near(triangle_normal(m.mesh, t), {0, 0, 1});  // counter-clockwise kept
}

TEST(ObjLoader, HexagonIsTriangulated) {
    std::string text;
    for (int i = 0; i < 6; ++i) {
        float a = 2 * kPi * float(i) / 6;
        text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
    }
    ObjModel m = load_obj(write_obj(text + "f 1 2 3 4 5 6\n"));
    ASSERT_EQ(m.mesh.triangle_count(), 4u);
    float area = 0;
    for (size_t t = 0; t < 4; ++t) {
        area += triangle_area(m.mesh, t);
        expect_vec3_near(triangle_normal(m.mesh, t), {0, 0, 1}, 1e-5f);
    }
    EXPECT_NEAR(area, 1.5f * std::sqrt(3.0f), 1e-4f);  // the regular hexagon of circumradius 1
}

TEST(ObjLoader, OneVertexPerPositionNormalPair) {
    // Two triangles share the edge 2-3; across it the normals differ (a crease), on it they are shared.
    ObjModel m = load_obj(write_obj(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\n"
        "vn 0 0 1\nvn 1 0 0\n"
        "f 1//1 2//1 3//1\n"
        "f 2//2 4//2 3//2\n"
        "f 3//1 2//1 1//1\n"));
    EXPECT_TRUE(m.normals_from_file);
    EXPECT_EQ(m.mesh.triangle_count(), 3u);
    // (1,1) (2,1) (3,1) (2,2) (4,2) (3,2): six distinct pairs; the third face reuses three.
    EXPECT_EQ(m.mesh.vertex_count(), 6u);
    EXPECT_EQ(m.mesh.indices[0], m.mesh.indices[8]);
    EXPECT_NE(m.mesh.indices[1], m.mesh.indices[3]);  // position 2 with normal 1 and with normal 2
    expect_vec3_near(m.mesh.positions[m.mesh.indices[1]], m.mesh.positions[m.mesh.indices[3]]);
}

TEST(ObjLoader, NegativeIndicesAreRelative) {
    ObjModel m = load_obj(write_obj("v 5 5 5\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"));
    ASSERT_EQ(m.mesh.triangle_count(), 1u);
    expect_vec3_near(m.mesh.positions[m.mesh.indices[0]], {0, 0, 0});
    expect_vec3_near(m.mesh.positions[m.mesh.indices[2]], {0, 1, 0});
}

TEST(ObjLoader, CrlfAndCommentsAreFine) {
    ObjModel m = load_obj(write_obj("# a comment\r\nv 0 0 0\r\nv 1 0 0 # trailing\r\nv 0 1 0\r\nf 1/1 2/2 3/3\r\nvt 0 0\r\nvt 1 0\r\nvt 0 1\r\n"));
    EXPECT_EQ(m.mesh.triangle_count(), 1u);
}

// ---- Materials ----

TEST(ObjLoader, MtlMaterialsCarryTheirValues) {
    write_obj("newmtl shiny\nKa 0.1 0.2 0.3\nKd 0.4 0.5 0.6\nKs 0.7 0.8 0.9\nNs 50\nKe 0.01 0.02 0.03\nd 0.5\n", "values.mtl");
    ObjModel m = load_obj(write_obj("mtllib values.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl shiny\nf 1 2 3\n", "values.obj"));
    ASSERT_EQ(m.materials.size(), 1u);
    const Material& s = m.materials[0];
    EXPECT_EQ(s.name, "shiny");
    expect_vec3_near(s.ambient, {0.1f, 0.2f, 0.3f});
    expect_vec3_near(s.diffuse, {0.4f, 0.5f, 0.6f});
    expect_vec3_near(s.specular, {0.7f, 0.8f, 0.9f});
    EXPECT_FLOAT_EQ(s.shininess, 50.0f);
    expect_vec3_near(s.emission, {0.01f, 0.02f, 0.03f});
    EXPECT_FLOAT_EQ(s.opacity, 0.5f);
    EXPECT_EQ(m.mesh.material_ids, std::vector<uint32_t>{0});
    EXPECT_TRUE(m.warnings.empty());
}

TEST(ObjLoader, MaterialPerFaceGroup) {
    write_obj("newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n", "groups.mtl");
    ObjModel m = load_obj(write_obj(
        "mtllib groups.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
        "g first\nusemtl blue\nf 1 2 3\n"
        "g second\nusemtl red\nf 2 4 3\nf 1 2 4\n"
        "usemtl blue\nf 1 3 4\n",
        "groups.obj"));
    ASSERT_EQ(m.mesh.triangle_count(), 4u);
    std::vector<std::string> names;
    for (uint32_t id : m.mesh.material_ids) {
        ASSERT_LT(id, m.materials.size());
        names.push_back(m.materials[id].name);
    }
    EXPECT_EQ(names, (std::vector<std::string>{"blue", "red", "red", "blue"}));
    for (uint32_t id : m.mesh.material_ids)
        if (m.materials[id].name == "red") expect_vec3_near(m.materials[id].diffuse, {1, 0, 0});
}

TEST(ObjLoader, FacesWithoutMaterialGetTheDefaultGrey) {
    write_obj("newmtl red\nKd 1 0 0\n", "partial.mtl");
    ObjModel m = load_obj(write_obj("mtllib partial.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl red\nf 3 2 1\n", "partial.obj"));
    ASSERT_EQ(m.materials.size(), 2u);
    ASSERT_EQ(m.mesh.material_ids.size(), 2u);
    const Material& grey = m.materials[m.mesh.material_ids[0]];
    EXPECT_EQ(grey.name, "default");
    expect_vec3_near(grey.ambient, {0.2f, 0.2f, 0.2f});
    expect_vec3_near(grey.diffuse, {0.6f, 0.6f, 0.6f});
    expect_vec3_near(grey.specular, {0.4f, 0.4f, 0.4f});
    EXPECT_FLOAT_EQ(grey.shininess, 32.0f);
    EXPECT_EQ(m.materials[m.mesh.material_ids[1]].name, "red");
}

TEST(ObjLoader, NoMtlAtAllGivesOneDefaultMaterial) {
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.materials[0].name, "default");
    EXPECT_EQ(m.mesh.material_ids, std::vector<uint32_t>{0});
}

TEST(ObjLoader, MissingMtlIsOnlyAWarningAndPrintsNothing) {
    std::string path = write_obj("mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl gold\nf 1 2 3\n", "nomtl.obj");
    testing::internal::CaptureStdout();
    testing::internal::CaptureStderr();
    ObjModel m = load_obj(path);
    std::string out = testing::internal::GetCapturedStdout();
    std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(out, "");
    EXPECT_EQ(err, "");
    EXPECT_FALSE(m.warnings.empty());
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.materials[0].name, "default");
    EXPECT_EQ(m.mesh.material_ids, std::vector<uint32_t>{0});
}

TEST(ObjLoader, MtlIsFoundNextToTheObjNotInTheWorkingDirectory) {
    std::string dir = test::scratch_dir();
    test::write_file(dir, "sub/near.mtl", "newmtl near\nKd 0 1 0\n");
    std::string path = test::write_file(dir, "sub/near.obj", "mtllib near.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl near\nf 1 2 3\n");
    ObjModel m = load_obj(path);
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.materials[0].name, "near");
}

TEST(ObjLoader, DefaultMaterialIsGreyPlastic) {
    Material m = default_material();
    EXPECT_EQ(m.name, "default");
    expect_vec3_near(m.ambient, Vec3(0.2f));
    expect_vec3_near(m.diffuse, Vec3(0.6f));
    expect_vec3_near(m.specular, Vec3(0.4f));
    EXPECT_FLOAT_EQ(m.shininess, 32.0f);
}

TEST(ObjLoader, LoadsTheBunny) {
    if (!test::file_exists(test::bunny_obj())) GTEST_SKIP() << "bunny not converted";
    ObjModel m = load_obj(test::bunny_obj());
    // Every triangle of the file, and every vertex (the bunny uses them all).
    std::ifstream in(test::bunny_obj());
    size_t faces = 0, vertices = 0;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("f ", 0) == 0) ++faces;
        if (line.rfind("v ", 0) == 0) ++vertices;
    }
    EXPECT_GT(faces, 1000u);
    EXPECT_EQ(m.mesh.triangle_count(), faces);
    EXPECT_EQ(m.mesh.vertex_count(), vertices);
    EXPECT_FALSE(m.normals_from_file);
    for (const Vec3& p : m.mesh.positions) ASSERT_TRUE(is_finite(p));
}

// ---- Errors ----

TEST(ObjLoaderErrors, MissingFile) {
    std::string path = test::scratch_dir() + "/absent.obj";
    EXPECT_TRUE(fails_with(path, 0, "cannot open file"));
}

TEST(ObjLoaderErrors, MessageIsFileColonLineColonWhat) {
    std::string path = write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "format.obj");
    try {
        load_obj(path);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), path + ":4: face vertex index 9 is out of range (the file has 3 vertices)");
    }
}

TEST(ObjLoaderErrors, FaceIndexOutOfRange) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\nf 1 2 4\n"), 6, "face vertex index 4 is out of range"));
}

TEST(ObjLoaderErrors, NegativeIndexBeforeTheFirstVertex) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n"), 3, "face vertex index -3 is out of range"));
}

TEST(ObjLoaderErrors, ZeroIndex) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), 4, "index 0 is invalid (OBJ indices start at 1)"));
}

TEST(ObjLoaderErrors, NormalIndexOutOfRange) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n"), 5,
                           "face normal index 2 is out of range (the file has 1 normal)"));
}

TEST(ObjLoaderErrors, IndexNotAnInteger) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"), 4, "face vertex index 'x' is not an integer"));
}

TEST(ObjLoaderErrors, FaceWithTwoVertices) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nf 1 2\n"), 3, "face has fewer than 3 vertices"));
}

TEST(ObjLoaderErrors, NanVertex) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n"), 3, "non-finite vertex coordinate 'nan'"));
}

TEST(ObjLoaderErrors, InfiniteVertex) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n"), 2, "non-finite vertex coordinate 'inf'"));
}

TEST(ObjLoaderErrors, VertexBeyondFloatRange) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1e39 0\nf 1 2 3\n"), 3, "non-finite vertex coordinate '1e39'"));
}

// The supported range is every coordinate within +-1e18 (scene/scene_check.h): Embree's ray
// origins end at 1.8e18, and squared distances of points within 1e18 stay in float range.
TEST(ObjLoaderErrors, VertexOutsideTheSupportedRange) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 -1e30\nf 1 2 3\n"), 3,
                           "vertex coordinate '-1e30' is outside the supported range (every coordinate within +-1e18)"));
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 3.4e38 0 0\nv 0 1 0\nf 1 2 3\n"), 2,
                           "vertex coordinate '3.4e38' is outside the supported range"));
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 2e18 0\nf 1/1 2/2 3/1\n"), 5,
                           "texture coordinate '2e18' is outside the supported range"));
    // The bound itself is inside.
    EXPECT_EQ(load_obj(write_obj("v 0 0 0\nv 1e18 0 0\nv 0 -1e18 0\nf 1 2 3\n")).mesh.positions[1].x, 1e18f);
}

TEST(ObjLoader, LongNormalsAreNormalisedWithoutOverflow) {
    // |(1e30, 0, 0)|^2 overflows a float: the normal is scaled down before it is normalised.
    const ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1e30\nf 1//1 2//1 3//1\n"));
    ASSERT_TRUE(m.normals_from_file);
    for (const Vec3& n : m.mesh.normals) expect_vec3_near(n, {0, 0, 1});
}

TEST(ObjLoaderErrors, TrianglesOverTheMemoryBudget) {
    // 3000 quads are 6000 triangles, 6000 x 192 bytes = 1.1 MiB, over a 1 MiB budget: refused
    // before tinyobjloader reads the faces.
    std::string text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    for (int i = 0; i < 3000; ++i) text += "f 1 2 3 4\n";
    const std::string path = write_obj(text, "many.obj");
    setenv("SENCA_MEMORY_BUDGET_MIB", "1", 1);
    EXPECT_TRUE(fails_with(path, 0,
                           "the mesh of 6000 triangles would take 1.1 MiB of memory, over the budget of 1.0 MiB "
                           "(SENCA_MEMORY_BUDGET_MIB); use a coarser mesh"));
    unsetenv("SENCA_MEMORY_BUDGET_MIB");
    EXPECT_EQ(load_obj(path).mesh.triangle_count(), 6000u);
}

TEST(ObjLoaderErrors, TheCommandRefusesOutOfRangeVerticesInBothBackends) {
    // This file made Embree abort on an assertion (ray.valid()) before the range was checked.
    const std::string huge = write_obj("v 0 0 0\nv 1 0 0\nv 0 1 -1e30\nf 1 2 3\n", "huge.obj");
    EXPECT_EQ(test::refusal_by_both_backends(
                  huge, huge + ":3: vertex coordinate '-1e30' is outside the supported range (every coordinate within +-1e18)"),
              "");
    const std::string nan = write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt nan 1\nf 1/1 2/2 3/1\n", "nan-uv.obj");
    EXPECT_EQ(test::refusal_by_both_backends(nan, nan + ":5: non-finite texture coordinate 'nan'"), "");
}

TEST(ObjLoaderErrors, NanNormal) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn NaN 0 1\nf 1//1 2//1 3//1\n"), 5,
                           "non-finite normal coordinate 'NaN'"));
}

TEST(ObjLoaderErrors, VertexCoordinateNotANumber) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n"), 2, "vertex coordinate 'zero' is not a number"));
}

TEST(ObjLoaderErrors, VertexWithTwoCoordinates) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"), 2, "vertex needs 3 coordinates"));
}

TEST(ObjLoaderErrors, NoFaces) {
    EXPECT_TRUE(fails_with(write_obj("# only points\nv 0 0 0\nv 1 0 0\n"), 0, "the OBJ file has no faces"));
}

TEST(ObjLoaderErrors, EmptyFile) { EXPECT_TRUE(fails_with(write_obj(""), 0, "no faces")); }

TEST(ObjLoaderErrors, TinyobjloaderErrorsKeepTheirLine) {
    // Line elements are left to tinyobjloader, whose message names the line.
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 0 1\n"), 5, "Failed parse `l' line"));
}

TEST(ObjLoaderErrors, NegativeShininessInMtl) {
    write_obj("newmtl bad\nNs -5\n", "badns.mtl");
    EXPECT_TRUE(fails_with(write_obj("mtllib badns.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl bad\nf 1 2 3\n", "badns.obj"), 0,
                           "material 'bad': Ns must be finite and >= 0"));
}

// ---- Texture coordinates ----

TEST(ObjLoaderTexcoords, SharedTriplesShareAVertex) {
    // A quad as two triangles; corners 1 and 3 are used twice with the same vt: 4 vertices.
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                    "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"));
    ASSERT_EQ(m.mesh.vertex_count(), 4u);
    ASSERT_TRUE(m.mesh.has_texcoords());
    EXPECT_TRUE(m.mesh.textured_triangles.empty());
    // vt as the file has it (v up): the vertex at position (x, y) has texcoord (x, y) here.
    for (size_t v = 0; v < 4; ++v) {
        EXPECT_EQ(m.mesh.texcoords[v].x, m.mesh.positions[v].x);
        EXPECT_EQ(m.mesh.texcoords[v].y, m.mesh.positions[v].y);
    }
}

TEST(ObjLoaderTexcoords, OnePositionWithTwoTexcoordsIsTwoVertices) {
    // Position 1 appears with vt 1 and vt 5 (a texture seam), position 3 with vt 3 twice: 5 vertices.
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.25 0.75\n"
                                    "f 1/1 2/2 3/3\nf 1/5 3/3 4/4\n"));
    ASSERT_EQ(m.mesh.vertex_count(), 5u);
    const Mesh& mesh = m.mesh;
    EXPECT_NE(mesh.indices[0], mesh.indices[3]);
    EXPECT_EQ(mesh.indices[2], mesh.indices[4]);
    EXPECT_EQ(mesh.positions[mesh.indices[3]], Vec3(0, 0, 0));
    EXPECT_FLOAT_EQ(mesh.texcoords[mesh.indices[3]].x, 0.25f);
    EXPECT_FLOAT_EQ(mesh.texcoords[mesh.indices[3]].y, 0.75f);
    EXPECT_FLOAT_EQ(mesh.texcoords[mesh.indices[0]].x, 0.0f);
}

TEST(ObjLoaderTexcoords, VertexPerPositionTexcoordNormalTriple) {
    // The same (v, vt) with two normals, and the same (v, vn) with two vt. The corners are
    // (1,1,1) (2,2,1) (3,3,1) | (1,1,2) (3,3,2) (4,4,2) | (1,2,1) (2,2,1) (3,3,1): 7 distinct triples.
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvn 0 0 1\nvn 1 0 0\n"
                                    "f 1/1/1 2/2/1 3/3/1\nf 1/1/2 3/3/2 4/4/2\nf 1/2/1 2/2/1 3/3/1\n"));
    EXPECT_TRUE(m.normals_from_file);
    EXPECT_EQ(m.mesh.vertex_count(), 7u);
    EXPECT_EQ(m.mesh.indices[7], m.mesh.indices[1]);  // (2,2,1) reused
    EXPECT_FLOAT_EQ(m.mesh.texcoords[m.mesh.indices[6]].x, 1.0f);  // (1,2,1): vt 2 = (1, 0)
}

TEST(ObjLoaderTexcoords, FacesWithAndWithoutVtInOneFile) {
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0.5 0.5\nvt 1 0\nvt 1 1\n"
                                    "f 1/1 2/2 3/3\nf 1 3 4\n"));
    const Mesh& mesh = m.mesh;
    ASSERT_TRUE(mesh.has_texcoords());
    ASSERT_EQ(mesh.textured_triangles, (std::vector<uint8_t>{1, 0}));
    EXPECT_TRUE(mesh.triangle_has_texcoords(0));
    EXPECT_FALSE(mesh.triangle_has_texcoords(1));
    // Positions 1 and 3 appear with and without vt: 3 + 3 vertices, the vt-less ones at (0, 0).
    EXPECT_EQ(mesh.vertex_count(), 6u);
    EXPECT_FLOAT_EQ(mesh.texcoords[mesh.indices[0]].x, 0.5f);
    for (int k = 3; k < 6; ++k) EXPECT_EQ(mesh.texcoords[mesh.indices[k]].x, 0.0f);
}

TEST(ObjLoaderTexcoords, NoVtMeansNoTexcoords) {
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3\n"));
    EXPECT_FALSE(m.mesh.has_texcoords());
    EXPECT_TRUE(m.mesh.texcoords.empty());
}

TEST(ObjLoaderTexcoords, VtWithOnlyUHasVZero) {
    ObjModel m = load_obj(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5\nvt 1 1 0\nf 1/1 2/2 3/1\n"));
    EXPECT_FLOAT_EQ(m.mesh.texcoords[m.mesh.indices[0]].x, 0.5f);
    EXPECT_FLOAT_EQ(m.mesh.texcoords[m.mesh.indices[0]].y, 0.0f);
}

TEST(ObjLoaderErrors, BadTexcoords) {
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt\nf 1 2 3\n"), 4, "texture coordinate needs at least 1 value"));
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 nan\nf 1 2 3\n"), 4, "non-finite texture coordinate 'nan'"));
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 x\nf 1 2 3\n"), 4, "texture coordinate 'x' is not a number"));
    EXPECT_TRUE(fails_with(write_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/2 2/1 3/1\n"), 5, "texture coordinate index 2 is out of range"));
}

// ---- MTL texture maps ----

namespace {

// A real 2x2 PNG (the loader now reads every map it binds): texels 0.25, 0.5 / 0.75, 1 grey.
std::string write_png(const std::string& dir, const std::string& name) {
    const std::string path = test::write_file(dir, name, "");
    Image image(2, 2);
    image.at(0, 0) = Color(0.25f);
    image.at(1, 0) = Color(0.5f);
    image.at(0, 1) = Color(0.75f);
    image.at(1, 1) = Color(1.0f);
    write_image(path, image, OutputEncoding::Linear);
    return path;
}

// An OBJ using material `name` from sub/NAME.mtl (so paths resolve against the MTL's folder, not the OBJ's).
ObjModel load_with_mtl(const std::string& dir, const std::string& name, const std::string& mtl) {
    test::write_file(dir, "sub/" + name + ".mtl", mtl);
    return load_obj(test::write_file(dir, name + ".obj",
                                     "mtllib sub/" + name + ".mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                     "usemtl m\nf 1/1 2/2 3/3\n"));
}

}  // namespace

TEST(ObjLoaderMaps, DiffuseMapWithScaleOffsetAndClamp) {
    std::string dir = test::scratch_dir();
    write_png(dir, "sub/tex/wood.png");
    ObjModel m = load_with_mtl(dir, "wood", "newmtl m\nKd 1 1 1\n\nmap_Kd -s 2 3 1 -o 0.25 0.5 0 -clamp on tex/wood.png\n");
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_TRUE(m.warnings.empty());
    const auto& map = m.materials[0].maps.diffuse;
    ASSERT_TRUE(map.has_value());
    EXPECT_EQ(map->path, dir + "/sub/tex/wood.png");
    EXPECT_EQ(map->scale.x, 2.0f);
    EXPECT_EQ(map->scale.y, 3.0f);
    EXPECT_EQ(map->offset.x, 0.25f);
    EXPECT_EQ(map->offset.y, 0.5f);
    EXPECT_TRUE(map->clamp);
    EXPECT_EQ(map->source, dir + "/sub/wood.mtl");
    EXPECT_EQ(map->line, 4);
    EXPECT_FALSE(m.materials[0].maps.specular.has_value());
}

TEST(ObjLoaderMaps, DefaultsAreRepeatUnitScaleNoOffset) {
    std::string dir = test::scratch_dir();
    write_png(dir, "sub/a.png");
    ObjModel m = load_with_mtl(dir, "plain", "newmtl m\nmap_Kd a.png\n");
    const auto& map = m.materials[0].maps.diffuse;
    ASSERT_TRUE(map.has_value());
    EXPECT_EQ(map->scale.x, 1.0f);
    EXPECT_EQ(map->scale.y, 1.0f);
    EXPECT_EQ(map->offset.x, 0.0f);
    EXPECT_FALSE(map->clamp);
    EXPECT_EQ(map->channel, 'm');
    EXPECT_FALSE(map->sphere);
}

TEST(ObjLoaderMaps, DiffuseMapMultipliesKd) {
    // map_Kd of the 2x2 PNG under Kd 0.5: at the centre of the top-left texel (uv (0.25, 0.75),
    // v up) the diffuse colour is the texel, sRGB-decoded as a colour map, times 0.5.
    std::string dir = test::scratch_dir();
    write_png(dir, "sub/t.png");
    ObjModel m = load_with_mtl(dir, "kd", "newmtl m\nKd 0.5 0.5 0.5\nmap_Kd t.png\n");
    ASSERT_TRUE(m.warnings.empty()) << m.warnings[0];
    ShadingPoint point;
    point.lookup.uv = {0.25f, 0.75f};
    const float texel = srgb_to_linear(std::round(0.25f * 255) / 255);
    EXPECT_NEAR(material_at(m.materials[0], point).diffuse.x, 0.5f * texel, 1e-6f);
    point.lookup.uv = {0.75f, 0.25f};  // bottom-right: 1
    EXPECT_NEAR(material_at(m.materials[0], point).diffuse.y, 0.5f, 1e-6f);
}

TEST(ObjLoaderMaps, UnreadableMapIsLeftOutWithAWarning) {
    std::string dir = test::scratch_dir();
    test::write_file(dir, "sub/broken.png", "not a png");
    ObjModel m = load_with_mtl(dir, "broken", "newmtl m\nmap_Kd broken.png\n");
    ASSERT_EQ(m.warnings.size(), 1u);
    EXPECT_NE(m.warnings[0].find("cannot read texture map"), std::string::npos) << m.warnings[0];
    EXPECT_NE(m.warnings[0].find(":2:"), std::string::npos) << m.warnings[0];  // the MTL line
    EXPECT_FALSE(m.materials[0].textures.diffuse);
}

TEST(ObjLoaderMaps, BumpMultiplierAndEverySlot) {
    std::string dir = test::scratch_dir();
    for (const char* f : {"ka.png", "kd.png", "ks.png", "ns.png", "ke.png", "d.png", "bump.png", "disp.png", "norm.png", "refl.png"})
        write_png(dir, std::string("sub/") + f);
    ObjModel m = load_with_mtl(dir, "all",
                               "newmtl m\nmap_Ka ka.png\nmap_Kd kd.png\nmap_Ks ks.png\nmap_Ns ns.png\nmap_Ke ke.png\n"
                               "map_d -imfchan r d.png\nbump -bm 0.5 bump.png\ndisp disp.png\nnorm norm.png\n"
                               "refl -type sphere refl.png\n");
    // Every map is bound: to a texture, refl to the material's own environment (a sphere map);
    // map_d is the opacity of a cut-out at 0.5.
    for (const std::string& w : m.warnings) EXPECT_EQ(w.find("map_d"), std::string::npos) << w;
    EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
    EXPECT_TRUE(m.materials[0].reflection_environment);
    const MaterialTextures& t = m.materials[0].textures;
    EXPECT_TRUE(t.ambient && t.diffuse && t.specular && t.shininess && t.emission && t.bump && t.normal && t.displacement &&
                t.opacity);
    EXPECT_FLOAT_EQ(m.materials[0].alpha_cutoff, 0.5f);
    EXPECT_FLOAT_EQ(t.bump_scale, 0.5f);
    const MaterialMaps& maps = m.materials[0].maps;
    auto file_of = [&](const std::optional<TextureReference>& r) { return r ? r->path.substr(r->path.rfind('/') + 1) : "-"; };
    EXPECT_EQ(file_of(maps.ambient), "ka.png");
    EXPECT_EQ(file_of(maps.diffuse), "kd.png");
    EXPECT_EQ(file_of(maps.specular), "ks.png");
    EXPECT_EQ(file_of(maps.shininess), "ns.png");
    EXPECT_EQ(file_of(maps.emission), "ke.png");
    EXPECT_EQ(file_of(maps.opacity), "d.png");
    EXPECT_EQ(file_of(maps.bump), "bump.png");
    EXPECT_EQ(file_of(maps.displacement), "disp.png");
    EXPECT_EQ(file_of(maps.normal), "norm.png");
    EXPECT_EQ(file_of(maps.reflection), "refl.png");
    ASSERT_TRUE(maps.bump && maps.opacity && maps.reflection);
    EXPECT_EQ(maps.bump->bump_multiplier, 0.5f);
    EXPECT_EQ(maps.bump->channel, 'l');  // the MTL default for bump maps: luminance
    EXPECT_EQ(maps.bump->line, 8);
    EXPECT_EQ(maps.opacity->channel, 'r');
    EXPECT_TRUE(maps.reflection->sphere);
    EXPECT_EQ(maps.reflection->line, 11);
}

TEST(ObjLoaderMaps, MapBumpSpellingAndAbsolutePath) {
    std::string dir = test::scratch_dir();
    std::string absolute = write_png(dir, "elsewhere/h.png");
    ObjModel m = load_with_mtl(dir, "abs", "newmtl m\nmap_bump -bm 2 " + absolute + "\n");
    ASSERT_TRUE(m.materials[0].maps.bump.has_value());
    EXPECT_EQ(m.materials[0].maps.bump->path, absolute);
    EXPECT_EQ(m.materials[0].maps.bump->bump_multiplier, 2.0f);
}

TEST(ObjLoaderMaps, MissingMapFileIsAWarningNamingTheFile) {
    std::string dir = test::scratch_dir();
    ObjModel m = load_with_mtl(dir, "missing", "newmtl m\nKd 0.5 0.5 0.5\nmap_Kd textures/nowhere.png\n");
    ASSERT_EQ(m.warnings.size(), 1u);
    EXPECT_NE(m.warnings[0].find("nowhere.png"), std::string::npos) << m.warnings[0];
    EXPECT_NE(m.warnings[0].find(dir + "/sub/missing.mtl:3"), std::string::npos) << m.warnings[0];
    EXPECT_NE(m.warnings[0].find("map_Kd"), std::string::npos) << m.warnings[0];
    // The material stays, without the map.
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_FALSE(m.materials[0].maps.diffuse.has_value());
    EXPECT_FLOAT_EQ(m.materials[0].diffuse.x, 0.5f);
}

TEST(ObjLoaderMaps, MapsBelongToTheirOwnMaterial) {
    std::string dir = test::scratch_dir();
    write_png(dir, "sub/second.png");
    ObjModel m = load_with_mtl(dir, "two", "newmtl first\nKd 1 0 0\nnewmtl m\nmap_Ks second.png\n");
    ASSERT_EQ(m.materials.size(), 2u);
    EXPECT_TRUE(m.materials[0].maps.empty());
    ASSERT_TRUE(m.materials[1].maps.specular.has_value());
    EXPECT_EQ(m.materials[1].maps.specular->line, 4);
}

TEST(ObjLoaderErrors, BadImfchanNamesTheMtlLine) {
    std::string dir = test::scratch_dir();
    write_png(dir, "sub/x.png");
    test::write_file(dir, "sub/chan.mtl", "newmtl m\n\nmap_d -imfchan q x.png\n");
    std::string obj = test::write_file(dir, "chan.obj", "mtllib sub/chan.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
    try {
        load_obj(obj);
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), dir + "/sub/chan.mtl");
        EXPECT_EQ(e.line(), 3);
        EXPECT_NE(e.message().find("-imfchan"), std::string::npos) << e.message();
    }
}

TEST(ObjLoaderMaps, OptionThatSwallowsTheFileNameIsAWarning) {
    // "-s 2 2 wood.png": tinyobjloader reads three numbers for -s, the file name among them.
    std::string dir = test::scratch_dir();
    write_png(dir, "sub/wood.png");
    ObjModel m = load_with_mtl(dir, "short", "newmtl m\nmap_Kd -s 2 2 wood.png\n");
    ASSERT_EQ(m.warnings.size(), 1u);
    EXPECT_NE(m.warnings[0].find("short.mtl:2: map_Kd of material 'm' names no texture file"), std::string::npos)
        << m.warnings[0];
    EXPECT_FALSE(m.materials[0].maps.diffuse.has_value());
}
