// Per-vertex tangents: Lengyel's per-triangle solution, angle-weighted, Gram-Schmidt against the normal.
#include "scene/tangents.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace senca {

namespace {

// v without its component along the unit normal n, normalised (zero if v is along n).
Vec3 in_plane(const Vec3& v, const Vec3& n) { return normalize(v - n * dot(n, v)); }

}  // namespace

Vec4 orthogonal_tangent(const Vec3& n) {
    // The axis with the smallest |n| component is at least 54.7 degrees from n.
    Vec3 axis = std::fabs(n.x) <= std::fabs(n.y) && std::fabs(n.x) <= std::fabs(n.z) ? Vec3(1, 0, 0)
                : std::fabs(n.y) <= std::fabs(n.z)                                 ? Vec3(0, 1, 0)
                                                                                   : Vec3(0, 0, 1);
    Vec3 t = in_plane(axis, n);
    if (t == Vec3{}) t = Vec3(1, 0, 0);  // n is zero: any unit vector keeps the contract
    return Vec4(t, 1.0f);
}

void compute_tangents(Mesh& mesh) {
    if (!mesh.has_texcoords()) {
        mesh.tangents.clear();
        return;
    }
    if (!mesh.has_normals()) throw std::invalid_argument("tangents: the mesh needs vertex normals first");
    const size_t vertex_count = mesh.vertex_count();
    for (uint32_t i : mesh.indices)
        if (i >= vertex_count) throw std::invalid_argument("tangents: index " + std::to_string(i) + " out of range");

    std::vector<Vec3> tangent_sum(vertex_count), bitangent_sum(vertex_count);
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        if (!mesh.triangle_has_texcoords(t)) continue;
        const uint32_t v[3] = {mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]};
        const Vec3 &p0 = mesh.positions[v[0]], &p1 = mesh.positions[v[1]], &p2 = mesh.positions[v[2]];
        const Vec2 &w0 = mesh.texcoords[v[0]], &w1 = mesh.texcoords[v[1]], &w2 = mesh.texcoords[v[2]];
        const Vec3 e1 = p1 - p0, e2 = p2 - p0, e3 = p2 - p1;
        // Zero area: below what rounding of its own edges gives collinear points (as vertex_normals).
        const float longest = std::max({dot(e1, e1), dot(e2, e2), dot(e3, e3)});
        if (!(length(cross(e1, e2)) > 1e-6f * longest)) continue;
        const float du1 = w1.x - w0.x, dv1 = w1.y - w0.y, du2 = w2.x - w0.x, dv2 = w2.y - w0.y;
        // The uv triangle's doubled signed area. Below a millionth of its two products it is
        // cancellation noise: the texcoords are collinear and dp/du is undefined.
        const float r = du1 * dv2 - du2 * dv1;
        if (!(std::fabs(r) > 1e-6f * (std::fabs(du1 * dv2) + std::fabs(du2 * dv1))) || !std::isfinite(r)) continue;
        const Vec3 tangent = (e1 * dv2 - e2 * dv1) * (1.0f / r);
        // Only the bitangent's side of cross(n, t) matters (the sign w), and cross(n, t) is in the
        // normal's plane: no projection needed, one normalisation per triangle.
        const Vec3 bitangent = normalize((e2 * du1 - e1 * du2) * (1.0f / r));
        if (!is_finite(tangent) || !is_finite(bitangent)) continue;
        // The corner angles from the unit edges: acos of their dot products.
        const Vec3 ab = normalize(e1), ac = normalize(e2), bc = normalize(e3);
        const float angles[3] = {std::acos(std::clamp(dot(ab, ac), -1.0f, 1.0f)),
                                 std::acos(std::clamp(-dot(ab, bc), -1.0f, 1.0f)),
                                 std::acos(std::clamp(dot(ac, bc), -1.0f, 1.0f))};
        for (int k = 0; k < 3; ++k) {
            tangent_sum[v[k]] += in_plane(tangent, mesh.normals[v[k]]) * angles[k];
            bitangent_sum[v[k]] += bitangent * angles[k];
        }
    }

    mesh.tangents.resize(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i) {
        const Vec3& n = mesh.normals[i];
        const Vec3 t = in_plane(tangent_sum[i], n);
        if (t == Vec3{} || !is_finite(t)) {
            mesh.tangents[i] = orthogonal_tangent(n);
            continue;
        }
        const float w = dot(cross(n, t), bitangent_sum[i]) < 0.0f ? -1.0f : 1.0f;
        mesh.tangents[i] = Vec4(t, w);
    }
}

}  // namespace senca
