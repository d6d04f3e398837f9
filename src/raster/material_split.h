// A mesh with its vertices split where triangles of different materials meet, so every vertex
// has exactly one material: what a backend that lights or shades per vertex (Gouraud) needs,
// and the layout of a GPU backend's vertex buffers (one attribute array per field, one index
// buffer). Arrays of the scene's own types; nothing of any backend's internals.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/math.h"
#include "scene/mesh.h"

namespace senca {

// The arrays are the mesh's own where the split changes nothing (no vertex is shared by
// triangles of different materials: one material, or parts that share no vertex), so a large
// mesh is not held twice; copies with the split vertices appended otherwise. Either way the
// mesh must outlive the split, unchanged. Moved, not copied (the arrays may be its own).
struct MaterialVertexSplit {
    std::span<const Vec3> positions;
    std::span<const Vec3> normals;     // per vertex, or empty when the mesh has none
    std::span<const Vec2> texcoords;   // per vertex, or empty when the mesh has none
    std::span<const Vec4> tangents;    // per vertex, or empty when the mesh has none
    std::span<const Color> colors;     // per vertex, or empty when the mesh has none
    std::span<const uint32_t> indices;  // three per triangle, the mesh's triangles in the mesh's order
    // The material of each vertex (the mesh's material id), kNoMaterial for a vertex of no triangle.
    std::vector<uint32_t> vertex_material;
    static constexpr uint32_t kNoMaterial = 0xffffffffu;

    MaterialVertexSplit() = default;
    MaterialVertexSplit(MaterialVertexSplit&&) = default;
    MaterialVertexSplit& operator=(MaterialVertexSplit&&) = default;

    size_t vertex_count() const { return positions.size(); }
    size_t triangle_count() const { return indices.size() / 3; }
    // Whether the split was made of mesh's arrays as they are now (where they are, their sizes);
    // an array that moved or changed size means the mesh changed since.
    bool made_of(const Mesh& mesh) const;

private:
    friend MaterialVertexSplit split_vertices_by_material(const Mesh& mesh);
    friend MaterialVertexSplit mesh_arrays(const Mesh& mesh);
    Mesh copy_;  // the split's own arrays, where it splits vertices
    // The mesh's arrays it was made of: (address, size) of each.
    std::vector<std::pair<const void*, size_t>> source_;
};

// The split of a mesh. Triangle t keeps its index, its texture coordinates and its material
// mesh.material_ids[t].
MaterialVertexSplit split_vertices_by_material(const Mesh& mesh);

// The mesh's arrays as they are, unsplit (vertex_material empty): a GPU backend's buffers of a
// mesh it does not light.
MaterialVertexSplit mesh_arrays(const Mesh& mesh);

// Per vertex of the split the mean dP/du, dP/dv of its triangles with texture coordinates (zero
// where none has them): the surface frame in which Gouraud tilts a vertex normal by a normal or
// bump map (equal to each triangle's own on a flat, evenly mapped surface).
struct VertexDerivatives {
    std::vector<Vec3> dp_du, dp_dv;
};
VertexDerivatives mean_position_derivatives(const MaterialVertexSplit& split, const Mesh& mesh);

}  // namespace senca
