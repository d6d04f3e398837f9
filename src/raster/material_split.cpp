#include "raster/material_split.h"

#include <unordered_map>

#include "shading/surface.h"

namespace senca {

MaterialVertexSplit split_vertices_by_material(const Mesh& mesh) {
    MaterialVertexSplit split;
    split.positions = mesh.positions;
    split.normals = mesh.normals;
    split.texcoords = mesh.has_texcoords() ? mesh.texcoords : std::vector<Vec2>(mesh.vertex_count());
    if (mesh.has_tangents()) split.tangents = mesh.tangents;
    if (mesh.has_colors()) split.colors = mesh.colors;
    split.indices = mesh.indices;
    split.vertex_material.assign(mesh.vertex_count(), MaterialVertexSplit::kNoMaterial);
    // Split vertices shared by triangles of different materials.
    std::unordered_map<uint64_t, uint32_t> copies;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        uint32_t material = mesh.material_ids[t];
        for (int k = 0; k < 3; ++k) {
            uint32_t& v = split.indices[3 * t + k];
            if (split.vertex_material[v] == MaterialVertexSplit::kNoMaterial) split.vertex_material[v] = material;
            if (split.vertex_material[v] == material) continue;
            uint64_t key = (uint64_t(v) << 32) | material;
            auto [it, inserted] = copies.try_emplace(key, uint32_t(split.positions.size()));
            if (inserted) {
                split.positions.push_back(split.positions[v]);
                split.normals.push_back(split.normals[v]);
                split.texcoords.push_back(split.texcoords[v]);
                if (!split.tangents.empty()) split.tangents.push_back(split.tangents[v]);
                if (!split.colors.empty()) split.colors.push_back(split.colors[v]);
                split.vertex_material.push_back(material);
            }
            v = it->second;
        }
    }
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
