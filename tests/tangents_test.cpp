// Per-vertex tangents: direction and handedness from the texcoords, orthogonality to the normal,
// degenerate cases, and what transform_mesh and append_mesh do to them.
#include "scene/tangents.h"

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "scene/primitives.h"
#include "scene/texcoords.h"
#include "scene/vertex_normals.h"

using namespace senca;

namespace {

// Float sums of a handful of unit vectors and one normalisation: 1e-5 is some 50 ulps, far above
// rounding and far below any real error (a tangent off by a degree is 1.7e-2 from orthogonal).
constexpr float kTolerance = 1e-5f;

void expect_unit_and_orthogonal(const Mesh& m) {
    ASSERT_TRUE(m.has_tangents());
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        const Vec4& t = m.tangents[v];
        ASSERT_NEAR(length(t.xyz()), 1.0f, kTolerance) << "vertex " << v;
        ASSERT_NEAR(dot(t.xyz(), m.normals[v]), 0.0f, kTolerance) << "vertex " << v;
        ASSERT_TRUE(t.w == 1.0f || t.w == -1.0f) << "vertex " << v;
    }
}

}  // namespace

TEST(Tangents, PlaneWithUvAlongXAndZ) {
    // u = (x + 1) / 2, v = (1 - z) / 2: dp/du = +x, dp/dv = -z = cross(+y, +x), so w = +1.
    Mesh m = make_plane(3);
    compute_tangents(m);
    expect_unit_and_orthogonal(m);
    for (const Vec4& t : m.tangents) {
        EXPECT_NEAR(t.x, 1.0f, kTolerance);
        EXPECT_NEAR(t.y, 0.0f, kTolerance);
        EXPECT_NEAR(t.z, 0.0f, kTolerance);
        EXPECT_EQ(t.w, 1.0f);
    }
}

TEST(Tangents, MirroredUvGivesMinusOne) {
    // u flipped: dp/du = -x, while dp/dv is still -z; cross(n, t) = cross(y, -x) = +z = -dp/dv.
    Mesh m = make_plane(2);
    for (Vec2& t : m.texcoords) t.x = 1.0f - t.x;
    compute_tangents(m);
    for (const Vec4& t : m.tangents) {
        EXPECT_NEAR(t.x, -1.0f, kTolerance);
        EXPECT_EQ(t.w, -1.0f);
    }
}

TEST(Tangents, BitangentFollowsV) {
    // The MikkTSpace reconstruction w cross(n, t) is dp/dv's direction, for the plain and the mirrored plane.
    for (bool mirrored : {false, true}) {
        Mesh m = make_plane(1);
        if (mirrored)
            for (Vec2& t : m.texcoords) t.y = 1.0f - t.y;
        compute_tangents(m);
        Vec3 along_v = mirrored ? Vec3(0, 0, 1) : Vec3(0, 0, -1);
        for (size_t v = 0; v < m.vertex_count(); ++v) {
            Vec3 b = cross(m.normals[v], m.tangents[v].xyz()) * m.tangents[v].w;
            EXPECT_NEAR(dot(b, along_v), 1.0f, kTolerance);
        }
    }
}

TEST(Tangents, OrthogonalToTheNormalEverywhereOnSpheres) {
    for (Mesh m : {make_uv_sphere(32, 16), make_icosphere(3), make_torus(1.0f, 0.3f, 24, 12), make_teapot(6)}) {
        compute_tangents(m);
        expect_unit_and_orthogonal(m);
    }
}

TEST(Tangents, SphereTangentRunsAlongIncreasingU) {
    // u = atan2(-z, x) / 2 pi grows toward -z at +x, toward +x at +z: the tangent is
    // (-sin phi', 0, -cos phi') for phi' = 2 pi u, the unit circle's derivative; no vertex is mirrored.
    Mesh m = make_uv_sphere(64, 32);
    compute_tangents(m);
    float worst = 1.0f;
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        const Vec3& p = m.positions[v];
        EXPECT_EQ(m.tangents[v].w, 1.0f) << "vertex " << v;
        if (std::fabs(p.y) > 0.9f) continue;  // near the poles the facets' dp/du tilts away from the circle's
        worst = std::min(worst, dot(m.tangents[v].xyz(), normalize(Vec3(p.z, 0, -p.x))));
    }
    // A facet's dp/du runs along a ring chord, off the circle's tangent by half the 5.6-degree grid
    // step (2.8 degrees); the corner-angle weights of the chords on either side are not quite equal,
    // so some of it stays (measured 2.5 degrees at |y| = 0.9). 0.998 is 3.6 degrees.
    EXPECT_GT(worst, 0.998f);
}

TEST(Tangents, DegenerateUvGetsSomeOrthogonalTangent) {
    // One triangle, all three texcoords equal: no dp/du. The tangent is any unit vector in the plane.
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 1}};
    m.indices = {0, 1, 2};
    m.material_ids = {0};
    m.texcoords = {{0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}};
    compute_vertex_normals(m, NormalWeighting::Angle, 60);
    m.texcoords = {{0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}};
    compute_tangents(m);
    expect_unit_and_orthogonal(m);
    // Collinear texcoords are degenerate too.
    m.texcoords = {{0, 0}, {0.5f, 0.5f}, {1, 1}};
    compute_tangents(m);
    expect_unit_and_orthogonal(m);
}

TEST(Tangents, ZeroAreaTrianglesAreSkipped) {
    // A sliver with its three corners on a line, sharing two vertices with a good triangle whose
    // dp/du is +x; the sliver's own dp/du would be along the line (+z), and it must not count.
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, -1}, {0, 0, 1}};
    m.normals.assign(4, Vec3(0, 1, 0));
    m.texcoords = {{0, 0}, {1, 0}, {0, 1}, {0.5f, 3.0f}};
    m.indices = {0, 1, 2, 0, 2, 3};
    m.material_ids = {0, 0};
    compute_tangents(m);
    for (uint32_t v : {0u, 2u}) EXPECT_NEAR(m.tangents[v].x, 1.0f, kTolerance) << "vertex " << v;
    expect_unit_and_orthogonal(m);
}

TEST(Tangents, UntexturedTrianglesAreSkipped) {
    // Two coplanar triangles sharing an edge, the second marked untextured with garbage texcoords
    // that would turn the tangent: the shared vertices keep the first triangle's +x.
    Mesh m = make_plane(1);
    m.textured_triangles = {1, 0};
    m.texcoords[m.indices[5]] = {-7.0f, 3.0f};  // the second triangle's vertex the first lacks
    compute_tangents(m);
    for (uint32_t i : {m.indices[0], m.indices[1], m.indices[2]}) EXPECT_NEAR(m.tangents[i].x, 1.0f, kTolerance);
    expect_unit_and_orthogonal(m);
}

TEST(Tangents, NoTexcoordsNoTangentsAndNormalsAreRequired) {
    Mesh m = make_cube();
    m.texcoords.clear();
    m.tangents = {Vec4(1, 0, 0, 1)};
    compute_tangents(m);
    EXPECT_TRUE(m.tangents.empty());
    Mesh no_normals = make_plane(1);
    no_normals.normals.clear();
    EXPECT_THROW(compute_tangents(no_normals), std::invalid_argument);
}

TEST(Tangents, OrthogonalTangentForAnyNormal) {
    for (Vec3 n : {Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, -1), normalize(Vec3(1, 1, 1)), normalize(Vec3(-0.2f, 0.9f, 0.1f))}) {
        Vec4 t = orthogonal_tangent(n);
        EXPECT_NEAR(length(t.xyz()), 1.0f, kTolerance);
        EXPECT_NEAR(dot(t.xyz(), n), 0.0f, kTolerance);
        EXPECT_EQ(t.w, 1.0f);
    }
}

TEST(Tangents, TransformKeepsThemUnitAndOrthogonal) {
    // Non-uniform scale and a rotation: tangents by M, normals by M^-T, both renormalised.
    Mesh m = make_uv_sphere(64, 32);
    compute_tangents(m);
    Mat4 transform = Mat4::translate({1, 2, 3}) * Mat4::rotate(normalize(Vec3(1, 2, 0.5f)), 0.7f) * Mat4::scale({3, 0.5f, 1.5f});
    Mesh moved = m;
    transform_mesh(moved, transform);
    expect_unit_and_orthogonal(moved);
    // The transformed tangent is still dp/du's direction: on the unit sphere dp/du is along
    // (z, 0, -x) (SphereTangentRunsAlongIncreasingU), so on the moved one along M (z, 0, -x).
    // The facets' chord error of the unit sphere (SphereTangentRunsAlongIncreasingU) seen through
    // M: measured 2.3 degrees within |y| <= 0.7; 0.998 is 3.6 degrees.
    Mesh recomputed = moved;
    compute_tangents(recomputed);
    float worst = 1.0f;
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        const Vec3& p = m.positions[v];
        EXPECT_EQ(moved.tangents[v].w, recomputed.tangents[v].w) << "vertex " << v;
        if (std::fabs(p.y) > 0.7f) continue;
        Vec3 expected = normalize(transform_vector(transform, Vec3(p.z, 0, -p.x)));
        worst = std::min(worst, dot(moved.tangents[v].xyz(), expected));
    }
    EXPECT_GT(worst, 0.998f);
}

TEST(Tangents, MirroringTransformFlipsW) {
    Mesh m = make_plane(2);
    compute_tangents(m);
    transform_mesh(m, Mat4::scale({-1, 1, 1}));
    expect_unit_and_orthogonal(m);
    Mesh recomputed = m;
    compute_tangents(recomputed);
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        EXPECT_EQ(m.tangents[v].w, -1.0f);
        EXPECT_NEAR(m.tangents[v].x, -1.0f, kTolerance);  // dp/du mirrored to -x
        EXPECT_EQ(recomputed.tangents[v].w, -1.0f);
        EXPECT_NEAR(dot(recomputed.tangents[v].xyz(), m.tangents[v].xyz()), 1.0f, kTolerance);
    }
}

TEST(Tangents, AppendFillsTheMissingOnes) {
    Mesh textured = make_plane(1);
    compute_tangents(textured);
    Mesh plain = make_cube();
    plain.texcoords.clear();
    Mesh a = plain;
    append_mesh(a, textured);
    ASSERT_TRUE(a.has_texcoords());
    ASSERT_TRUE(a.has_tangents());
    ASSERT_EQ(a.textured_triangles.size(), 14u);
    for (size_t t = 0; t < 12; ++t) EXPECT_FALSE(a.triangle_has_texcoords(t));
    for (size_t t = 12; t < 14; ++t) EXPECT_TRUE(a.triangle_has_texcoords(t));
    expect_unit_and_orthogonal(a);
    for (size_t v = 24; v < a.vertex_count(); ++v) EXPECT_NEAR(a.tangents[v].x, 1.0f, kTolerance);
    // Appending to an empty mesh copies, flags and all; two fully textured meshes need no flags.
    Mesh b;
    append_mesh(b, textured);
    append_mesh(b, textured);
    EXPECT_TRUE(b.textured_triangles.empty());
    EXPECT_TRUE(b.has_tangents());
    EXPECT_EQ(b.texcoords.size(), 8u);
}

TEST(Tangents, TheSameBitsOnAnyNumberOfThreads) {
    // A sphere of 80,000 triangles (several of compute_tangents' chunks), in its own order and
    // shuffled (so that most vertices have triangles in several chunks): the same tangents, to
    // the bit, on one thread and on four.
    Mesh sphere = make_uv_sphere(200, 201);
    for (bool shuffled : {false, true}) {
        if (shuffled) {
            std::vector<uint32_t> order(sphere.triangle_count());
            for (uint32_t t = 0; t < order.size(); ++t) order[t] = t;
            std::shuffle(order.begin(), order.end(), std::mt19937(7));
            std::vector<uint32_t> indices(sphere.indices.size());
            for (size_t t = 0; t < order.size(); ++t)
                for (int k = 0; k < 3; ++k) indices[3 * t + k] = sphere.indices[3 * size_t(order[t]) + k];
            sphere.indices = indices;
        }
        Mesh one = sphere, four = sphere;
        tbb::task_arena(1).execute([&] { compute_tangents(one); });
        tbb::task_arena(4).execute([&] { compute_tangents(four); });
        ASSERT_EQ(one.tangents.size(), sphere.vertex_count());
        ASSERT_EQ(four.tangents.size(), sphere.vertex_count());
        EXPECT_EQ(std::memcmp(one.tangents.data(), four.tangents.data(), one.tangents.size() * sizeof(Vec4)), 0)
            << "shuffled " << shuffled;
        expect_unit_and_orthogonal(four);
    }
}
