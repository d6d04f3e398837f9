// Triangle meshes: what every loader and primitive produces and every renderer consumes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/math.h"

namespace senca {

// An indexed triangle mesh. Vertex i has position positions[i], normal normals[i] (unit
// length, or empty when the mesh has none yet), texture coordinate texcoords[i] and tangent
// tangents[i] (each empty when the mesh has none); a vertex that needs two of any of them (a
// crease, a texture seam) appears twice. Triangle t is indices[3t..3t+2], counter-clockwise
// seen from its front, with material material_ids[t] (an index into Scene::materials).
//
// Texture coordinates follow OBJ: (0, 0) is the bottom-left corner of the image, u runs right
// and v up; they are not wrapped, so values outside [0, 1] repeat or clamp as the map says.
//
// A mesh whose triangles only partly have texture coordinates (an OBJ with faces with and
// without vt, or meshes appended together) keeps texcoords for every vertex, (0, 0) where
// there is none, and says per triangle which are real in textured_triangles; when that list
// is empty every triangle has them. Ask triangle_has_texcoords(t) rather than reading either.
//
// A tangent is (t, w): t the unit tangent along increasing u, orthogonal to the normal, and
// w = +1 or -1 the handedness, so that the bitangent (along increasing v) is w cross(n, t), the
// MikkTSpace convention glTF uses. Tangents exist only with normals; see scene/tangents.h.
//
// A vertex colour colors[i] is a linear RGB colour (PLY's red/green/blue, glTF's COLOR_0, OBJ's
// `v x y z r g b`), or the list is empty when the mesh has none; meshes appended to one with
// colours get white. The colours count only where a material reads them (the vertex-color
// texture node, scene/vertex_colors.h): they multiply its diffuse and ambient reflectance.
struct Mesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<Vec2> texcoords;
    std::vector<Vec4> tangents;
    std::vector<Color> colors;
    std::vector<uint32_t> indices;
    std::vector<uint32_t> material_ids;
    std::vector<uint8_t> textured_triangles;  // per triangle 1 or 0, or empty: all textured

    size_t vertex_count() const { return positions.size(); }
    size_t triangle_count() const { return indices.size() / 3; }
    bool has_normals() const { return !normals.empty() && normals.size() == positions.size(); }
    bool has_texcoords() const { return !texcoords.empty() && texcoords.size() == positions.size(); }
    bool has_tangents() const { return !tangents.empty() && tangents.size() == positions.size(); }
    bool has_colors() const { return !colors.empty() && colors.size() == positions.size(); }
    bool triangle_has_texcoords(size_t t) const {
        return has_texcoords() && (textured_triangles.empty() || textured_triangles[t] != 0);
    }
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

// Appends a copy of vertex v with every attribute it has and returns the copy's index: how a
// vertex is split at a crease or a texture seam.
uint32_t copy_vertex(Mesh& mesh, uint32_t v);

// Applies an affine object-to-world transform: positions by M, normals by the inverse
// transpose of M's linear part (renormalised), so non-uniform scale keeps normals normal, and
// tangents by M's linear part (renormalised; a surface direction, so still orthogonal to the
// normal). A mirroring transform (negative determinant) also reverses the winding so fronts
// stay fronts, and flips the tangents' w, since the bitangent mirrors with the surface while
// cross(n, t) does not. Texture coordinates and colours are unchanged.
void transform_mesh(Mesh& mesh, const Mat4& object_to_world);

// Appends b to a, offsetting b's indices. Normals stay only when both have them. Texture
// coordinates stay when either has them: the other's vertices get (0, 0) and its triangles are
// marked untextured. Tangents stay when the result has normals and either had tangents: the
// other's vertices get an arbitrary unit tangent orthogonal to their normal, with w = +1.
// Colours stay when either has them: the other's vertices get white.
void append_mesh(Mesh& a, const Mesh& b);

}  // namespace senca
