// The OBJ/MTL loader: geometry, normals, materials, and an error (with its line) for each kind of bad file.
#include "scene/obj_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <utility>

#include "core/error.h"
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
