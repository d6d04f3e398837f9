// A mesh with its vertices split where triangles of different materials meet, so every vertex
// has exactly one material: what a backend that lights or shades per vertex (Gouraud) needs,
// and the layout of a GPU backend's vertex buffers (one attribute array per field, one index
// buffer). Plain arrays of the scene's own types; nothing of any backend's internals.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"
#include "scene/mesh.h"

namespace senca {

struct MaterialVertexSplit {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<Vec2> texcoords;  // per vertex; (0, 0) where the mesh has none
    std::vector<Vec4> tangents;   // per vertex, or empty when the mesh has none
    std::vector<Color> colors;    // per vertex, or empty when the mesh has none
    // The material of each vertex (the mesh's material id), kNoMaterial for a vertex of no triangle.
    std::vector<uint32_t> vertex_material;
    std::vector<uint32_t> indices;  // three per triangle, the mesh's triangles in the mesh's order
    static constexpr uint32_t kNoMaterial = 0xffffffffu;

    size_t vertex_count() const { return positions.size(); }
    size_t triangle_count() const { return indices.size() / 3; }
};

// The split of a mesh (it needs vertex normals). Triangle t keeps its index, its texture
// coordinates and its material mesh.material_ids[t].
MaterialVertexSplit split_vertices_by_material(const Mesh& mesh);

// Per vertex of the split the mean dP/du, dP/dv of its triangles with texture coordinates (zero
// where none has them): the surface frame in which Gouraud tilts a vertex normal by a normal or
// bump map (equal to each triangle's own on a flat, evenly mapped surface).
struct VertexDerivatives {
    std::vector<Vec3> dp_du, dp_dv;
};
VertexDerivatives mean_position_derivatives(const MaterialVertexSplit& split, const Mesh& mesh);

}  // namespace senca
