#include "scene/mesh.h"

#include <algorithm>

#include "scene/tangents.h"

namespace senca {

Bounds mesh_bounds(const Mesh& mesh) {
    Bounds b;
    for (const Vec3& p : mesh.positions) b.add(p);
    return b;
}

uint32_t copy_vertex(Mesh& mesh, uint32_t v) {
    const uint32_t copy = static_cast<uint32_t>(mesh.positions.size());
    // Attributes are checked before the positions grow, since has_*() compares sizes.
    const bool normals = mesh.has_normals(), texcoords = mesh.has_texcoords(), tangents = mesh.has_tangents();
    const bool colors = mesh.has_colors();
    mesh.positions.push_back(mesh.positions[v]);
    if (colors) mesh.colors.push_back(mesh.colors[v]);
    if (normals) mesh.normals.push_back(mesh.normals[v]);
    if (texcoords) mesh.texcoords.push_back(mesh.texcoords[v]);
    if (tangents) mesh.tangents.push_back(mesh.tangents[v]);
    return copy;
}

void transform_mesh(Mesh& mesh, const Mat4& object_to_world) {
    for (Vec3& p : mesh.positions) p = transform_point(object_to_world, p);
    Mat4 inverse;
    if (!object_to_world.inverse(inverse)) return;  // callers reject singular transforms first
    Mat4 normal_matrix = inverse.transposed();
    for (Vec3& n : mesh.normals) n = normalize(transform_vector(normal_matrix, n));
    const auto& m = object_to_world.m;
    float det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    // A tangent is a difference of surface points, so it maps by M itself; (M^-T n) . (M t) = n . t
    // keeps it orthogonal to the normal. cross(M^-T n, M t) has the sign of det(M) relative to M b,
    // so the handedness w flips under a mirror.
    const float handedness = det < 0 ? -1.0f : 1.0f;
    for (Vec4& t : mesh.tangents) t = Vec4(normalize(transform_vector(object_to_world, t.xyz())), t.w * handedness);
    if (det < 0)
        for (size_t t = 0; t < mesh.triangle_count(); ++t) std::swap(mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]);
}

void append_mesh(Mesh& a, const Mesh& b) {
    const uint32_t offset = static_cast<uint32_t>(a.positions.size());
    const bool normals = (a.positions.empty() || a.has_normals()) && b.has_normals();
    const bool a_uv = a.has_texcoords(), b_uv = b.has_texcoords();
    const bool texcoords = a_uv || b_uv;
    const bool tangents = normals && (a.has_tangents() || b.has_tangents());

    // Per-triangle texcoord flags, kept only while some triangle lacks texcoords.
    if (texcoords) {
        auto flags_of = [](const Mesh& m, bool has_uv) {
            if (has_uv && !m.textured_triangles.empty()) return m.textured_triangles;
            return std::vector<uint8_t>(m.triangle_count(), has_uv ? 1 : 0);
        };
        std::vector<uint8_t> flags = flags_of(a, a_uv);
        std::vector<uint8_t> more = flags_of(b, b_uv);
        flags.insert(flags.end(), more.begin(), more.end());
        if (std::find(flags.begin(), flags.end(), uint8_t{0}) == flags.end()) flags.clear();
        a.textured_triangles = std::move(flags);
    } else {
        a.textured_triangles.clear();
    }

    if (texcoords) {
        if (!a_uv) a.texcoords.assign(a.positions.size(), Vec2{});
        if (b_uv) a.texcoords.insert(a.texcoords.end(), b.texcoords.begin(), b.texcoords.end());
        else a.texcoords.resize(a.texcoords.size() + b.positions.size(), Vec2{});
    } else {
        a.texcoords.clear();
    }

    if (tangents) {
        auto fill = [](std::vector<Vec4>& out, const Mesh& m) {
            if (m.has_tangents()) out.insert(out.end(), m.tangents.begin(), m.tangents.end());
            else
                for (const Vec3& n : m.normals) out.push_back(orthogonal_tangent(n));
        };
        std::vector<Vec4> joined;
        joined.reserve(a.positions.size() + b.positions.size());
        fill(joined, a);
        fill(joined, b);
        a.tangents = std::move(joined);
    } else {
        a.tangents.clear();
    }

    if (a.has_colors() || b.has_colors()) {
        if (!a.has_colors()) a.colors.assign(a.positions.size(), Color(1.0f));
        if (b.has_colors()) a.colors.insert(a.colors.end(), b.colors.begin(), b.colors.end());
        else a.colors.resize(a.colors.size() + b.positions.size(), Color(1.0f));
    } else {
        a.colors.clear();
    }
    if (!normals) a.normals.clear();
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    if (normals) a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
    for (uint32_t i : b.indices) a.indices.push_back(i + offset);
    a.material_ids.insert(a.material_ids.end(), b.material_ids.begin(), b.material_ids.end());
}

}  // namespace senca
