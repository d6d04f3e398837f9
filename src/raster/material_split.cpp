#include "raster/material_split.h"

#include <unordered_map>

#include "shading/surface.h"

namespace senca {

namespace {

template <class T>
std::pair<const void*, size_t> place(const std::vector<T>& array) {
    return {array.data(), array.size()};
}

// Every array of the mesh a split reads, in place or copied.
std::vector<std::pair<const void*, size_t>> places(const Mesh& mesh) {
    return {place(mesh.positions), place(mesh.normals), place(mesh.texcoords),    place(mesh.tangents),
            place(mesh.colors),    place(mesh.indices), place(mesh.material_ids), place(mesh.textured_triangles)};
}

template <class T>
std::span<const T> span_if(bool has, const std::vector<T>& array) {
    return has ? std::span<const T>(array) : std::span<const T>();
}

}  // namespace

bool MaterialVertexSplit::made_of(const Mesh& mesh) const { return source_ == places(mesh); }

MaterialVertexSplit mesh_arrays(const Mesh& mesh) {
    MaterialVertexSplit split;
    split.positions = mesh.positions;
    split.normals = span_if(mesh.has_normals(), mesh.normals);
    split.texcoords = span_if(mesh.has_texcoords(), mesh.texcoords);
    split.tangents = span_if(mesh.has_tangents(), mesh.tangents);
    split.colors = span_if(mesh.has_colors(), mesh.colors);
    split.indices = mesh.indices;
    split.source_ = places(mesh);
    return split;
}

MaterialVertexSplit split_vertices_by_material(const Mesh& mesh) {
    MaterialVertexSplit split = mesh_arrays(mesh);
    // Each vertex's material: its first triangle's.
    split.vertex_material.assign(mesh.vertex_count(), MaterialVertexSplit::kNoMaterial);
    bool shared = false;  // some vertex has triangles of different materials
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        const uint32_t material = mesh.material_ids[t];
        for (int k = 0; k < 3; ++k) {
            uint32_t& first = split.vertex_material[mesh.indices[3 * t + k]];
            if (first == MaterialVertexSplit::kNoMaterial) first = material;
            shared = shared || first != material;
        }
    }
    if (!shared) return split;  // the mesh's arrays as they are
    // Copies, with a copy of a shared vertex for each further material, appended.
    Mesh& copy = split.copy_;
    copy.positions = mesh.positions;
    auto copy_if = [](const auto& from, auto& to) { to.assign(from.begin(), from.end()); };
    copy_if(split.normals, copy.normals);
    copy_if(split.texcoords, copy.texcoords);
    copy_if(split.tangents, copy.tangents);
    copy_if(split.colors, copy.colors);
    copy.indices = mesh.indices;
    std::unordered_map<uint64_t, uint32_t> copies;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        const uint32_t material = mesh.material_ids[t];
        for (int k = 0; k < 3; ++k) {
            uint32_t& v = copy.indices[3 * t + k];
            if (split.vertex_material[v] == material) continue;
            const uint64_t key = (uint64_t(v) << 32) | material;
            auto [it, inserted] = copies.try_emplace(key, uint32_t(copy.positions.size()));
            if (inserted) {
                copy_vertex(copy, v);
                split.vertex_material.push_back(material);
            }
            v = it->second;
        }
    }
    split.positions = copy.positions;
    split.normals = copy.normals;
    split.texcoords = copy.texcoords;
    split.tangents = copy.tangents;
    split.colors = copy.colors;
    split.indices = copy.indices;
    return split;
}

VertexDerivatives mean_position_derivatives(const MaterialVertexSplit& split, const Mesh& mesh) {
    VertexDerivatives d;
    const size_t n = split.vertex_count();
    d.dp_du.assign(n, Vec3{});
    d.dp_dv.assign(n, Vec3{});
    std::vector<int> count(n, 0);
    for (size_t t = 0; t < split.triangle_count(); ++t) {
        if (!mesh.triangle_has_texcoords(t)) continue;
        const uint32_t* tri = &split.indices[3 * t];
        const auto& p = split.positions;
        const auto& tc = split.texcoords;
        Vec3 dp_du, dp_dv;
        position_derivatives(p[tri[0]], p[tri[1]], p[tri[2]], tc[tri[0]], tc[tri[1]], tc[tri[2]], dp_du, dp_dv);
        if (!(length(cross(dp_du, dp_dv)) > 0)) continue;
        for (int k = 0; k < 3; ++k) {
            d.dp_du[tri[k]] += dp_du;
            d.dp_dv[tri[k]] += dp_dv;
            ++count[tri[k]];
        }
    }
    for (size_t v = 0; v < n; ++v)
        if (count[v] > 1) {
            d.dp_du[v] = d.dp_du[v] * (1.0f / float(count[v]));
            d.dp_dv[v] = d.dp_dv[v] * (1.0f / float(count[v]));
        }
    return d;
}

}  // namespace senca
