// The built-in primitives: counts, exact geometry and normals, outward winding, volumes, the teapot.
#include "scene/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <tuple>

#include "scene/tangents.h"
#include "scene/texcoords.h"

namespace senca {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 corner(const Mesh& m, size_t t, int k) { return m.positions[m.indices[3 * t + k]]; }

// Volume enclosed by a closed mesh by the divergence theorem: the sum over triangles of the signed
// volumes of the tetrahedra (origin, a, b, c), a . (b x c) / 6. Positive when the fronts face out.
double signed_volume(const Mesh& m) {
    double v = 0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        Vec3 a = corner(m, t, 0), b = corner(m, t, 1), c = corner(m, t, 2);
        v += (double(a.x) * (double(b.y) * c.z - double(b.z) * c.y) - double(a.y) * (double(b.x) * c.z - double(b.z) * c.x) +
              double(a.z) * (double(b.x) * c.y - double(b.y) * c.x));
    }
    return v / 6.0;
}

// Indices in range, one material id (0) per triangle, finite positions, finite unit normals.
void expect_well_formed(const Mesh& m) {
    ASSERT_EQ(m.indices.size() % 3, 0u);
    ASSERT_TRUE(m.has_normals());
    ASSERT_EQ(m.material_ids.size(), m.triangle_count());
    for (uint32_t id : m.material_ids) ASSERT_EQ(id, 0u);
    for (uint32_t i : m.indices) ASSERT_LT(i, m.vertex_count());
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        ASSERT_TRUE(is_finite(m.positions[v])) << "vertex " << v;
        ASSERT_TRUE(is_finite(m.normals[v])) << "vertex " << v;
        ASSERT_NEAR(length(m.normals[v]), 1.0f, 1e-5f) << "vertex " << v;
    }
}

// The smallest dot product between triangle t's geometric normal (from its winding) and its
// vertex normals: positive means the front the rasteriser sees is the side the normals light.
float normal_agreement(const Mesh& m, size_t t) {
    Vec3 g = normalize(cross(corner(m, t, 1) - corner(m, t, 0), corner(m, t, 2) - corner(m, t, 0)));
    float worst = 2.0f;
    for (int k = 0; k < 3; ++k) worst = std::min(worst, dot(g, m.normals[m.indices[3 * t + k]]));
    return worst;
}

void expect_fronts_match_normals(const Mesh& m) {
    for (size_t t = 0; t < m.triangle_count(); ++t) ASSERT_GT(normal_agreement(m, t), 0.0f) << "triangle " << t;
}

using Key = std::tuple<float, float, float>;
Key key(const Vec3& p) { return {p.x + 0.0f, p.y + 0.0f, p.z + 0.0f}; }  // + 0 folds -0 into +0

// Edges by position (so split vertices still count as one edge), each with how many triangles run
// along it one way and the other. Consistently wound: every edge used by two or more triangles is
// used equally often both ways (a flipped patch shows as an edge used twice the same way); closed:
// that holds for every edge, none is a boundary.
void expect_consistently_wound(const Mesh& m, bool closed) {
    std::map<std::pair<Key, Key>, std::pair<int, int>> edges;
    for (size_t t = 0; t < m.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            Key a = key(corner(m, t, k)), b = key(corner(m, t, (k + 1) % 3));
            if (a < b)
                ++edges[{a, b}].first;
            else
                ++edges[{b, a}].second;
        }
    for (const auto& [edge, uses] : edges) {
        auto [forward, backward] = uses;
        if (!closed && forward + backward == 1) continue;  // a boundary edge
        ASSERT_EQ(forward, backward) << "an edge used " << forward << " times one way and " << backward
                                     << " times the other: neighbours wound oppositely" << (closed ? " or a hole" : "");
    }
}

// Generalised winding number (Jacobson et al. 2013): the solid angle the mesh subtends at q over
// 4 pi, each triangle's by Van Oosterom and Strackee (1983). About 1 inside an outward-wound
// surface and 0 outside, and robust to the teapot's small openings.
double winding_number(const Mesh& m, const Vec3& q) {
    double sum = 0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        double a[3], b[3], c[3];
        Vec3 pa = corner(m, t, 0) - q, pb = corner(m, t, 1) - q, pc = corner(m, t, 2) - q;
        for (int i = 0; i < 3; ++i) a[i] = pa[i], b[i] = pb[i], c[i] = pc[i];
        auto dot3 = [](const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
        double bc[3] = {b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
        double la = std::sqrt(dot3(a, a)), lb = std::sqrt(dot3(b, b)), lc = std::sqrt(dot3(c, c));
        double det = dot3(a, bc);
        double den = la * lb * lc + dot3(a, b) * lc + dot3(b, c) * la + dot3(c, a) * lb;
        sum += 2.0 * std::atan2(det, den);
    }
    return sum / (4.0 * kPi);
}

// ---------------------------------------------------------------- icosphere

// The number of distinct positions: vertices split at a texture seam count once.
size_t distinct_positions(const Mesh& m) {
    std::set<Key> positions;
    for (const Vec3& p : m.positions) positions.insert(key(p));
    return positions.size();
}

TEST(Icosphere, TriangleAndVertexCounts) {
    for (int s = 0; s <= 8; ++s) {
        Mesh m = make_icosphere(s);
        size_t four_s = size_t(1) << (2 * s);
        EXPECT_EQ(m.triangle_count(), 20 * four_s) << "subdivisions " << s;
        if (s <= 6) {
            EXPECT_EQ(distinct_positions(m), 10 * four_s + 2) << "subdivisions " << s;  // Euler: V = T / 2 + 2
        }
        // The seam copies: one seam meridian's worth, about 2^s vertices, plus a pole copy per
        // triangle at each pole (5 from level 1 on).
        EXPECT_GE(m.vertex_count(), 10 * four_s + 2) << "subdivisions " << s;
        EXPECT_LE(m.vertex_count(), 10 * four_s + 2 + 4 * (size_t(1) << s) + 10) << "subdivisions " << s;
    }
}

TEST(Icosphere, VerticesOnTheUnitSphereWithNormalEqualToPosition) {
    for (int s = 0; s <= 5; ++s) {
        Mesh m = make_icosphere(s);
        expect_well_formed(m);
        for (size_t v = 0; v < m.vertex_count(); ++v) {
            ASSERT_NEAR(length(m.positions[v]), 1.0f, 1e-5f);
            ASSERT_LE(length(m.normals[v] - m.positions[v]), 1e-5f);
        }
    }
}

TEST(Icosphere, FrontsFaceOutwardAndTheSurfaceIsClosed) {
    for (int s = 0; s <= 4; ++s) {
        Mesh m = make_icosphere(s);
        expect_fronts_match_normals(m);
        expect_consistently_wound(m, true);
    }
}

TEST(Icosphere, VolumeApproachesFourThirdsPi) {
    // Level 0 is the icosahedron with circumradius 1: edge a = 4 / sqrt(10 + 2 sqrt 5), volume (5/12)(3 + sqrt 5) a^3.
    double a = 4.0 / std::sqrt(10.0 + 2.0 * std::sqrt(5.0));
    EXPECT_NEAR(signed_volume(make_icosphere(0)), 5.0 / 12.0 * (3.0 + std::sqrt(5.0)) * a * a * a, 1e-5);
    // Inscribed, so always a little less; the deficit goes with the squared edge length, which halves
    // per level (measured: 0.394, 0.127, 0.034, ..., 0.535 * 4^-s in the limit).
    const double sphere = 4.0 / 3.0 * kPi;
    for (int s = 0; s <= 7; ++s) {
        double deficit = (sphere - signed_volume(make_icosphere(s))) / sphere;
        EXPECT_GT(deficit, 0.0) << "subdivisions " << s;
        EXPECT_LT(deficit, 0.6 * std::pow(4.0, -s)) << "subdivisions " << s;
    }
}

TEST(Icosphere, RejectsOutOfRangeSubdivisions) {
    EXPECT_THROW(make_icosphere(-1), std::invalid_argument);
    EXPECT_THROW(make_icosphere(9), std::invalid_argument);
}

// ---------------------------------------------------------------- uv sphere

TEST(UvSphere, TriangleAndVertexCounts) {
    for (auto [segments, rings] : {std::pair{3, 2}, {4, 3}, {16, 8}, {33, 17}, {64, 32}}) {
        Mesh m = make_uv_sphere(segments, rings);
        EXPECT_EQ(m.triangle_count(), size_t(2 * segments * (rings - 1))) << segments << " x " << rings;
        // A ring has segments + 1 vertices (the seam twice), a pole one per triangle.
        EXPECT_EQ(m.vertex_count(), size_t(2 * segments + (segments + 1) * (rings - 1))) << segments << " x " << rings;
        EXPECT_EQ(distinct_positions(m), size_t(2 + segments * (rings - 1))) << segments << " x " << rings;
    }
}

TEST(UvSphere, VerticesOnTheUnitSphereWithNormalEqualToPosition) {
    for (auto [segments, rings] : {std::pair{3, 2}, {5, 4}, {32, 16}, {100, 51}}) {
        Mesh m = make_uv_sphere(segments, rings);
        expect_well_formed(m);
        for (size_t v = 0; v < m.vertex_count(); ++v) {
            ASSERT_NEAR(length(m.positions[v]), 1.0f, 1e-5f);
            ASSERT_LE(length(m.normals[v] - m.positions[v]), 1e-5f);
        }
        Bounds b = mesh_bounds(m);
        EXPECT_FLOAT_EQ(b.hi.y, 1.0f);
        EXPECT_FLOAT_EQ(b.lo.y, -1.0f);
    }
}

TEST(UvSphere, FrontsFaceOutwardAndTheSurfaceIsClosed) {
    for (auto [segments, rings] : {std::pair{3, 2}, {4, 3}, {7, 5}, {32, 16}}) {
        Mesh m = make_uv_sphere(segments, rings);
        expect_fronts_match_normals(m);
        expect_consistently_wound(m, true);
    }
}

TEST(UvSphere, VolumeApproachesFourThirdsPi) {
    // An n-gon inscribed in a circle misses (2 pi / n)^2 / 6 of its area to leading order; around
    // and along (pi / rings per band) the two add. Measured ratios to that estimate stay in
    // [0.69, 1.48] from 3 x 2 to 128 x 64, so 1.6 times it bounds the deficit.
    const double sphere = 4.0 / 3.0 * kPi;
    for (int segments : {3, 4, 8, 16, 32, 64, 128})
        for (int rings : {2, 3, 8, 16, 32, 64}) {
            double estimate = (std::pow(2.0 * kPi / segments, 2) + std::pow(kPi / rings, 2)) / 6.0;
            double deficit = (sphere - signed_volume(make_uv_sphere(segments, rings))) / sphere;
            EXPECT_GT(deficit, 0.0) << segments << " x " << rings;
            EXPECT_LT(deficit, 1.6 * estimate) << segments << " x " << rings;
        }
    double fine = (sphere - signed_volume(make_uv_sphere(256, 128))) / sphere;
    EXPECT_LT(fine, 3e-4);
}

TEST(UvSphere, RejectsTooFewSegmentsOrRings) {
    EXPECT_THROW(make_uv_sphere(2, 8), std::invalid_argument);
    EXPECT_THROW(make_uv_sphere(8, 1), std::invalid_argument);
    EXPECT_THROW(make_uv_sphere(-5, -5), std::invalid_argument);
}

// ---------------------------------------------------------------- plane

TEST(Plane, CountsBoundsAndFacingUp) {
    for (int n : {1, 2, 5, 16}) {
        Mesh m = make_plane(n);
        expect_well_formed(m);
        EXPECT_EQ(m.triangle_count(), size_t(2 * n * n));
        EXPECT_EQ(m.vertex_count(), size_t((n + 1) * (n + 1)));
        Bounds b = mesh_bounds(m);
        EXPECT_EQ(b.lo.x, -1.0f);
        EXPECT_EQ(b.hi.x, 1.0f);
        EXPECT_EQ(b.lo.z, -1.0f);
        EXPECT_EQ(b.hi.z, 1.0f);
        EXPECT_EQ(b.lo.y, 0.0f);
        EXPECT_EQ(b.hi.y, 0.0f);
        double area = 0;
        for (size_t t = 0; t < m.triangle_count(); ++t) {
            Vec3 g = cross(corner(m, t, 1) - corner(m, t, 0), corner(m, t, 2) - corner(m, t, 0));
            ASSERT_GT(g.y, 0.0f) << "triangle " << t << " is not counter-clockwise seen from +y";
            area += 0.5 * length(g);
        }
        EXPECT_NEAR(area, 4.0, 1e-5);
        for (const Vec3& normal : m.normals) ASSERT_EQ(normal, Vec3(0, 1, 0));
        expect_consistently_wound(m, false);
    }
}

TEST(Plane, RejectsZeroDivisions) { EXPECT_THROW(make_plane(0), std::invalid_argument); }

// ---------------------------------------------------------------- cube

TEST(Cube, TwentyFourVerticesWithFaceNormals) {
    Mesh m = make_cube();
    expect_well_formed(m);
    EXPECT_EQ(m.vertex_count(), 24u);
    EXPECT_EQ(m.triangle_count(), 12u);
    std::map<Key, int> per_normal;
    for (size_t v = 0; v < 24; ++v) {
        const Vec3 &p = m.positions[v], &n = m.normals[v];
        EXPECT_EQ(std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z), 1.0f) << "normal not along an axis";
        EXPECT_EQ(dot(p, n), 1.0f) << "vertex not on the face its normal names";
        for (int i = 0; i < 3; ++i) EXPECT_EQ(std::fabs(p[i]), 1.0f);
        ++per_normal[key(n)];
    }
    EXPECT_EQ(per_normal.size(), 6u);
    for (const auto& [n, count] : per_normal) EXPECT_EQ(count, 4);
    Bounds b = mesh_bounds(m);
    EXPECT_EQ(b.lo, Vec3(-1.0f));
    EXPECT_EQ(b.hi, Vec3(1.0f));
    for (size_t t = 0; t < 12; ++t) EXPECT_FLOAT_EQ(normal_agreement(m, t), 1.0f) << "triangle " << t;
}

TEST(Cube, ClosedOutwardWithVolumeEight) {
    Mesh m = make_cube();
    expect_consistently_wound(m, true);
    EXPECT_NEAR(signed_volume(m), 8.0, 1e-6);
}

// ---------------------------------------------------------------- torus

TEST(Torus, CountsAndExactGeometry) {
    for (auto [major, minor, segments, sides] : {std::tuple{1.0f, 0.25f, 3, 3}, {2.0f, 0.5f, 24, 12}, {1.5f, 1.0f, 64, 32}}) {
        Mesh m = make_torus(major, minor, segments, sides);
        expect_well_formed(m);
        EXPECT_EQ(m.vertex_count(), size_t((segments + 1) * (sides + 1)));  // both seams twice
        EXPECT_EQ(distinct_positions(m), size_t(segments * sides));
        EXPECT_EQ(m.triangle_count(), size_t(2 * segments * sides));
        for (size_t v = 0; v < m.vertex_count(); ++v) {
            const Vec3& p = m.positions[v];
            float ring = std::sqrt(p.x * p.x + p.z * p.z);
            // On the torus: distance minor from the ring circle; the normal points away from it.
            Vec3 centre = Vec3(p.x, 0, p.z) * (major / ring);
            ASSERT_NEAR(length(p - centre), minor, 1e-5f);
            ASSERT_LE(length(m.normals[v] - (p - centre) / minor), 1e-5f);
        }
        Bounds b = mesh_bounds(m);
        EXPECT_LE(b.hi.x, major + minor + 1e-5f);
        EXPECT_LE(b.hi.y, minor + 1e-5f);
    }
}

TEST(Torus, FrontsFaceOutwardAndTheSurfaceIsClosed) {
    for (auto [segments, sides] : {std::pair{3, 3}, {4, 5}, {24, 12}}) {
        Mesh m = make_torus(2.0f, 0.5f, segments, sides);
        expect_fronts_match_normals(m);
        expect_consistently_wound(m, true);
    }
}

TEST(Torus, VolumeApproachesTwoPiSquaredRSquaredR) {
    // Pappus: 2 pi^2 R r^2. The mesh is a polygon tube swept along a polygon ring, each inscribed,
    // so the deficit is about ((2 pi / segments)^2 + (2 pi / sides)^2) / 6; measured it is 0.57 to
    // 1.00 of that from 3 x 3 to 128 x 128.
    const float major = 2.0f, minor = 0.5f;
    const double torus = 2.0 * kPi * kPi * major * minor * minor;
    for (int segments : {3, 4, 8, 32, 128})
        for (int sides : {3, 4, 8, 32, 128}) {
            double estimate = (std::pow(2.0 * kPi / segments, 2) + std::pow(2.0 * kPi / sides, 2)) / 6.0;
            double deficit = (torus - signed_volume(make_torus(major, minor, segments, sides))) / torus;
            EXPECT_GT(deficit, 0.0) << segments << " x " << sides;
            EXPECT_LT(deficit, 1.1 * estimate) << segments << " x " << sides;
        }
}

TEST(Torus, RejectsBadRadiiAndCounts) {
    EXPECT_THROW(make_torus(1.0f, 1.0f, 16, 8), std::invalid_argument);
    EXPECT_THROW(make_torus(1.0f, 2.0f, 16, 8), std::invalid_argument);
    EXPECT_THROW(make_torus(1.0f, 0.0f, 16, 8), std::invalid_argument);
    EXPECT_THROW(make_torus(1.0f, -0.5f, 16, 8), std::invalid_argument);
    EXPECT_THROW(make_torus(1.0f, std::nanf(""), 16, 8), std::invalid_argument);
    EXPECT_THROW(make_torus(INFINITY, 0.5f, 16, 8), std::invalid_argument);
    EXPECT_THROW(make_torus(1.0f, 0.5f, 2, 8), std::invalid_argument);
    EXPECT_THROW(make_torus(1.0f, 0.5f, 16, 2), std::invalid_argument);
}

// ---------------------------------------------------------------- teapot

// The 8 patches with a pole (4 of the lid knob, 4 of the bottom) lose one triangle per pole quad.
bool is_pole_patch(int patch) { return (patch >= 20 && patch < 24) || patch >= 28; }

// The worst normal agreement of each of the 32 patches (triangles come patch by patch, see teapot.cpp).
std::vector<float> agreement_per_patch(const Mesh& m, int n) {
    std::vector<float> worst(32, 2.0f);
    size_t t = 0;
    for (int patch = 0; patch < 32; ++patch) {
        size_t count = 2 * n * n - (is_pole_patch(patch) ? n : 0);
        for (size_t end = t + count; t < end; ++t) worst[patch] = std::min(worst[patch], normal_agreement(m, t));
    }
    EXPECT_EQ(t, m.triangle_count());
    return worst;
}

TEST(Teapot, TriangleCount) {
    for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 16, 64}) {
        Mesh m = make_teapot(n);
        EXPECT_EQ(m.triangle_count(), size_t(64 * n * n - 8 * n)) << "tessellation " << n;
        // Each patch has its own grid of vertices (their texcoords are its parameters), less one
        // pole vertex on each of the 8 pole patches: its n pole quads keep a triangle each, each
        // with its own pole vertex, and the (n + 1)-th is left unused and dropped.
        EXPECT_EQ(m.vertex_count(), size_t(32 * (n + 1) * (n + 1) - 8)) << "tessellation " << n;
    }
}

TEST(Teapot, WellFormedWithoutNaN) {
    for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 64}) {
        SCOPED_TRACE("tessellation " + std::to_string(n));
        expect_well_formed(make_teapot(n));
    }
}

TEST(Teapot, BoundingBoxMatchesTheControlPointData) {
    // From the data, y-up: the handle's outermost corner (-3.0, 1.8, 0) and the body's widest ring
    // (radius 2.0 at heights 0.9 to 1.35) are patch corners, so they are hit exactly at every
    // tessellation; the bottom's pole is at y = 0 and the knob's at y = 3.15. The spout tip's
    // farthest point is inside a patch edge (the cubic 3.3, 3.525, 3.45, 3.2 in x, maximum 3.434075
    // at u = 0.41), so the grid falls short by at most max|x''| / 2 * (1 / 2n)^2 = 0.225 / n^2.
    const float spout_tip = 3.434075f;
    for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 16, 64}) {
        Bounds b = mesh_bounds(make_teapot(n));
        EXPECT_FLOAT_EQ(b.lo.x, -3.0f) << "tessellation " << n;
        EXPECT_FLOAT_EQ(b.lo.y, 0.0f) << "tessellation " << n;
        EXPECT_FLOAT_EQ(b.hi.y, 3.15f) << "tessellation " << n;
        EXPECT_FLOAT_EQ(b.lo.z, -2.0f) << "tessellation " << n;
        EXPECT_FLOAT_EQ(b.hi.z, 2.0f) << "tessellation " << n;
        EXPECT_LE(b.hi.x, spout_tip + 1e-5f) << "tessellation " << n;
        EXPECT_GE(b.hi.x, spout_tip - 0.225f / (n * n) - 1e-5f) << "tessellation " << n;
    }
}

TEST(Teapot, PolesHaveAxisNormals) {
    for (int n : {1, 4, 8}) {
        Mesh m = make_teapot(n);
        int knob = 0, bottom = 0;
        for (size_t v = 0; v < m.vertex_count(); ++v) {
            if (m.positions[v] == Vec3(0.0f, 3.15f, 0.0f)) {
                ++knob;
                EXPECT_EQ(m.normals[v], Vec3(0, 1, 0));
            }
            if (m.positions[v] == Vec3(0.0f, 0.0f, 0.0f)) {
                ++bottom;
                EXPECT_EQ(m.normals[v], Vec3(0, -1, 0));
            }
        }
        // Each of the 4 knob and 4 bottom patches has a pole vertex per pole triangle (n of them),
        // all at one point, each with its own texcoord.
        EXPECT_EQ(knob, 4 * n);
        EXPECT_EQ(bottom, 4 * n);
    }
}

TEST(Teapot, TriangleFrontsAgreeWithTheNormals) {
    // From tessellation 6 on every triangle faces the way its vertex normals point. Below that a
    // few patches fold too sharply for any triangulation of their grid: the rim is a lip rolled
    // through about 200 degrees (one quad at n = 1 spans it), the handle and spout cross-sections
    // are half tubes whose single quad at n = 1 lies in the y = 0 plane (agreement exactly 0), the
    // spout's rolled lip needs n >= 6, and the knob's neck n >= 3.
    std::map<int, std::set<int>> folded = {
        {1, {0, 1, 2, 3, 12, 13, 14, 15, 16, 17, 18, 19}},
        {2, {18, 19, 20, 21, 22, 23}},
        {3, {18, 19}},
        {4, {18, 19}},
        {5, {18, 19}},
    };
    for (int n = 1; n <= 8; ++n) {
        std::vector<float> worst = agreement_per_patch(make_teapot(n), n);
        for (int patch = 0; patch < 32; ++patch) {
            if (folded[n].count(patch)) continue;
            EXPECT_GT(worst[patch], 0.0f) << "tessellation " << n << ", patch " << patch;
        }
    }
    for (int n : {12, 16, 32}) {
        Mesh m = make_teapot(n);
        for (size_t t = 0; t < m.triangle_count(); ++t) ASSERT_GT(normal_agreement(m, t), 0.0f) << n << ", " << t;
    }
}

TEST(Teapot, NeighbouringTrianglesAreWoundConsistently) {
    for (int n = 1; n <= 8; ++n) {
        SCOPED_TRACE("tessellation " + std::to_string(n));
        expect_consistently_wound(make_teapot(n), false);
    }
}

TEST(Teapot, FrontsFaceOutward) {
    // Consistent winding alone allows the whole teapot inside out; the winding number pins the
    // sign: about +1 inside the body, knob, handle and spout tubes, about 0 outside (including the
    // hole between handle and body). The spout's open tip lets its inside fall a little short of 1.
    Mesh m = make_teapot(8);
    for (Vec3 inside : {Vec3(0, 1.2f, 0), Vec3(0, 0.3f, 0), Vec3(1, 2, 1), Vec3(0, 2.95f, 0), Vec3(-2.519f, 2.095f, 0),
                        Vec3(-2.634f, 1.254f, 0), Vec3(2.538f, 1.622f, 0)})
        EXPECT_GT(winding_number(m, inside), 0.9) << inside.x << ", " << inside.y << ", " << inside.z;
    for (Vec3 outside : {Vec3(0, 5, 0), Vec3(0, -1, 0), Vec3(5, 1, 0), Vec3(0, 1, 3), Vec3(-2.3f, 1.5f, 0)})
        EXPECT_NEAR(winding_number(m, outside), 0.0, 0.05) << outside.x << ", " << outside.y << ", " << outside.z;
}

// ---------------------------------------------------------------- texture coordinates

Vec2 uv(const Mesh& m, size_t t, int k) { return m.texcoords[m.indices[3 * t + k]]; }

// The largest u and v range of any triangle: a triangle across an unsplit seam spans nearly 1.
std::pair<float, float> widest_triangle(const Mesh& m) {
    float du = 0, dv = 0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        Vec2 a = uv(m, t, 0), b = uv(m, t, 1), c = uv(m, t, 2);
        du = std::max(du, std::max({a.x, b.x, c.x}) - std::min({a.x, b.x, c.x}));
        dv = std::max(dv, std::max({a.y, b.y, c.y}) - std::min({a.y, b.y, c.y}));
    }
    return {du, dv};
}

void expect_texcoords_in(const Mesh& m, float u_max) {
    ASSERT_TRUE(m.has_texcoords());
    EXPECT_TRUE(m.textured_triangles.empty());
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        const Vec2& t = m.texcoords[v];
        ASSERT_TRUE(t.x >= 0.0f && t.x <= u_max && t.y >= 0.0f && t.y <= 1.0f) << "vertex " << v << ": " << t.x << ", " << t.y;
    }
}

TEST(Texcoords, EveryPrimitiveHasThemInTheUnitSquare) {
    expect_texcoords_in(make_uv_sphere(16, 8), 1.0f);
    expect_texcoords_in(make_plane(4), 1.0f);
    expect_texcoords_in(make_cube(), 1.0f);
    expect_texcoords_in(make_torus(1.0f, 0.25f, 12, 6), 1.0f);
    expect_texcoords_in(make_teapot(4), 1.0f);
    // The icosphere's seam triangles continue past u = 1 (see primitives.h), by less than a fifth
    // of a level-0 triangle's width, halving per level.
    for (int s = 0; s <= 6; ++s) expect_texcoords_in(make_icosphere(s), 1.0f + 0.2f / float(1 << s));
}

TEST(Texcoords, IcosphereIsTheSphericalProjectionWithItsSeamSplit) {
    for (int s = 0; s <= 6; ++s) {
        SCOPED_TRACE("subdivisions " + std::to_string(s));
        Mesh m = make_icosphere(s);
        // Seam continuity: a triangle interpolating back across the image would span nearly 1.
        EXPECT_LE(widest_triangle(m).first, 0.5f);
        for (size_t v = 0; v < m.vertex_count(); ++v) {
            const Vec3& p = m.positions[v];
            Vec2 t = m.texcoords[v], expected = spherical_texcoord(p, 1);
            // v exactly the formula's; u the formula's up to the seam's +1 (float rounding of atan2
            // of unit-length inputs: a few 1e-7), except at the poles, where u is the triangle's.
            EXPECT_EQ(t.y, expected.y) << "vertex " << v;
            if (p.x == 0.0f && p.z == 0.0f) continue;  // a pole
            float u = t.x >= 1.0f ? t.x - 1.0f : t.x;
            EXPECT_NEAR(std::fmod(u - expected.x + 1.5f, 1.0f) - 0.5f, 0.0f, 1e-6f) << "vertex " << v;
        }
    }
}

TEST(Texcoords, UvSphereIsLongitudeAndLatitude) {
    const int segments = 8, rings = 4;
    Mesh m = make_uv_sphere(segments, rings);
    // One step of the grid at most: a triangle never spans the seam.
    auto [du, dv] = widest_triangle(m);
    EXPECT_LE(du, 1.0f / segments + 1e-6f);
    EXPECT_LE(dv, 1.0f / rings + 1e-6f);
    // The vertex at +z (theta = pi / 2, phi = pi / 2): u = 1 - 1/4 by u = atan2(-z, x) / (2 pi) wrapped,
    // v = 1/2 on the equator.
    int found = 0;
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        if (length(m.positions[v] - Vec3(0, 0, 1)) > 1e-6f) continue;
        ++found;
        EXPECT_FLOAT_EQ(m.texcoords[v].x, 0.75f);
        EXPECT_FLOAT_EQ(m.texcoords[v].y, 0.5f);
    }
    EXPECT_EQ(found, 1);
    // Every vertex off the poles agrees with spherical_texcoord (as the icosphere does), the seam
    // column at u = 1 being u = 0's twin; 1e-6 is float atan2 on float positions.
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        if (std::fabs(m.positions[v].y) == 1.0f) {
            EXPECT_EQ(m.texcoords[v].y, m.positions[v].y > 0 ? 1.0f : 0.0f);
            continue;
        }
        Vec2 expected = spherical_texcoord(m.positions[v], 1);
        EXPECT_NEAR(std::fmod(m.texcoords[v].x, 1.0f), expected.x, 1e-6f) << "vertex " << v;
        EXPECT_NEAR(m.texcoords[v].y, expected.y, 1e-6f) << "vertex " << v;
    }
    // The pole vertices sit at the middle of their triangle's u range.
    for (size_t t = 0; t < m.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k)
            if (std::fabs(corner(m, t, k).y) == 1.0f) {
                EXPECT_FLOAT_EQ(uv(m, t, k).x, 0.5f * (uv(m, t, (k + 1) % 3).x + uv(m, t, (k + 2) % 3).x));
            }
}

TEST(Texcoords, PlaneSpansTheUnitSquareWithVUpTowardMinusZ) {
    Mesh m = make_plane(3);
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        const Vec3& p = m.positions[v];
        EXPECT_FLOAT_EQ(m.texcoords[v].x, (p.x + 1.0f) / 2.0f);
        EXPECT_FLOAT_EQ(m.texcoords[v].y, (1.0f - p.z) / 2.0f);
    }
}

TEST(Texcoords, CubeFacesAreUnitSquaresWithUprightSides) {
    Mesh m = make_cube();
    // Per face (4 vertices in order (0,0), (1,0), (1,1), (0,1)): dp/du and dp/dv from the corners.
    for (size_t f = 0; f < 6; ++f) {
        const Vec3* p = &m.positions[4 * f];
        const Vec2* t = &m.texcoords[4 * f];
        EXPECT_EQ(t[0].x, 0.0f);
        EXPECT_EQ(t[0].y, 0.0f);
        EXPECT_EQ(t[2].x, 1.0f);
        EXPECT_EQ(t[2].y, 1.0f);
        Vec3 along_u = (p[1] - p[0]) / 2.0f, along_v = (p[3] - p[0]) / 2.0f, n = m.normals[4 * f];
        EXPECT_EQ(cross(along_u, along_v), n) << "face " << f << " is mirrored";
        if (n.y == 0.0f) {
            EXPECT_EQ(along_v, Vec3(0, 1, 0)) << "side face " << f << " is not upright";
        }
    }
}

TEST(Texcoords, TorusRunsAroundTheRingAndTheTube) {
    const float major = 2.0f, minor = 0.5f;
    Mesh m = make_torus(major, minor, 8, 4);
    auto [du, dv] = widest_triangle(m);
    EXPECT_LE(du, 1.0f / 8 + 1e-6f);
    EXPECT_LE(dv, 1.0f / 4 + 1e-6f);
    // uv (1/4, 1/4): a quarter turn around the ring (to -z) and up to the top of the tube.
    for (size_t v = 0; v < m.vertex_count(); ++v)
        if (m.texcoords[v].x == 0.25f && m.texcoords[v].y == 0.25f) {
            EXPECT_LE(length(m.positions[v] - Vec3(0, minor, -major)), 1e-6f);
            return;
        }
    ADD_FAILURE() << "no vertex at uv (0.25, 0.25)";
}

TEST(Texcoords, TeapotPatchesAreUnmirroredAndTheBodyUpright) {
    const int n = 8;
    Mesh m = make_teapot(n);
    compute_tangents(m);
    size_t t = 0;
    for (int patch = 0; patch < 32; ++patch) {
        // The patch's triangles (in order, see agreement_per_patch) and the vertices they use.
        std::set<uint32_t> vertices;
        for (size_t end = t + 2 * n * n - (is_pole_patch(patch) ? n : 0); t < end; ++t)
            for (int k = 0; k < 3; ++k) vertices.insert(m.indices[3 * t + k]);
        // Its texcoords are its parameters: they span [0, 1]^2 exactly.
        float lo_u = 1, lo_v = 1, hi_u = 0, hi_v = 0;
        for (uint32_t v : vertices) {
            lo_u = std::min(lo_u, m.texcoords[v].x), hi_u = std::max(hi_u, m.texcoords[v].x);
            lo_v = std::min(lo_v, m.texcoords[v].y), hi_v = std::max(hi_v, m.texcoords[v].y);
        }
        EXPECT_EQ(lo_u, 0.0f) << "patch " << patch;
        EXPECT_EQ(lo_v, 0.0f) << "patch " << patch;
        EXPECT_EQ(hi_u, 1.0f) << "patch " << patch;
        EXPECT_EQ(hi_v, 1.0f) << "patch " << patch;
        // Nowhere mirrored: w = +1.
        for (uint32_t v : vertices) ASSERT_EQ(m.tangents[v].w, 1.0f) << "patch " << patch << " vertex " << v;
        // The body (patches 4 to 11): the tangent runs to the right seen from outside, the bitangent up.
        if (patch < 4 || patch >= 12) continue;
        for (uint32_t v : vertices) {
            const Vec3& p = m.positions[v];
            Vec3 outward = normalize(Vec3(p.x, 0, p.z));
            Vec3 right = cross(Vec3(0, 1, 0), outward);
            Vec3 tangent = m.tangents[v].xyz();
            Vec3 bitangent = cross(m.normals[v], tangent) * m.tangents[v].w;
            ASSERT_GT(dot(tangent, right), 0.5f) << "vertex " << v;
            ASSERT_GT(bitangent.y, 0.0f) << "vertex " << v;
        }
    }
    EXPECT_EQ(t, m.triangle_count());
}

TEST(Texcoords, SeamAndPoleCopiesLeaveNoVertexUnused) {
    // Renderers light every vertex with the material of a triangle using it.
    int shape = 0;
    for (const Mesh& m : {make_teapot(1), make_teapot(3), make_teapot(8), make_icosphere(0), make_icosphere(3),
                          make_uv_sphere(5, 3), make_torus(1.0f, 0.5f, 5, 3), make_plane(2), make_cube()}) {
        std::vector<bool> used(m.vertex_count(), false);
        for (uint32_t i : m.indices) used[i] = true;
        EXPECT_EQ(std::count(used.begin(), used.end(), false), 0) << "shape " << shape++;
    }
}

TEST(Teapot, RejectsOutOfRangeTessellation) {
    EXPECT_THROW(make_teapot(0), std::invalid_argument);
    EXPECT_THROW(make_teapot(65), std::invalid_argument);
}

}  // namespace
}  // namespace senca
