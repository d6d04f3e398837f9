// Texture coordinate projections (planar, spherical, cylindrical), their seams and poles, and the
// [[object]] keys texcoords, uv_axis and uv_scale.
#include "scene/texcoords.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "scene/primitives.h"
#include "scene/scene_loader.h"
#include "test_support.h"

using namespace senca;

namespace {

// The texcoord of the vertex at position p (the first one there); fails the test if none is.
Vec2 texcoord_at(const Mesh& m, const Vec3& p) {
    for (size_t v = 0; v < m.vertex_count(); ++v)
        if (length(m.positions[v] - p) < 1e-6f) return m.texcoords[v];
    ADD_FAILURE() << "no vertex at " << p.x << ", " << p.y << ", " << p.z;
    return {-1, -1};
}

float widest_u(const Mesh& m) {
    float widest = 0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        float a = m.texcoords[m.indices[3 * t]].x, b = m.texcoords[m.indices[3 * t + 1]].x, c = m.texcoords[m.indices[3 * t + 2]].x;
        widest = std::max(widest, std::max({a, b, c}) - std::min({a, b, c}));
    }
    return widest;
}

// An open tube around the y axis: `around` vertices per ring, two rings (y = 0 and y = height),
// every vertex shared by its neighbours, so a projection must split the seam itself.
Mesh tube(int around, float radius, float height) {
    Mesh m;
    for (int ring = 0; ring < 2; ++ring)
        for (int i = 0; i < around; ++i) {
            float a = 2 * kPi * float(i) / float(around);
            // Angle from +x toward -z: the direction projection longitude grows in.
            m.positions.push_back({radius * std::cos(a), ring * height, -radius * std::sin(a)});
        }
    for (int i = 0; i < around; ++i) {
        uint32_t a = i, b = (i + 1) % around, c = around + (i + 1) % around, d = around + i;
        m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
        m.material_ids.insert(m.material_ids.end(), {0, 0});
    }
    return m;
}

std::string write_scene(const std::string& text, const std::string& name = "scene.toml") {
    static const std::string dir = test::scratch_dir();
    return test::write_file(dir, name, text);
}

// The InputError load_scene throws: its line and a part of its message.
testing::AssertionResult scene_fails_with(const std::string& text, int line, const std::string& part) {
    std::string path = write_scene(text, "bad.toml");
    try {
        load_scene(path);
    } catch (const InputError& e) {
        if (e.line() != line) return testing::AssertionFailure() << "line " << e.line() << ", expected " << line << ": " << e.what();
        if (e.message().find(part) == std::string::npos)
            return testing::AssertionFailure() << "message \"" << e.message() << "\" lacks \"" << part << "\"";
        return testing::AssertionSuccess();
    }
    return testing::AssertionFailure() << "no InputError";
}

}  // namespace

TEST(Projection, FramesAreRightHanded) {
    for (int axis = 0; axis < 3; ++axis) {
        ProjectionFrame f = projection_frame(axis);
        EXPECT_EQ(cross(f.right, f.up), f.axis) << "axis " << axis;
        EXPECT_EQ(dot(f.zero, f.axis), 0.0f) << "axis " << axis;
    }
    EXPECT_THROW(projection_frame(3), std::invalid_argument);
}

TEST(Projection, PlanarAlongYByHand) {
    // A plane 4 wide (x in [0, 4]) and 2 deep (z in [0, 2]) at y = 1: centre (2, 1, 1), and the
    // longer side, 4, spans [0, 1]. Along y, u = 0.5 + (x - 2) / 4 and v = 0.5 - (z - 1) / 4.
    Mesh m = make_plane(2);
    transform_mesh(m, Mat4::translate({2, 1, 1}) * Mat4::scale({2, 1, 1}));
    project_texcoords(m, TexcoordProjection::Planar, 1);
    Vec2 t = texcoord_at(m, {4, 1, 2});
    EXPECT_FLOAT_EQ(t.x, 1.0f);
    EXPECT_FLOAT_EQ(t.y, 0.25f);
    t = texcoord_at(m, {2, 1, 0});
    EXPECT_FLOAT_EQ(t.x, 0.5f);
    EXPECT_FLOAT_EQ(t.y, 0.75f);
    EXPECT_TRUE(m.textured_triangles.empty());
}

TEST(Projection, PlanarAlongXAndZByHand) {
    Mesh m = make_cube();  // bounds [-1, 1]^3, centre 0, extent 2
    project_texcoords(m, TexcoordProjection::Planar, 2);  // u = 0.5 + x / 2, v = 0.5 + y / 2
    Vec2 t = texcoord_at(m, {1, -1, 1});
    EXPECT_FLOAT_EQ(t.x, 1.0f);
    EXPECT_FLOAT_EQ(t.y, 0.0f);
    project_texcoords(m, TexcoordProjection::Planar, 0);  // u = 0.5 - z / 2, v = 0.5 + y / 2
    t = texcoord_at(m, {1, 1, 1});
    EXPECT_FLOAT_EQ(t.x, 0.0f);
    EXPECT_FLOAT_EQ(t.y, 1.0f);
}

TEST(Projection, SphericalAboutTheBoundsCentreByHand) {
    // A sphere of radius 2 at (5, 0, 0): directions from the centre, not from the origin.
    Mesh m = make_uv_sphere(8, 4);
    m.texcoords.clear();
    transform_mesh(m, Mat4::translate({5, 0, 0}) * Mat4::scale(Vec3(2)));
    project_texcoords(m, TexcoordProjection::Spherical, 1);
    // u = atan2(-z, x) / 2 pi: -z is a quarter turn, -x a half, +z three quarters; v = 0.5 on the equator.
    Vec2 t = texcoord_at(m, {5, 0, -2});
    EXPECT_NEAR(t.x, 0.25f, 1e-6f);
    EXPECT_NEAR(t.y, 0.5f, 1e-6f);
    EXPECT_NEAR(texcoord_at(m, {3, 0, 0}).x, 0.5f, 1e-6f);
    EXPECT_NEAR(texcoord_at(m, {5, 0, 2}).x, 0.75f, 1e-6f);
    // theta = 45 degrees from +y toward +x: v = 1 - 1/4.
    Vec2 upper = texcoord_at(m, {5 + 2 * std::sqrt(0.5f), 2 * std::sqrt(0.5f), 0});
    EXPECT_NEAR(upper.y, 0.75f, 1e-6f);
    EXPECT_LE(widest_u(m), 0.5f);
}

TEST(Projection, SphericalAboutZ) {
    // Axis z: longitude from +x toward +y (a right-handed turn about z), v = 1 at +z.
    EXPECT_NEAR(spherical_texcoord({0, 3, 0}, 2).x, 0.25f, 1e-6f);
    EXPECT_NEAR(spherical_texcoord({0, 3, 0}, 2).y, 0.5f, 1e-6f);
    EXPECT_NEAR(spherical_texcoord({0, 0, 3}, 2).y, 1.0f, 1e-6f);
    EXPECT_NEAR(spherical_texcoord({0, 0, -1}, 2).y, 0.0f, 1e-6f);
    // Axis x: longitude from +y toward +z.
    EXPECT_NEAR(spherical_texcoord({0, 0, 1}, 0).x, 0.25f, 1e-6f);
    EXPECT_NEAR(spherical_texcoord({1, 0, 0}, 0).y, 1.0f, 1e-6f);
}

TEST(Projection, CylindricalByHand) {
    // A tube of radius 1 from y = 0 to y = 4: v = y / 4, u the longitude about the bounds' centre line.
    Mesh m = tube(8, 1.0f, 4.0f);
    project_texcoords(m, TexcoordProjection::Cylindrical, 1);
    Vec2 t = texcoord_at(m, {0, 4, -1});
    EXPECT_NEAR(t.x, 0.25f, 1e-6f);
    EXPECT_FLOAT_EQ(t.y, 1.0f);
    EXPECT_FLOAT_EQ(texcoord_at(m, {-1, 0, 0}).y, 0.0f);
    EXPECT_NEAR(texcoord_at(m, {-1, 0, 0}).x, 0.5f, 1e-6f);
}

TEST(Projection, SeamIsSplitSoNoTriangleWrapsBack) {
    // The 16 shared vertices of the tube; the two at +x (u = 0) get a copy at u = 1 for the
    // triangles between u = 15/16 and the seam.
    Mesh m = tube(16, 1.0f, 1.0f);
    project_texcoords(m, TexcoordProjection::Cylindrical, 1);
    EXPECT_EQ(m.vertex_count(), 34u);
    EXPECT_NEAR(widest_u(m), 1.0f / 16, 1e-6f);
    float highest = 0;
    for (const Vec2& t : m.texcoords) highest = std::max(highest, t.x);
    EXPECT_EQ(highest, 1.0f);
    // A copy is the same point with the other texcoord.
    EXPECT_EQ(m.positions[32], m.positions[0]);
}

TEST(Projection, PoleVerticesGetTheirTrianglesMeanU) {
    // A cone, apex on the axis: its longitude is undefined, so each triangle gets its own apex at
    // the middle of its base edge's u.
    Mesh m;
    const int around = 6;
    for (int i = 0; i < around; ++i) {
        float a = 2 * kPi * float(i) / float(around);
        m.positions.push_back({std::cos(a), 0, -std::sin(a)});
    }
    m.positions.push_back({0, 1, 0});
    for (int i = 0; i < around; ++i) {
        m.indices.insert(m.indices.end(), {uint32_t(i), uint32_t((i + 1) % around), uint32_t(around)});
        m.material_ids.push_back(0);
    }
    project_texcoords(m, TexcoordProjection::Spherical, 1);
    EXPECT_EQ(m.vertex_count(), size_t(around + 1 + around - 1 + 1));  // apex copies, and the seam copy at +x
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        Vec2 a = m.texcoords[m.indices[3 * t]], b = m.texcoords[m.indices[3 * t + 1]], apex = m.texcoords[m.indices[3 * t + 2]];
        EXPECT_NEAR(apex.x, 0.5f * (a.x + b.x), 1e-6f) << "triangle " << t;
        EXPECT_NEAR(apex.x, (t + 0.5f) / around, 1e-6f) << "triangle " << t;
        EXPECT_FLOAT_EQ(apex.y, 1.0f);
    }
}

TEST(Projection, ScaleMultipliesBothAxes) {
    Mesh m = make_plane(1);
    scale_texcoords(m, 4, -2);
    Vec2 t = texcoord_at(m, {1, 0, -1});  // (1, 1) before
    EXPECT_EQ(t.x, 4.0f);
    EXPECT_EQ(t.y, -2.0f);
}

// ---- the [[object]] keys ----

TEST(ObjectTexcoords, PrimitivesKeepTheirOwnAndGetTangents) {
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"plane\"\ntranslate = [0, 2, 0]\n"));
    ASSERT_TRUE(s.mesh.has_texcoords());
    ASSERT_TRUE(s.mesh.has_tangents());
    Vec2 t = texcoord_at(s.mesh, {1, 2, -1});
    EXPECT_EQ(t.x, 1.0f);
    EXPECT_EQ(t.y, 1.0f);
}

TEST(ObjectTexcoords, PlanarProjectionIsInObjectSpace) {
    // The cube moved and turned: the projection is taken before the transform, so the texcoords are
    // those of the unit cube's corners, u = 0.5 + x / 2, v = 0.5 + y / 2 along z, times uv_scale.
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"cube\"\ntexcoords = \"planar\"\nuv_axis = \"z\"\n"
                                     "uv_scale = [2, 3]\ntranslate = [10, 0, 0]\nrotate = [0, 90, 0]\n"));
    ASSERT_TRUE(s.mesh.has_texcoords());
    // Object corner (1, 1, 1) is at world (10 + 1, 1, -1) after Ry(90): (x, z) -> (z, -x).
    Vec2 t = texcoord_at(s.mesh, {11, 1, -1});
    EXPECT_NEAR(t.x, 2.0f, 1e-6f);
    EXPECT_NEAR(t.y, 3.0f, 1e-6f);
}

TEST(ObjectTexcoords, SphericalOnAnObjFile) {
    write_scene("v 0 -1 0\nv 1 0 0\nv 0 0 -1\nv 0 1 0\nf 1 2 3\nf 2 4 3\n", "wedge.obj");
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"wedge.obj\"\ntexcoords = \"spherical\"\nuv_scale = 2\n"));
    ASSERT_TRUE(s.mesh.has_texcoords());
    // Bounds centre (0.5, 0, -0.5): the vertex (1, 0, 0) is at direction (0.5, 0, 0.5), u = -1/8 + 1 = 7/8.
    Vec2 t = texcoord_at(s.mesh, {1, 0, 0});
    EXPECT_NEAR(t.x, 2 * 0.875f, 1e-6f);
    EXPECT_NEAR(t.y, 2 * 0.5f, 1e-6f);
    EXPECT_TRUE(s.mesh.has_tangents());
}

TEST(ObjectTexcoords, MeshWithoutTexcoordsHasNone) {
    write_scene("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "bare.obj");
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"bare.obj\"\n"));
    EXPECT_FALSE(s.mesh.has_texcoords());
    EXPECT_FALSE(s.mesh.has_tangents());
}

TEST(ObjectTexcoords, MixingTexturedAndUntexturedObjectsMarksTriangles) {
    write_scene("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "plain.obj");
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"plain.obj\"\n[[object]]\nmesh = \"plane\"\n"));
    ASSERT_TRUE(s.mesh.has_texcoords());
    ASSERT_EQ(s.mesh.triangle_count(), 3u);
    EXPECT_FALSE(s.mesh.triangle_has_texcoords(0));
    EXPECT_TRUE(s.mesh.triangle_has_texcoords(1));
    EXPECT_TRUE(s.mesh.triangle_has_texcoords(2));
    // The untextured triangle's vertices still have tangents, orthogonal to their normals.
    ASSERT_TRUE(s.mesh.has_tangents());
    for (size_t v = 0; v < s.mesh.vertex_count(); ++v)
        EXPECT_NEAR(dot(s.mesh.tangents[v].xyz(), s.mesh.normals[v]), 0.0f, 1e-6f);
}

TEST(ObjectTexcoords, BadKeysAreErrorsAtTheirLine) {
    EXPECT_TRUE(scene_fails_with("[[object]]\nmesh = \"cube\"\ntexcoords = \"planer\"\n", 3, "did you mean \"planar\"?"));
    EXPECT_TRUE(scene_fails_with("[[object]]\nmesh = \"cube\"\nuv_axis = \"y\"\n", 3, "only applies with texcoords"));
    EXPECT_TRUE(scene_fails_with("[[object]]\nmesh = \"cube\"\ntexcoords = \"planar\"\nuv_axis = \"w\"\n", 4,
                                 "must be \"x\", \"y\" or \"z\""));
    EXPECT_TRUE(scene_fails_with("[[object]]\nmesh = \"cube\"\nuv_scale = [1, 0]\n", 3, "must not be zero"));
    EXPECT_TRUE(scene_fails_with("[[object]]\nmesh = \"cube\"\nuv_scale = [1, 2, 3]\n", 3, "an array of 2 numbers"));
    EXPECT_TRUE(scene_fails_with("[[object]]\nmesh = \"cube\"\nuv_scale = \"big\"\n", 3, "a number or an array of 2 numbers"));
    write_scene("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "novt.obj");
    EXPECT_TRUE(scene_fails_with("[[object]]\nmesh = \"novt.obj\"\ntexcoords = \"file\"\n", 3, "has no texture coordinates"));
    EXPECT_TRUE(scene_fails_with("[[object]]\nmesh = \"novt.obj\"\n\nuv_scale = 2\n", 4, "needs texture coordinates"));
}

TEST(ObjectTexcoords, MissingMapFileIsASceneWarning) {
    write_scene("newmtl m\nmap_Kd gone.png\n", "maps.mtl");
    write_scene("mtllib maps.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/1 2/1 3/1\n", "maps.obj");
    Scene s = load_scene(write_scene("[[object]]\nmesh = \"maps.obj\"\n"));
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("gone.png"), std::string::npos) << s.warnings[0];
}
