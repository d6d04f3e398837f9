#include "scene/mesh.h"

namespace senca {

Bounds mesh_bounds(const Mesh& mesh) {
    Bounds b;
    for (const Vec3& p : mesh.positions) b.add(p);
    return b;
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
    if (det < 0)
        for (size_t t = 0; t < mesh.triangle_count(); ++t) std::swap(mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]);
}

void append_mesh(Mesh& a, const Mesh& b) {
    uint32_t offset = static_cast<uint32_t>(a.positions.size());
    bool normals = (a.positions.empty() || a.has_normals()) && b.has_normals();
    if (!normals) a.normals.clear();
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    if (normals) a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
    for (uint32_t i : b.indices) a.indices.push_back(i + offset);
    a.material_ids.insert(a.material_ids.end(), b.material_ids.begin(), b.material_ids.end());
}

}  // namespace senca
