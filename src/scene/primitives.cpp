// Built-in primitives: spheres, plane, cube and torus with exact normals (make_teapot is in teapot.cpp).
#include "scene/primitives.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "scene/texcoords.h"

namespace senca {

namespace {

// Indices are 32-bit; refuse sizes that could not be addressed rather than wrap around.
void check_vertex_count(const char* what, double vertices) {
    if (vertices > static_cast<double>(std::numeric_limits<uint32_t>::max()))
        throw std::invalid_argument(std::string(what) + ": too many vertices for 32-bit indices");
}

void add_triangle(Mesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
    mesh.indices.push_back(a);
    mesh.indices.push_back(b);
    mesh.indices.push_back(c);
    mesh.material_ids.push_back(0);
}

uint32_t add_vertex(Mesh& mesh, const Vec3& position, const Vec3& normal, const Vec2& texcoord) {
    mesh.positions.push_back(position);
    mesh.normals.push_back(normal);
    mesh.texcoords.push_back(texcoord);
    return static_cast<uint32_t>(mesh.positions.size() - 1);
}

}  // namespace

Mesh make_icosphere(int subdivisions) {
    if (subdivisions < 0 || subdivisions > 8)
        throw std::invalid_argument("icosphere: subdivisions must be in [0, 8], got " + std::to_string(subdivisions));

    // The icosahedron's 12 vertices are the cyclic permutations of (0, ±1, ±phi); its 20 faces
    // are exactly the triples at mutual distance 2 (the edge length), so they are found, not listed.
    const float phi = (1.0f + std::sqrt(5.0f)) * 0.5f;
    Vec3 corners[12];
    int count = 0;
    for (int axis = 0; axis < 3; ++axis)
        for (float a : {-1.0f, 1.0f})
            for (float b : {-phi, phi}) {
                Vec3 p;
                p[(axis + 1) % 3] = a;
                p[(axis + 2) % 3] = b;
                corners[count++] = p;
            }
    auto adjacent = [&](int i, int j) {
        Vec3 d = corners[i] - corners[j];
        return std::fabs(dot(d, d) - 4.0f) < 1e-3f;
    };

    Mesh mesh;
    for (const Vec3& c : corners) {
        Vec3 p = normalize(c);
        add_vertex(mesh, p, p, {});
    }
    for (int i = 0; i < 12; ++i)
        for (int j = i + 1; j < 12; ++j)
            for (int k = j + 1; k < 12; ++k) {
                if (!adjacent(i, j) || !adjacent(j, k) || !adjacent(i, k)) continue;
                const Vec3 &a = mesh.positions[i], &b = mesh.positions[j], &c = mesh.positions[k];
                // Counter-clockwise seen from outside: the face normal points away from the centre.
                if (dot(cross(b - a, c - a), a + b + c) > 0)
                    add_triangle(mesh, i, j, k);
                else
                    add_triangle(mesh, i, k, j);
            }

    // Each level splits every triangle into four at its edge midpoints, pushed out to the sphere;
    // a midpoint is shared by the two triangles on its edge (keyed by the edge's vertex pair).
    for (int level = 0; level < subdivisions; ++level) {
        std::unordered_map<uint64_t, uint32_t> midpoints;
        midpoints.reserve(mesh.indices.size());
        auto midpoint = [&](uint32_t a, uint32_t b) {
            uint64_t key = (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
            auto [it, inserted] = midpoints.try_emplace(key, 0);
            if (inserted) {
                Vec3 p = normalize(mesh.positions[a] + mesh.positions[b]);
                it->second = add_vertex(mesh, p, p, {});
            }
            return it->second;
        };
        std::vector<uint32_t> old = std::move(mesh.indices);
        mesh.indices.clear();
        mesh.indices.reserve(old.size() * 4);
        mesh.material_ids.clear();
        for (size_t t = 0; t < old.size(); t += 3) {
            uint32_t a = old[t], b = old[t + 1], c = old[t + 2];
            uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            add_triangle(mesh, a, ab, ca);
            add_triangle(mesh, ab, b, bc);
            add_triangle(mesh, ca, bc, c);
            add_triangle(mesh, ab, bc, ca);
        }
    }
    // The sphere's longitude and latitude (spherical_texcoord about +y), with the seam and the two
    // pole vertices (from level 1 on) split as the projection does for any mesh.
    Bounds unit;
    unit.add(Vec3(-1.0f));
    unit.add(Vec3(1.0f));
    project_texcoords(mesh, TexcoordProjection::Spherical, 1, unit);
    return mesh;
}

Mesh make_uv_sphere(int segments, int rings) {
    if (segments < 3) throw std::invalid_argument("uv sphere: segments must be >= 3, got " + std::to_string(segments));
    if (rings < 2) throw std::invalid_argument("uv sphere: rings must be >= 2, got " + std::to_string(rings));
    check_vertex_count("uv sphere", 2.0 * segments + static_cast<double>(segments + 1) * (rings - 1));

    // Polar angle theta from +y, azimuth phi about y: p = (sin theta cos phi, cos theta, sin theta sin phi).
    // Texcoords are spherical_texcoord's longitude and latitude: u = 1 - phi / (2 pi) (phi runs
    // clockwise seen from above, u the other way), v = 1 - theta / pi. Column s = segments repeats
    // column 0 at u = 0 (column 0 has u = 1): the seam. Each pole has a vertex per triangle, at the
    // middle of the triangle's u range, since longitude means nothing there.
    Mesh mesh;
    auto texcoord = [&](double s, int k) {
        return Vec2{static_cast<float>(1.0 - s / segments), static_cast<float>(1.0 - static_cast<double>(k) / rings)};
    };
    for (int s = 0; s < segments; ++s) add_vertex(mesh, {0, 1, 0}, {0, 1, 0}, texcoord(s + 0.5, 0));
    for (int k = 1; k < rings; ++k) {
        double theta = std::numbers::pi * k / rings;
        for (int s = 0; s <= segments; ++s) {
            double phi = 2.0 * std::numbers::pi * (s % segments) / segments;
            Vec3 p = normalize(Vec3(static_cast<float>(std::sin(theta) * std::cos(phi)), static_cast<float>(std::cos(theta)),
                                    static_cast<float>(std::sin(theta) * std::sin(phi))));
            add_vertex(mesh, p, p, texcoord(s, k));
        }
    }
    const uint32_t south = static_cast<uint32_t>(mesh.positions.size());
    for (int s = 0; s < segments; ++s) add_vertex(mesh, {0, -1, 0}, {0, -1, 0}, texcoord(s + 0.5, rings));
    auto ring_vertex = [&](int k, int s) { return static_cast<uint32_t>(segments + (k - 1) * (segments + 1) + s); };

    // With this parametrisation d/dphi x d/dtheta points outward, so a quad (k, s) -> (k, s+1) -> (k+1, s)
    // is counter-clockwise from outside.
    for (int s = 0; s < segments; ++s) add_triangle(mesh, static_cast<uint32_t>(s), ring_vertex(1, s + 1), ring_vertex(1, s));
    for (int k = 1; k + 1 < rings; ++k)
        for (int s = 0; s < segments; ++s) {
            uint32_t a = ring_vertex(k, s), b = ring_vertex(k, s + 1);
            uint32_t c = ring_vertex(k + 1, s), d = ring_vertex(k + 1, s + 1);
            add_triangle(mesh, a, b, c);
            add_triangle(mesh, b, d, c);
        }
    for (int s = 0; s < segments; ++s)
        add_triangle(mesh, south + static_cast<uint32_t>(s), ring_vertex(rings - 1, s), ring_vertex(rings - 1, s + 1));
    return mesh;
}

Mesh make_plane(int divisions) {
    if (divisions < 1) throw std::invalid_argument("plane: divisions must be >= 1, got " + std::to_string(divisions));
    check_vertex_count("plane", (divisions + 1.0) * (divisions + 1.0));

    Mesh mesh;
    const int n = divisions;
    // Vertex (i, j) at x = -1 + 2i/n, z = -1 + 2j/n; computed from the integers so the edges land exactly on ±1.
    // Texcoords (i / n, 1 - j / n): [0, 1]^2 across the plane, u along +x and v along -z, so seen from
    // above with -z away from the viewer an image lies upright.
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
            add_vertex(mesh, {static_cast<float>(2.0 * i / n - 1.0), 0.0f, static_cast<float>(2.0 * j / n - 1.0)}, {0, 1, 0},
                       {static_cast<float>(i) / n, static_cast<float>(n - j) / n});
    auto at = [&](int i, int j) { return static_cast<uint32_t>(i * (n + 1) + j); };
    // z cross x = +y, so going +z before +x is counter-clockwise seen from +y.
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            add_triangle(mesh, at(i, j), at(i, j + 1), at(i + 1, j + 1));
            add_triangle(mesh, at(i, j), at(i + 1, j + 1), at(i + 1, j));
        }
    return mesh;
}

Mesh make_cube() {
    // Per face: outward normal n and tangents t1, t2 with t1 x t2 = n, so corners n -t1 -t2, n +t1 -t2,
    // n +t1 +t2, n -t1 +t2 run counter-clockwise seen from outside. Each face has texcoords [0, 1]^2
    // with u along t1 and v along t2: the four sides have v up (+y) and u to the right seen from
    // outside; the top has v along -z and the bottom v along +z, as if folded over from the front.
    struct Face {
        Vec3 n, t1, t2;
    };
    const Face faces[6] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    };
    Mesh mesh;
    for (const Face& f : faces) {
        uint32_t a = add_vertex(mesh, f.n - f.t1 - f.t2, f.n, {0, 0});
        uint32_t b = add_vertex(mesh, f.n + f.t1 - f.t2, f.n, {1, 0});
        uint32_t c = add_vertex(mesh, f.n + f.t1 + f.t2, f.n, {1, 1});
        uint32_t d = add_vertex(mesh, f.n - f.t1 + f.t2, f.n, {0, 1});
        add_triangle(mesh, a, b, c);
        add_triangle(mesh, a, c, d);
    }
    return mesh;
}

Mesh make_torus(float major, float minor, int segments, int sides) {
    if (!std::isfinite(major) || !std::isfinite(minor) || !(minor > 0.0f) || !(minor < major))
        throw std::invalid_argument("torus: need 0 < minor < major, got major " + std::to_string(major) + ", minor " +
                                    std::to_string(minor));
    if (segments < 3) throw std::invalid_argument("torus: segments must be >= 3, got " + std::to_string(segments));
    if (sides < 3) throw std::invalid_argument("torus: sides must be >= 3, got " + std::to_string(sides));
    check_vertex_count("torus", (segments + 1.0) * (sides + 1.0));

    // Ring direction c(u) = (cos u, 0, -sin u); the tube's outward normal n = cos v c(u) + sin v y,
    // position = major c(u) + minor n. Then dp/du x dp/dv = +n (outward) at u = v = 0 and everywhere.
    // Texcoords (u / 2 pi, v / 2 pi): around the ring and around the tube, from the outer equator
    // over the top; row i = segments and column j = sides repeat the first at texcoord 1 (the seams).
    Mesh mesh;
    for (int i = 0; i <= segments; ++i) {
        double u = 2.0 * std::numbers::pi * (i % segments) / segments;
        for (int j = 0; j <= sides; ++j) {
            double v = 2.0 * std::numbers::pi * (j % sides) / sides;
            double cx = std::cos(u), cz = -std::sin(u);
            Vec3 n(static_cast<float>(std::cos(v) * cx), static_cast<float>(std::sin(v)), static_cast<float>(std::cos(v) * cz));
            Vec3 p(static_cast<float>((major + minor * std::cos(v)) * cx), static_cast<float>(minor * std::sin(v)),
                   static_cast<float>((major + minor * std::cos(v)) * cz));
            add_vertex(mesh, p, normalize(n), {static_cast<float>(i) / segments, static_cast<float>(j) / sides});
        }
    }
    auto at = [&](int i, int j) { return static_cast<uint32_t>(i * (sides + 1) + j); };
    for (int i = 0; i < segments; ++i)
        for (int j = 0; j < sides; ++j) {
            add_triangle(mesh, at(i, j), at(i + 1, j), at(i + 1, j + 1));
            add_triangle(mesh, at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    return mesh;
}

}  // namespace senca
