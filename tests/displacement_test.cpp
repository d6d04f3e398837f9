// Displacement mapping: subdivision, the displaced positions and normals, the silhouettes it
// changes (where a bump map of the same heights does not), the level chosen from edge lengths on
// screen, MTL disp maps, and the errors.
#include "scene/displacement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <tuple>

#include "core/error.h"
#include "core/image_file.h"
#include "raster/rasterizer.h"
#include "scene/primitives.h"
#include "scene/scene_loader.h"
#include "test_support.h"
#include "texture/node.h"

using namespace senca;

namespace {

const std::string& dir() {
    static const std::string d = test::scratch_dir();
    return d;
}

Scene load_text(const std::string& text, const std::string& name = "scene.toml") {
    return load_scene(test::write_file(dir(), name, text));
}

// load_scene must throw an InputError naming the file, with this line and this part of the message.
testing::AssertionResult fails_at(const std::string& text, int line, const std::string& part) {
    const std::string path = test::write_file(dir(), "bad.toml", text);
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

// Every edge, by the positions of its ends, and how many triangles use it.
std::map<std::tuple<float, float, float, float, float, float>, int> edge_uses(const Mesh& mesh) {
    std::map<std::tuple<float, float, float, float, float, float>, int> uses;
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            Vec3 a = mesh.positions[mesh.indices[3 * t + k]], b = mesh.positions[mesh.indices[3 * t + (k + 1) % 3]];
            if (std::tie(b.x, b.y, b.z) < std::tie(a.x, a.y, a.z)) std::swap(a, b);
            ++uses[{a.x, a.y, a.z, b.x, b.y, b.z}];
        }
    return uses;
}

// Closed: every edge (by position) is shared by exactly two triangles.
testing::AssertionResult is_closed(const Mesh& mesh) {
    for (const auto& [edge, count] : edge_uses(mesh))
        if (count != 2)
            return testing::AssertionFailure() << "edge from (" << std::get<0>(edge) << ", " << std::get<1>(edge) << ", "
                                               << std::get<2>(edge) << ") has " << count << " triangles";
    return testing::AssertionSuccess();
}

// A unit sphere 6 units in front of a 30-degree perspective camera, 401 x 401 pixels (odd, so
// the middle row and column pass through the sphere's centre), drawn in pure emission on black.
std::string sphere_scene(const std::string& material_keys, int subdivisions = 4) {
    return R"(
[output]
width = 401
height = 401
background = [0, 0, 0]
[camera]
position = [0, 0, 6]
look_at = [0, 0, 0]
fov_y = 30
near = 1
far = 20
[shading]
global_ambient = [0, 0, 0]
[[material]]
name = "m"
emission = [1, 1, 1]
)" + material_keys + R"(
[[object]]
mesh = "sphere"
subdivisions = )" + std::to_string(subdivisions) +
           "\nmaterial = \"m\"\n";
}

Image render(const Scene& scene) { return Rasterizer(scene).render(RenderOptions{}).color; }

bool covered(const Color& c) { return c.x > 0 || c.y > 0 || c.z > 0; }

size_t coverage(const Image& image) {
    size_t n = 0;
    for (const Color& c : image.pixels) n += covered(c);
    return n;
}

// Covered pixels in row y.
int row_width(const Image& image, int y) {
    int n = 0;
    for (int x = 0; x < image.width; ++x) n += covered(image.at(x, y));
    return n;
}

// The radius in pixels of the silhouette of a sphere of radius r centred d in front of the
// camera: its outline is a cone of half-angle asin(r / d), and the image's half-height H / 2
// pixels spans tan(fov / 2).
double silhouette_radius(double r, double d = 6.0, double fov_degrees = 30.0, double height = 401.0) {
    return height / 2.0 * std::tan(std::asin(r / d)) / std::tan(fov_degrees * M_PI / 360.0);
}

}  // namespace

// ---- Subdivision ----

TEST(Subdivision, EachLevelMultipliesTheTrianglesByFourAndKeepsASphereClosed) {
    const Mesh sphere = make_icosphere(1);
    ASSERT_EQ(sphere.triangle_count(), 80u);
    for (int level = 0; level <= 3; ++level) {
        Mesh mesh = sphere;
        subdivide_triangles(mesh, level);
        EXPECT_EQ(mesh.triangle_count(), 80u << (2 * level));
        EXPECT_EQ(mesh.material_ids.size(), mesh.triangle_count());
        ASSERT_TRUE(mesh.has_normals());
        ASSERT_TRUE(mesh.has_texcoords());
        // The icosphere has texture-seam copies of its vertices: closed by position all the same.
        EXPECT_TRUE(is_closed(mesh)) << "level " << level;
        for (const Vec3& n : mesh.normals) ASSERT_NEAR(length(n), 1.0f, 1e-6f);
    }
}

TEST(Subdivision, MidpointsAreExactMeansOfTheirEdge) {
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {2, 0, 0}, {0, 4, 0}};
    mesh.normals = {{0, 0, 1}, {1, 0, 0}, {0, 0, 1}};
    mesh.texcoords = {{0, 0}, {1, 0}, {0, 1}};
    mesh.indices = {0, 1, 2};
    mesh.material_ids = {7};
    subdivide_triangles(mesh, 1);
    ASSERT_EQ(mesh.triangle_count(), 4u);
    ASSERT_EQ(mesh.vertex_count(), 6u);
    // Midpoints in the order of the edges ab, bc, ca; values exact in binary.
    EXPECT_EQ(mesh.positions[3], Vec3(1, 0, 0));
    EXPECT_EQ(mesh.positions[4], Vec3(1, 2, 0));
    EXPECT_EQ(mesh.positions[5], Vec3(0, 2, 0));
    EXPECT_EQ(mesh.texcoords[4].x, 0.5f);
    EXPECT_EQ(mesh.texcoords[4].y, 0.5f);
    const float s = 1.0f / std::sqrt(2.0f);
    EXPECT_NEAR(mesh.normals[3].x, s, 1e-7f);
    EXPECT_NEAR(mesh.normals[3].z, s, 1e-7f);
    EXPECT_EQ(mesh.normals[5], Vec3(0, 0, 1));
    for (uint32_t id : mesh.material_ids) EXPECT_EQ(id, 7u);
    // Every child keeps the parent's winding: its normal is +z.
    for (size_t t = 0; t < 4; ++t) {
        const Vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                   c = mesh.positions[mesh.indices[3 * t + 2]];
        EXPECT_GT(cross(b - a, c - a).z, 0.0f) << "triangle " << t;
    }
}

// ---- Displaced positions and normals ----

TEST(Displacement, AConstantMovesTheUnitSphereToRadiusOneAndAQuarter) {
    Scene s = load_text(sphere_scene("displacement = 0.25", 3));
    ASSERT_EQ(s.mesh.triangle_count(), 1280u);  // level 0: the mesh's own vertices
    // 1e-5: float rounding of p + 0.25 n at radius 1.25 (ulp 1.2e-7) and of the unit normal.
    for (const Vec3& p : s.mesh.positions) ASSERT_NEAR(length(p), 1.25f, 1e-5f);
    // The recomputed normals of an icosphere are the angle-weighted means of its facets around
    // a vertex, radial up to the facets' irregularity: measured within 0.3 degrees at 3
    // subdivisions, so 0.5 degrees (cos = 0.99996) leaves a margin and still fails the normal of
    // a single facet (its normal is 4 to 5 degrees from the radius at its corners at this level).
    float worst = 1;
    for (size_t v = 0; v < s.mesh.vertex_count(); ++v)
        worst = std::min(worst, dot(s.mesh.normals[v], normalize(s.mesh.positions[v])));
    EXPECT_GT(worst, 0.99996f);
    EXPECT_LT(worst, 1.0f);  // not the sphere's own normals: recomputed from the faces
    EXPECT_TRUE(is_closed(s.mesh));
    ASSERT_TRUE(s.mesh.has_tangents());  // the sphere has texture coordinates
    for (size_t v = 0; v < s.mesh.vertex_count(); ++v)
        ASSERT_NEAR(dot(s.mesh.tangents[v].xyz(), s.mesh.normals[v]), 0.0f, 1e-4f);
}

TEST(Displacement, TheScaleMultipliesTheHeightAndSubdividedVerticesMoveAlongTheirNormals) {
    // Subdivision is linear: midpoints lie on the chords, inside the unit sphere, with the
    // renormalised mean normal, which for a sphere is their own direction from the centre. So
    // each vertex ends up 0.5 x 0.5 = 0.25 farther out than it was.
    Mesh plain = make_icosphere(2);
    subdivide_triangles(plain, 2);
    float lo = 2, hi = 0;
    for (const Vec3& p : plain.positions) lo = std::min(lo, length(p)), hi = std::max(hi, length(p));
    Scene s = load_text(sphere_scene("displacement = 0.5\ndisplacement_scale = 0.5\ntessellation_level = 2", 2));
    EXPECT_EQ(s.mesh.triangle_count(), 320u * 16u);
    for (const Vec3& p : s.mesh.positions) {
        ASSERT_GE(length(p), lo + 0.25f - 1e-5f);
        ASSERT_LE(length(p), hi + 0.25f + 1e-5f);
    }
    EXPECT_LT(lo, 0.99f);  // the check above sees midpoints, not only the sphere's own vertices
    EXPECT_TRUE(is_closed(s.mesh));
}

TEST(Displacement, ACubeKeepsItsCreasesAndDoesNotTear) {
    Scene s = load_text(R"(
[[material]]
name = "m"
displacement = 0.1
tessellation_level = 2
[[object]]
mesh = "cube"
material = "m"
)");
    EXPECT_EQ(s.mesh.triangle_count(), 12u * 16u);
    // The corners' copies, one per face with that face's normal, move together along their
    // mean normal: every edge still has two triangles.
    EXPECT_TRUE(is_closed(s.mesh));
    for (const Vec3& p : s.mesh.positions) {
        // A corner moves 0.1 along (1, 1, 1) / sqrt 3; nothing goes farther out.
        EXPECT_LE(std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}), 1.1f + 1e-5f);
    }
    // The face centres (vertices of level 2 at (0, 0, +-1) etc.) moved by 0.1 along the face
    // normal and keep it: the faces stay flat there, split from their neighbours' normals.
    int centres = 0;
    for (size_t v = 0; v < s.mesh.vertex_count(); ++v) {
        const Vec3& p = s.mesh.positions[v];
        if (std::abs(p.x) < 1e-6f && std::abs(p.y) < 1e-6f && std::abs(std::abs(p.z) - 1.1f) < 1e-6f) {
            ++centres;
            EXPECT_NEAR(s.mesh.normals[v].z, p.z > 0 ? 1.0f : -1.0f, 1e-6f);
        }
    }
    EXPECT_EQ(centres, 2);
    // Along a cube edge the creases stay: the midpoint of the top front edge, (0, 1, 1) moved
    // 0.1 along (0, 1, 1) / sqrt 2, has a copy for the top and one for the front, with normals
    // near +y and +z (tilted a few degrees by the edge's bevel), not one smoothed normal.
    const float out = 1.0f + 0.1f / std::sqrt(2.0f);
    int split_edge_vertices = 0;
    for (size_t v = 0; v < s.mesh.vertex_count(); ++v) {
        const Vec3& p = s.mesh.positions[v];
        if (std::abs(p.x) > 1e-6f || std::abs(p.y - out) > 1e-5f || std::abs(p.z - out) > 1e-5f) continue;
        for (size_t w = v + 1; w < s.mesh.vertex_count(); ++w)
            if (s.mesh.positions[w] == p && dot(s.mesh.normals[v], s.mesh.normals[w]) < 0.5f) ++split_edge_vertices;
    }
    EXPECT_GT(split_edge_vertices, 0);
}

TEST(Displacement, TrianglesOfOtherMaterialsKeepTheirVertices) {
    Scene s = load_text(R"(
[[material]]
name = "moved"
displacement = 0.5
[[material]]
name = "still"
[[object]]
mesh = "plane"
material = "moved"
[[object]]
mesh = "cube"
material = "still"
translate = [5, 0, 0]
)");
    ASSERT_EQ(s.mesh.triangle_count(), 2u + 12u);
    for (size_t t = 0; t < s.mesh.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            const Vec3& p = s.mesh.positions[s.mesh.indices[3 * t + k]];
            if (s.mesh.material_ids[t] == 0) EXPECT_FLOAT_EQ(p.y, 0.5f);                    // the plane, lifted
            else EXPECT_FLOAT_EQ(std::max({std::abs(p.x - 5), std::abs(p.y), std::abs(p.z)}), 1.0f);  // the cube
        }
}

// ---- Silhouettes: displacement against bump mapping of the same map ----

TEST(Displacement, AConstantHeightGrowsTheSilhouetteAsProjectionPredictsAndABumpDoesNot) {
    const double plain_radius = std::sqrt(coverage(render(load_scene(test::write_file(dir(), "plain.toml",
                                                                                     sphere_scene(""))))) /
                                          M_PI);
    const Image bumped = render(load_text(sphere_scene("bump = { texture = \"constant\", value = 0.25 }")));
    const Image displaced = render(load_text(sphere_scene("displacement = 0.25")));
    const double bumped_radius = std::sqrt(coverage(bumped) / M_PI);
    const double displaced_radius = std::sqrt(coverage(displaced) / M_PI);
    // The radius from the covered area: pixel centres inside a disc of radius r number
    // pi r^2 to within a few perimeter pixels' worth (Gauss circle problem, O(r^(2/3)) ~ 30 of
    // 50000 here), which is 0.05 pixel of radius; the icosphere of 4 subdivisions is inscribed
    // in its sphere, its facets at most 0.1% (0.15 pixel) inside. So half a pixel.
    EXPECT_NEAR(plain_radius, silhouette_radius(1.0), 0.5);
    EXPECT_NEAR(displaced_radius, silhouette_radius(1.25), 0.5);
    EXPECT_NEAR(displaced_radius - plain_radius, silhouette_radius(1.25) - silhouette_radius(1.0), 0.5);
    EXPECT_GT(displaced_radius - plain_radius, 30.0);  // 32.9 predicted (measured 32.91): the check has teeth
    // A bump map only tilts normals: the same pixels exactly.
    EXPECT_EQ(bumped_radius, plain_radius);
}

TEST(Displacement, LatitudeStripesRaiseTheirBandsOfTheSilhouetteOnly) {
    // Heights 1 (x 0.25) in bands of v (latitude, v = 1/2 at the equator): with v' = 2v + 1/4,
    // stripes are 1 on the first half of each period, so for v in [3/8, 5/8), latitudes within
    // 22.5 degrees of the equator; 0 from 22.5 to 67.5 degrees on either side.
    const std::string stripes = "{ texture = \"stripes\", direction = \"v\", scale = 2, offset = [0, 0.25], width = 0.5 }";
    const Image bumped = render(load_text(sphere_scene("bump = " + stripes + "\nbump_scale = 0.25")));
    const Scene displaced_scene =
        load_text(sphere_scene("displacement = " + stripes + "\ndisplacement_scale = 0.25\ntessellation_level = 2"));
    // The icosphere's seam and pole copies read the same v, so the same height: still closed.
    EXPECT_TRUE(is_closed(displaced_scene.mesh));
    const Image displaced = render(displaced_scene);
    const Image plain = render(load_text(sphere_scene("")));
    EXPECT_EQ(coverage(bumped), coverage(plain));
    EXPECT_GT(coverage(displaced), coverage(plain) + 5000);

    // The middle row crosses the raised equator: the silhouette of the sphere of radius 1.25,
    // 2 x 159.4 pixels wide, against 2 x 126.5 for the bump version. A row's count is its width
    // to +-1 pixel, the facets 0.3 pixel inside: 2 pixels.
    const int middle = 200;
    EXPECT_NEAR(row_width(displaced, middle), 2 * silhouette_radius(1.25), 2.0);
    EXPECT_NEAR(row_width(bumped, middle), 2 * silhouette_radius(1.0), 2.0);
    // 45 degrees south, in a band of height 0: the displaced sphere is as wide as the plain one
    // there (the raised equator reaches only 1.25 sin 22.5 = 0.48 down, above this row).
    const int south = middle + int(std::lround(silhouette_radius(1.0) * 0.7));
    EXPECT_NEAR(row_width(displaced, south), row_width(plain, south), 2.0);
    EXPECT_EQ(row_width(bumped, south), row_width(plain, south));
}

// ---- The level from edge lengths on screen ----

TEST(TessellationLevel, EdgePixelsPickTheLevelThatShortensEveryEdgeEnough) {
    // The plane [-1, 1]^2 under an orthographic camera showing 2 units in 400 pixels: 200
    // pixels a unit, so its sides are 400 pixels and its diagonal 565.7. After L levels the
    // diagonal's pieces are 565.7 / 2^L: 17.7 at L = 5, 35.4 at 4, 70.7 at 3.
    const Mesh plane = make_plane(1);
    const Camera camera = test::looking_down(2.0f);
    EXPECT_EQ(tessellation_level_for_edges(plane, 0, camera, 400, 400, 20.0f), 5);
    EXPECT_EQ(tessellation_level_for_edges(plane, 0, camera, 400, 400, 36.0f), 4);
    EXPECT_EQ(tessellation_level_for_edges(plane, 0, camera, 400, 400, 35.0f), 5);
    EXPECT_EQ(tessellation_level_for_edges(plane, 0, camera, 400, 400, 600.0f), 0);
    EXPECT_EQ(tessellation_level_for_edges(plane, 0, camera, 400, 400, 0.5f), 8);  // capped
    EXPECT_EQ(tessellation_level_for_edges(plane, 1, camera, 400, 400, 1.0f), 0);  // no triangle of material 1

    // Perspective: 5 units above the plane looking down, fov 90 degrees, 400 pixels: at depth 5
    // a unit is 200 / 5 = 40 pixels, the diagonal 113.1; level 3 gives 14.1, level 2 28.3.
    Camera perspective;
    perspective.position = {0, 5, 0};
    perspective.look_at = {0, 0, 0};
    perspective.up = {0, 0, -1};
    perspective.fov_y_degrees = 90;
    EXPECT_EQ(tessellation_level_for_edges(plane, 0, perspective, 400, 400, 15.0f), 3);
    EXPECT_EQ(tessellation_level_for_edges(plane, 0, perspective, 400, 400, 29.0f), 2);
    // An edge reaching behind the eye counts as long.
    perspective.position = {0, 5, 0.5f};
    perspective.look_at = {0, 5, -1};
    perspective.up = {0, 1, 0};
    Mesh tall = make_plane(1);
    for (Vec3& p : tall.positions) p = Vec3(p.x, p.y + 5, p.z);  // in the eye's plane, half behind it
    EXPECT_EQ(tessellation_level_for_edges(tall, 0, perspective, 400, 400, 1000.0f), 8);
}

TEST(TessellationLevel, TheSceneKeyTessellatesToTheChosenLevel) {
    Scene s = load_text(R"(
[output]
width = 400
height = 400
[camera]
projection = "orthographic"
position = [0, 5, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
height = 2
[[material]]
name = "m"
displacement = { texture = "noise", scale = 3 }
displacement_scale = 0.05
tessellation_edge_pixels = 20
[[object]]
mesh = "plane"
material = "m"
)");
    EXPECT_EQ(s.mesh.triangle_count(), 2u << (2 * 5));
    float lo = 1, hi = -1;
    for (const Vec3& p : s.mesh.positions) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
    // Noise in [0, 1] times 0.05, moved along +y: heights spread over most of [0, 0.05].
    EXPECT_GE(lo, 0.0f);
    EXPECT_LE(hi, 0.05f + 1e-6f);
    EXPECT_GT(hi - lo, 0.02f);
}

// ---- MTL disp maps ----

TEST(Displacement, AnMtlDispMapDisplacesABareObj) {
    const std::string folder = test::scratch_dir();
    write_image(folder + "/white.png", Image(4, 4, Color(1, 1, 1)), OutputEncoding::Linear);
    test::write_file(folder, "quad.mtl", "newmtl lifted\nKd 0.8 0.8 0.8\ndisp -bm 0.3 white.png\n");
    const std::string obj = test::write_file(folder, "quad.obj",
                                             "mtllib quad.mtl\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nv -1 0 -1\n"
                                             "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 1 0\n"
                                             "usemtl lifted\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
    Scene s = load_scene(obj);
    ASSERT_EQ(s.materials.size(), 1u);
    const Material& m = s.materials[0];
    ASSERT_TRUE(m.textures.displacement);
    EXPECT_FLOAT_EQ(m.displacement_scale, 0.3f);
    EXPECT_EQ(m.tessellation_edge_pixels, kMtlDisplacementEdgePixels);
    for (const std::string& w : s.warnings) EXPECT_EQ(w.find("disp"), std::string::npos) << w;
    // A white map (1.0) times -bm 0.3: the quad lifted by 0.3, subdivided for 4-pixel edges.
    for (const Vec3& p : s.mesh.positions) ASSERT_FLOAT_EQ(p.y, 0.3f);
    EXPECT_GT(s.mesh.triangle_count(), 2u * 256u);
    for (const Vec3& n : s.mesh.normals) ASSERT_NEAR(n.y, 1.0f, 1e-6f);

    // The same OBJ as an [[object]] of a scene file, its MTL material adopted: displaced too,
    // here under the scene's own camera.
    Scene in_scene = load_scene(test::write_file(folder, "wall.toml",
                                                 "[camera]\nposition = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, -1]\n"
                                                 "[[object]]\nmesh = \"quad.obj\"\n"));
    EXPECT_GT(in_scene.mesh.triangle_count(), 2u);
    for (const Vec3& p : in_scene.mesh.positions) ASSERT_FLOAT_EQ(p.y, 0.3f);
}

// ---- Errors ----

TEST(DisplacementErrors, KeysWithoutADisplacementMap) {
    EXPECT_TRUE(fails_at("[[material]]\nname = \"m\"\ndisplacement_scale = 2\n", 3,
                         "'displacement_scale' needs a 'displacement' map"));
    EXPECT_TRUE(fails_at("[[material]]\nname = \"m\"\n\ntessellation_level = 2\n", 4,
                         "'tessellation_level' needs a 'displacement' map"));
    EXPECT_TRUE(fails_at("[[material]]\nname = \"m\"\ntessellation_edge_pixels = 2\n", 3,
                         "'tessellation_edge_pixels' needs a 'displacement' map"));
}

TEST(DisplacementErrors, BadValues) {
    EXPECT_TRUE(fails_at("[[material]]\nname = \"m\"\ndisplacement = 0.1\ntessellation_level = 9\n", 4,
                         "must be an integer in 0..8 (got 9)"));
    EXPECT_TRUE(fails_at("[[material]]\nname = \"m\"\ndisplacement = 0.1\ntessellation_edge_pixels = 0\n", 4, "must be > 0"));
    EXPECT_TRUE(fails_at("[[material]]\nname = \"m\"\ndisplacement = \"high\"\n", 3,
                         "must be a number or a texture node, not a string"));
    EXPECT_TRUE(fails_at("[[material]]\nname = \"m\"\ndisplacement = 0.1\ntessellation_level = 1\n"
                         "tessellation_edge_pixels = 3\n",
                         5, "either 'tessellation_level' or 'tessellation_edge_pixels'"));
}

TEST(DisplacementErrors, TooManyTrianglesIsAnErrorAtTheMaterial) {
    // 2 x 1024^2 = 2 Mi triangles, 16 times over at level 2: 32 Mi, over the 16 Mi limit.
    EXPECT_TRUE(fails_at(R"([[material]]
name = "m"
displacement = 0.1
tessellation_level = 2

[[object]]
mesh = "plane"
divisions = 1024
material = "m"
)",
                         4, "over the limit of 16777216"));
    // Under the limit: built.
    Scene s = load_text(R"([[material]]
name = "m"
displacement = 0.1
tessellation_level = 1
[[object]]
mesh = "plane"
divisions = 64
material = "m"
)");
    EXPECT_EQ(s.mesh.triangle_count(), 2u * 64u * 64u * 4u);
}

TEST(DisplacementErrors, TheTriangleCapIsLowerUnderASmallMemoryBudget) {
    // A 1 MiB budget holds 1048576 / 192 = 5461 triangles; the plane's 2 x 16^2 = 512 at level 2
    // are 8192.
    const std::string scene = R"([[material]]
name = "m"
displacement = 0.1
tessellation_level = 2
[[object]]
mesh = "plane"
divisions = 16
material = "m"
)";
    setenv("SENCA_MEMORY_BUDGET_MIB", "1", 1);
    EXPECT_TRUE(fails_at(scene, 4,
                         "material 'm': tessellation level 2 makes 8192 triangles in the whole mesh, over the limit of "
                         "5461 (what the memory budget of 1.0 MiB holds at 192 bytes a triangle); lower "
                         "'tessellation_level' or raise 'tessellation_edge_pixels'"));
    unsetenv("SENCA_MEMORY_BUDGET_MIB");
    EXPECT_EQ(load_text(scene).mesh.triangle_count(), 8192u);
}

TEST(Displacement, AMaterialWithoutTrianglesOrWithoutDisplacementChangesNothing) {
    const std::string objects = "[[object]]\nmesh = \"sphere\"\nsubdivisions = 2\nmaterial = \"plain\"\n";
    Scene with = load_text("[[material]]\nname = \"plain\"\n[[material]]\nname = \"unused\"\ndisplacement = 1\n" + objects);
    Scene without = load_text("[[material]]\nname = \"plain\"\n" + objects);
    ASSERT_EQ(with.mesh.vertex_count(), without.mesh.vertex_count());
    for (size_t v = 0; v < with.mesh.vertex_count(); ++v) EXPECT_EQ(with.mesh.positions[v], without.mesh.positions[v]);
    EXPECT_EQ(with.mesh.indices, without.mesh.indices);
}

// The image size given beside a scene (--size, the viewer's window, Python's size=) reaches the
// loader, so tessellation_edge_pixels tessellates for the pixels that are drawn: the same mesh as
// a scene file of that [output] size, and finer than the file's own size gives.
TEST(TessellationLevel, TheRequestedImageSizeChoosesTheTessellation) {
    const std::string scene_path = test::source_dir() + "/scenes/displacement.toml";
    std::string text = test::read_bytes(scene_path);
    const size_t width_at = text.find("width = 640"), height_at = text.find("height = 360");
    ASSERT_NE(width_at, std::string::npos);
    ASSERT_NE(height_at, std::string::npos);
    text.replace(height_at, 12, "height = 1440");
    text.replace(width_at, 11, "width = 2560");
    // The copy sits beside the original so that its relative asset paths still resolve.
    const std::string big_path = test::source_dir() + "/scenes/.displacement-2560.toml";
    {
        std::FILE* f = std::fopen(big_path.c_str(), "wb");
        ASSERT_NE(f, nullptr);
        std::fwrite(text.data(), 1, text.size(), f);
        std::fclose(f);
    }
    const Scene file_size = load_scene(scene_path);
    LoadOptions options;
    options.width = 2560;
    options.height = 1440;
    const Scene requested = load_scene(scene_path, options);
    const Scene big_file = load_scene(big_path);
    std::remove(big_path.c_str());
    EXPECT_EQ(requested.output.width, 2560);
    EXPECT_GT(requested.mesh.triangle_count(), file_size.mesh.triangle_count());
    EXPECT_EQ(requested.mesh.triangle_count(), big_file.mesh.triangle_count());
    ASSERT_EQ(requested.mesh.positions.size(), big_file.mesh.positions.size());
    for (size_t i = 0; i < requested.mesh.positions.size(); ++i) {
        ASSERT_EQ(requested.mesh.positions[i].x, big_file.mesh.positions[i].x) << i;
        ASSERT_EQ(requested.mesh.positions[i].y, big_file.mesh.positions[i].y) << i;
    }
}
