// Triangle meshes: what every loader and primitive produces and every renderer consumes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace senca {

// An indexed triangle mesh. Vertex i has position positions[i] and normal normals[i]
// (unit length, or empty when the mesh has none yet); a vertex that needs two normals
// (a crease) appears twice. Triangle t is indices[3t..3t+2], counter-clockwise seen from
// its front, with material material_ids[t] (an index into Scene::materials).
struct Mesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<uint32_t> indices;
    std::vector<uint32_t> material_ids;

    size_t vertex_count() const { return positions.size(); }
    size_t triangle_count() const { return indices.size() / 3; }
    bool has_normals() const { return !normals.empty() && normals.size() == positions.size(); }
};

// Axis-aligned bounding box; empty until a point is added.
struct Bounds {
    Vec3 lo{1e30f}, hi{-1e30f};
    bool empty() const { return lo.x > hi.x; }
    void add(const Vec3& p) { lo = min(lo, p); hi = max(hi, p); }
    Vec3 center() const { return (lo + hi) * 0.5f; }
    Vec3 extent() const { return hi - lo; }
};

Bounds mesh_bounds(const Mesh& mesh);

// Applies an affine object-to-world transform: positions by M, normals by the inverse
// transpose of M's linear part (renormalised), so non-uniform scale keeps normals normal.
// A mirroring transform (negative determinant) also reverses the winding so fronts stay fronts.
void transform_mesh(Mesh& mesh, const Mat4& object_to_world);

// Appends b to a, offsetting b's indices.
void append_mesh(Mesh& a, const Mesh& b);

}  // namespace senca
