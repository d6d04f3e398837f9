// Vertex normals from face normals: the three weightings, welding by position, creases, degenerate faces.
#include "scene/vertex_normals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <tuple>

#include "scene/primitives.h"
#include "scene/tangents.h"

namespace senca {
namespace {

void expect_vec_near(const Vec3& a, const Vec3& b, float tolerance, const std::string& what = "") {
    EXPECT_LE(length(a - b), tolerance) << what << ": (" << a.x << ", " << a.y << ", " << a.z << ") vs (" << b.x << ", "
                                        << b.y << ", " << b.z << ")";
}

Mesh triangles(std::vector<Vec3> positions, std::vector<uint32_t> indices) {
    Mesh m;
    m.positions = std::move(positions);
    m.indices = std::move(indices);
    m.material_ids.assign(m.indices.size() / 3, 0);
    return m;
}

// Every triangle with its own three vertices, as an STL file or a flat-shaded export would have it.
Mesh unweld(const Mesh& m) {
    Mesh soup;
    for (uint32_t i : m.indices) {
        soup.indices.push_back(static_cast<uint32_t>(soup.positions.size()));
        soup.positions.push_back(m.positions[i]);
    }
    soup.material_ids = m.material_ids;
    return soup;
}

// One vertex per distinct position (the opposite of unweld).
Mesh weld(const Mesh& m) {
    Mesh welded;
    for (uint32_t i : m.indices) {
        uint32_t found = 0;
        while (found < welded.positions.size() && !(welded.positions[found] == m.positions[i])) ++found;
        if (found == welded.positions.size()) welded.positions.push_back(m.positions[i]);
        welded.indices.push_back(found);
    }
    welded.material_ids = m.material_ids;
    return welded;
}

// The distinct (position, normal) pairs the triangles use: what a renderer would have to store.
size_t distinct_vertices(const Mesh& m) {
    std::set<std::tuple<float, float, float, long, long, long>> seen;
    for (uint32_t i : m.indices) {
        const Vec3 &p = m.positions[i], &n = m.normals[i];
        seen.insert({p.x, p.y, p.z, std::lround(n.x * 1e5f), std::lround(n.y * 1e5f), std::lround(n.z * 1e5f)});
    }
    return seen.size();
}

void expect_unit_normals(const Mesh& m) {
    ASSERT_TRUE(m.has_normals());
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        ASSERT_TRUE(is_finite(m.normals[v])) << "vertex " << v;
        ASSERT_NEAR(length(m.normals[v]), 1.0f, 1e-5f) << "vertex " << v;
    }
}

constexpr NormalWeighting kAllWeightings[] = {NormalWeighting::Uniform, NormalWeighting::Area, NormalWeighting::Angle};

// ---------------------------------------------------------------- face_normal

TEST(FaceNormal, CounterClockwiseFrontAndDegenerateZero) {
    Mesh m = triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {0.5f, 1e-3f, 0}, {0.5f, 1e-9f, 0}, {3, 3, 3}},
                       {0, 1, 2, 0, 2, 1, 0, 0, 1, 0, 1, 3, 0, 1, 4, 0, 1, 5, 0, 6, 6});
    EXPECT_EQ(face_normal(m, 0), Vec3(0, 0, 1));
    EXPECT_EQ(face_normal(m, 1), Vec3(0, 0, -1));
    EXPECT_EQ(face_normal(m, 2), Vec3(0, 0, 0)) << "repeated vertex";
    EXPECT_EQ(face_normal(m, 3), Vec3(0, 0, 0)) << "collinear";
    expect_vec_near(face_normal(m, 4), Vec3(0, 0, 1), 1e-6f, "thin but real");
    EXPECT_EQ(face_normal(m, 5), Vec3(0, 0, 0)) << "flatter than float precision can resolve";
    EXPECT_EQ(face_normal(m, 6), Vec3(0, 0, 0)) << "zero-length edge";
}

TEST(FaceNormal, UnitLengthForAnyScale) {
    for (float s : {1e-3f, 1.0f, 1e4f}) {
        Mesh m = triangles({{0, 0, 0}, {0, 0, s}, {s, 0, 0}}, {0, 1, 2});
        expect_vec_near(face_normal(m, 0), Vec3(0, 1, 0), 1e-6f);
    }
}

// ---------------------------------------------------------------- creases on the cube

TEST(VertexNormals, CubeWithCrease30KeepsItsFaceNormals) {
    for (NormalWeighting w : kAllWeightings) {
        Mesh m = make_cube();
        const Mesh original = m;
        compute_vertex_normals(m, w, 30.0f);
        expect_unit_normals(m);
        EXPECT_EQ(m.vertex_count(), 24u);
        EXPECT_EQ(m.indices, original.indices);
        EXPECT_EQ(distinct_vertices(m), 24u);
        for (size_t v = 0; v < 24; ++v) expect_vec_near(m.normals[v], original.normals[v], 1e-6f, "vertex " + std::to_string(v));
    }
}

TEST(VertexNormals, CubeWithCrease180HasDiagonalCornersUnderAngleWeighting) {
    Mesh m = make_cube();
    compute_vertex_normals(m, NormalWeighting::Angle, 180.0f);
    expect_unit_normals(m);
    EXPECT_EQ(m.vertex_count(), 24u) << "no corner needs two normals";
    EXPECT_EQ(distinct_vertices(m), 8u);
    const float third = 1.0f / std::sqrt(3.0f);
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        const Vec3& p = m.positions[v];
        expect_vec_near(m.normals[v], Vec3(p.x * third, p.y * third, p.z * third), 1e-6f, "corner " + std::to_string(v));
    }
}

TEST(VertexNormals, CubeCornersUnderUniformWeightingTiltTowardTheSplitFaces) {
    // make_cube cuts each face along one diagonal, so a corner touches 1 or 2 triangles of each
    // face: counting triangles skews the corners that lie on diagonals, counting angles does not.
    Mesh m = make_cube();
    compute_vertex_normals(m, NormalWeighting::Uniform, 180.0f);
    float worst = 1.0f;
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        const Vec3& p = m.positions[v];
        worst = std::min(worst, dot(m.normals[v], normalize(p)));
    }
    EXPECT_LT(worst, 0.96f) << "some corner is more than 16 degrees off the diagonal";
}

TEST(VertexNormals, CreaseAngleIsInclusiveAndSplitsOnlyWhereNeeded) {
    // The cube's faces meet at 90 degrees: below that every corner splits in three, above it none does.
    for (auto [crease, expected] : {std::pair{0.0f, 24u}, {89.0f, 24u}, {90.0f, 8u}, {91.0f, 8u}, {179.0f, 8u}}) {
        Mesh m = make_cube();
        compute_vertex_normals(m, NormalWeighting::Angle, crease);
        EXPECT_EQ(distinct_vertices(m), expected) << "crease " << crease;
    }
}

TEST(VertexNormals, WeldedCubeIsSplitAlongItsCreases) {
    // 8 shared corners and crease 30: each corner splits into three copies, one per face. The first
    // normal a vertex receives keeps its index; the copies are appended.
    Mesh m = weld(make_cube());
    ASSERT_EQ(m.vertex_count(), 8u);
    const std::vector<Vec3> corners = m.positions;
    compute_vertex_normals(m, NormalWeighting::Angle, 30.0f);
    expect_unit_normals(m);
    EXPECT_EQ(m.vertex_count(), 24u);
    EXPECT_EQ(m.triangle_count(), 12u);
    EXPECT_EQ(m.material_ids.size(), 12u);
    for (size_t v = 0; v < 8; ++v) EXPECT_EQ(m.positions[v], corners[v]);
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        Vec3 g = face_normal(m, t);
        for (int k = 0; k < 3; ++k) expect_vec_near(m.normals[m.indices[3 * t + k]], g, 1e-6f, "triangle " + std::to_string(t));
    }
}

TEST(VertexNormals, SeparateVerticesAtOnePositionAreTreatedAsOne) {
    // A triangle soup (no shared vertices) still smooths, and still keeps its creases.
    Mesh soup = unweld(make_cube());
    ASSERT_EQ(soup.vertex_count(), 36u);
    Mesh sharp = soup;
    compute_vertex_normals(sharp, NormalWeighting::Angle, 30.0f);
    EXPECT_EQ(sharp.vertex_count(), 36u);
    EXPECT_EQ(distinct_vertices(sharp), 24u);
    Mesh smooth = soup;
    compute_vertex_normals(smooth, NormalWeighting::Angle, 180.0f);
    EXPECT_EQ(smooth.vertex_count(), 36u);
    EXPECT_EQ(distinct_vertices(smooth), 8u);

    Mesh sphere = unweld(make_icosphere(3));
    compute_vertex_normals(sphere, NormalWeighting::Angle, 30.0f);
    expect_unit_normals(sphere);
    EXPECT_EQ(sphere.vertex_count(), 3u * 1280u);
    EXPECT_EQ(distinct_vertices(sphere), 642u) << "one normal per position: the sphere is smooth";
    for (size_t v = 0; v < sphere.vertex_count(); ++v) ASSERT_GT(dot(sphere.normals[v], sphere.positions[v]), 0.9995f);
}

TEST(VertexNormals, SmoothMeshKeepsItsVertices) {
    Mesh sphere = make_icosphere(3);
    const Mesh exact = sphere;
    compute_vertex_normals(sphere, NormalWeighting::Angle, 30.0f);
    EXPECT_EQ(sphere.vertex_count(), exact.vertex_count());
    EXPECT_EQ(sphere.indices, exact.indices);
    for (size_t v = 0; v < sphere.vertex_count(); ++v) ASSERT_GT(dot(sphere.normals[v], exact.normals[v]), 0.9995f);
}

// ---------------------------------------------------------------- the weightings, worked by hand

// The corner of the cube [0, 1]^3 at the origin, faces wound outward (normals -x, -y, -z); the
// x = 0 face is cut into two triangles (O, Z, D) and (O, D, Y) with D = (0, 1, 1), each 45 degrees at O.
Mesh split_corner() {
    return triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 1}},
                     {0, 2, 1,  /* z = 0 face, normal -z */
                      0, 1, 3,  /* y = 0 face, normal -y */
                      0, 3, 4,  /* x = 0 face, first half, normal -x */
                      0, 4, 2}); /* x = 0 face, second half */
}

TEST(VertexNormals, SplitFaceSkewsUniformButNotAngleWeighting) {
    Mesh uniform = split_corner(), area = split_corner(), angle = split_corner();
    compute_vertex_normals(uniform, NormalWeighting::Uniform, 180.0f);
    compute_vertex_normals(area, NormalWeighting::Area, 180.0f);
    compute_vertex_normals(angle, NormalWeighting::Angle, 180.0f);
    // Uniform: -z - y - 2x, tilted acos(4 / sqrt 18) = 19.47 degrees toward the split face.
    expect_vec_near(uniform.normals[0], Vec3(-2, -1, -1) / std::sqrt(6.0f), 1e-6f, "uniform");
    // Area: all four triangles have area 1/2, so here it is skewed the same way.
    expect_vec_near(area.normals[0], Vec3(-2, -1, -1) / std::sqrt(6.0f), 1e-6f, "area");
    // Angle: 90 degrees of each face, (pi/4 + pi/4)(-x) + (pi/2)(-y) + (pi/2)(-z): the exact diagonal.
    expect_vec_near(angle.normals[0], Vec3(-1, -1, -1) / std::sqrt(3.0f), 1e-6f, "angle");
    EXPECT_NEAR(degrees(std::acos(dot(uniform.normals[0], angle.normals[0]))), 19.47f, 0.01f);
}

TEST(VertexNormals, AreaWeightingByHand) {
    // Two triangles sharing the origin: area 1/2 facing +z and area 3 facing +x (legs 2 and 3).
    Mesh make = triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 2, 0}, {0, 0, 3}}, {0, 1, 2, 0, 3, 4});
    Mesh area = make, uniform = make, angle = make;
    compute_vertex_normals(area, NormalWeighting::Area, 180.0f);
    compute_vertex_normals(uniform, NormalWeighting::Uniform, 180.0f);
    compute_vertex_normals(angle, NormalWeighting::Angle, 180.0f);
    // 0.5 z + 3 x, normalised: (6, 0, 1) / sqrt 37.
    expect_vec_near(area.normals[0], Vec3(6, 0, 1) / std::sqrt(37.0f), 1e-6f, "area");
    // Both faces count once, and both have a right angle at the origin.
    expect_vec_near(uniform.normals[0], Vec3(1, 0, 1) / std::sqrt(2.0f), 1e-6f, "uniform");
    expect_vec_near(angle.normals[0], Vec3(1, 0, 1) / std::sqrt(2.0f), 1e-6f, "angle");
    // Vertices of one face only take that face's normal.
    expect_vec_near(area.normals[1], Vec3(0, 0, 1), 1e-6f, "on the +z face only");
    expect_vec_near(area.normals[4], Vec3(1, 0, 0), 1e-6f, "on the +x face only");
}

TEST(VertexNormals, AngleWeightingIsIndependentOfTessellation) {
    // The same cube corner with the x = 0 face cut into 1, 2, 3 or 8 fan triangles around O.
    for (int pieces : {1, 2, 3, 8}) {
        Mesh m = triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 2, 1, 0, 1, 3});
        uint32_t previous = 3;  // Z; the fan runs from Z to Y over the arc of the quarter circle
        for (int i = 1; i <= pieces; ++i) {
            double a = std::numbers::pi / 2 * i / pieces;
            uint32_t next = i == pieces ? 2u : static_cast<uint32_t>(m.positions.size());
            if (i < pieces) m.positions.push_back({0, float(std::sin(a)), float(std::cos(a))});
            m.indices.insert(m.indices.end(), {0u, previous, next});
            m.material_ids.push_back(0);
            previous = next;
        }
        compute_vertex_normals(m, NormalWeighting::Angle, 180.0f);
        expect_vec_near(m.normals[0], Vec3(-1, -1, -1) / std::sqrt(3.0f), 1e-6f, std::to_string(pieces) + " pieces");
    }
}

// ---------------------------------------------------------------- degenerate input

TEST(VertexNormals, DegenerateFacesContributeNothing) {
    for (NormalWeighting w : kAllWeightings) {
        Mesh clean = split_corner();
        compute_vertex_normals(clean, w, 180.0f);

        Mesh dirty = split_corner();
        dirty.positions.push_back({2, 0, 0});  // vertex 5, used only by a degenerate face
        dirty.indices.insert(dirty.indices.end(), {0, 0, 1,    // repeated vertex
                                                   0, 1, 5,    // collinear
                                                   2, 2, 2});  // a point
        dirty.material_ids.resize(dirty.triangle_count(), 0);
        compute_vertex_normals(dirty, w, 180.0f);
        expect_unit_normals(dirty);
        EXPECT_EQ(dirty.vertex_count(), 6u) << "degenerate faces split nothing";
        for (size_t v = 0; v < 5; ++v) EXPECT_EQ(dirty.normals[v], clean.normals[v]) << "vertex " << v;
        EXPECT_EQ(dirty.normals[5], Vec3(0, 1, 0)) << "no usable face: the fallback +y";
    }
}

TEST(VertexNormals, VerticesWithoutFacesGetAUnitNormal) {
    Mesh m = split_corner();
    m.positions.push_back({5, 5, 5});  // on no triangle at all
    m.positions.push_back({0, 0, 0});  // on no triangle, but at the corner's position
    compute_vertex_normals(m, NormalWeighting::Angle, 180.0f);
    expect_unit_normals(m);
    EXPECT_EQ(m.normals[5], Vec3(0, 1, 0));
    expect_vec_near(m.normals[6], m.normals[0], 1e-6f, "takes the average at its position");

    Mesh empty;
    compute_vertex_normals(empty, NormalWeighting::Area, 30.0f);
    EXPECT_TRUE(empty.normals.empty());
}

TEST(VertexNormals, TwoSidedSheetDoesNotCancelToZero) {
    // The same triangle wound both ways: with crease 180 the two normals cancel at every corner, so
    // each side falls back to its own face normal (and the vertices split).
    Mesh m = triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2, 0, 2, 1});
    compute_vertex_normals(m, NormalWeighting::Uniform, 180.0f);
    expect_unit_normals(m);
    EXPECT_EQ(m.vertex_count(), 6u);
    for (size_t t = 0; t < 2; ++t)
        for (int k = 0; k < 3; ++k) EXPECT_EQ(m.normals[m.indices[3 * t + k]], face_normal(m, t));
}

TEST(VertexNormals, RejectsNegativeOrNaNCreaseAndBadIndices) {
    Mesh m = make_cube();
    EXPECT_THROW(compute_vertex_normals(m, NormalWeighting::Angle, -1.0f), std::invalid_argument);
    EXPECT_THROW(compute_vertex_normals(m, NormalWeighting::Angle, std::nanf("")), std::invalid_argument);
    Mesh bad = triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 3});
    EXPECT_THROW(compute_vertex_normals(bad, NormalWeighting::Angle, 30.0f), std::invalid_argument);
}

TEST(VertexNormals, AveragedNormalsConvergeToTheTeapotPatchNormals) {
    // The patch derivatives and the averaged face normals describe the same surface: the mean angle
    // between them falls with the square of the grid spacing (measured 2.38, 0.62, 0.16 degrees at
    // tessellation 8, 16, 32). It cannot reach zero at a fixed tessellation: one-sided averages at
    // the open edges (lid rim, spout tip) and the tight bottom fillet stay 10-20 degrees off at 16.
    double previous = 0;
    for (int n : {8, 16, 32}) {
        Mesh exact = make_teapot(n);
        Mesh averaged = exact;
        compute_vertex_normals(averaged, NormalWeighting::Angle, 60.0f);
        expect_unit_normals(averaged);
        ASSERT_EQ(averaged.triangle_count(), exact.triangle_count());
        double sum = 0;
        for (size_t c = 0; c < exact.indices.size(); ++c) {
            float cosine = dot(exact.normals[exact.indices[c]], averaged.normals[averaged.indices[c]]);
            sum += degrees(std::acos(std::min(cosine, 1.0f)));
        }
        double mean = sum / exact.indices.size();
        if (n == 16) {
            EXPECT_LT(mean, 1.0) << "tessellation " << n;
        }
        if (previous > 0) {
            EXPECT_GT(previous / mean, 3.0) << "tessellation " << n << ": not second order";
        }
        previous = mean;
    }
}

TEST(VertexNormals, CreaseSplitKeepsTexcoordsAndClearsTangents) {
    // Two triangles folded 90 degrees along a shared edge: crease 30 splits the edge's vertices, and
    // each copy keeps its texcoord.
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, -1}, {0, 1, 0}};
    m.indices = {0, 1, 2, 1, 0, 3};
    m.material_ids = {0, 0};
    m.texcoords = {{0.1f, 0.2f}, {0.3f, 0.4f}, {0.5f, 0.6f}, {0.7f, 0.8f}};
    m.tangents.assign(4, Vec4(1, 0, 0, 1));
    compute_vertex_normals(m, NormalWeighting::Angle, 30);
    ASSERT_EQ(m.vertex_count(), 6u);
    EXPECT_TRUE(m.tangents.empty());
    ASSERT_TRUE(m.has_texcoords());
    for (size_t v = 4; v < 6; ++v) {
        size_t original = m.positions[v] == Vec3(0, 0, 0) ? 0 : 1;
        EXPECT_EQ(m.texcoords[v].x, m.texcoords[original].x);
        EXPECT_EQ(m.texcoords[v].y, m.texcoords[original].y);
    }
    compute_tangents(m);
    ASSERT_TRUE(m.has_tangents());
    for (size_t v = 0; v < m.vertex_count(); ++v) EXPECT_NEAR(dot(m.tangents[v].xyz(), m.normals[v]), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace senca
