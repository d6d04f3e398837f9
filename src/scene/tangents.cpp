// Per-vertex tangents: Lengyel's per-triangle solution, angle-weighted, Gram-Schmidt against the normal.
#include "scene/tangents.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/parallel.h"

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

namespace {

// Triangle t's terms: its tangent dp/du, unit bitangent dp/dv and corner angles; false where it
// does not count (no texcoords, zero area, degenerate uv).
bool triangle_terms(const Mesh& mesh, size_t t, Vec3& tangent, Vec3& bitangent, float angles[3]) {
    if (!mesh.triangle_has_texcoords(t)) return false;
    const uint32_t* v = &mesh.indices[3 * t];
    const Vec3 &p0 = mesh.positions[v[0]], &p1 = mesh.positions[v[1]], &p2 = mesh.positions[v[2]];
    const Vec2 &w0 = mesh.texcoords[v[0]], &w1 = mesh.texcoords[v[1]], &w2 = mesh.texcoords[v[2]];
    const Vec3 e1 = p1 - p0, e2 = p2 - p0, e3 = p2 - p1;
    // Zero area: below what rounding of its own edges gives collinear points (as vertex_normals).
    const float longest = std::max({dot(e1, e1), dot(e2, e2), dot(e3, e3)});
    if (!(length(cross(e1, e2)) > 1e-6f * longest)) return false;
    const float du1 = w1.x - w0.x, dv1 = w1.y - w0.y, du2 = w2.x - w0.x, dv2 = w2.y - w0.y;
    // The uv triangle's doubled signed area. Below a millionth of its two products it is
    // cancellation noise: the texcoords are collinear and dp/du is undefined.
    const float r = du1 * dv2 - du2 * dv1;
    if (!(std::fabs(r) > 1e-6f * (std::fabs(du1 * dv2) + std::fabs(du2 * dv1))) || !std::isfinite(r)) return false;
    tangent = (e1 * dv2 - e2 * dv1) * (1.0f / r);
    // Only the bitangent's side of cross(n, t) matters (the sign w), and cross(n, t) is in the
    // normal's plane: no projection needed, one normalisation per triangle.
    bitangent = normalize((e2 * du1 - e1 * du2) * (1.0f / r));
    if (!is_finite(tangent) || !is_finite(bitangent)) return false;
    // The corner angles from the unit edges: acos of their dot products.
    const Vec3 ab = normalize(e1), ac = normalize(e2), bc = normalize(e3);
    angles[0] = std::acos(std::clamp(dot(ab, ac), -1.0f, 1.0f));
    angles[1] = std::acos(std::clamp(-dot(ab, bc), -1.0f, 1.0f));
    angles[2] = std::acos(std::clamp(dot(ac, bc), -1.0f, 1.0f));
    return true;
}

}  // namespace

void compute_tangents(Mesh& mesh) {
    if (!mesh.has_texcoords()) {
        mesh.tangents.clear();
        return;
    }
    if (!mesh.has_normals()) throw std::invalid_argument("tangents: the mesh needs vertex normals first");
    const size_t vertex_count = mesh.vertex_count(), triangle_count = mesh.triangle_count();

    // Each vertex's sums add its corners' terms in triangle order, as one loop over the triangles
    // would, to the bit, on all threads: the triangles in chunks, a vertex whose triangles are all
    // in one chunk summed by that chunk's task, the others (whose triangles are in several chunks:
    // usually the few along the chunks' borders) afterwards on one thread, in triangle order.
    // A few chunks per thread: each border's vertices cost a second look at their triangles.
    const size_t kChunk = std::max<size_t>(size_t(1) << 14, triangle_count / 16 + 1);
    const size_t chunks = (triangle_count + kChunk - 1) / kChunk;
    constexpr uint32_t kNoChunk = UINT32_MAX, kSeveral = UINT32_MAX - 1;
    for (const uint32_t v : mesh.indices)
        if (v >= vertex_count) throw std::invalid_argument("tangents: index " + std::to_string(v) + " out of range");
    // Per vertex the chunk of its triangles, or kSeveral: what each chunk's task finds first, or
    // kSeveral where another task's chunk is found (the same whichever task comes first).
    std::vector<uint32_t> owner(vertex_count, kNoChunk);
    parallel::parallel_for(size_t(0), chunks, [&](size_t c) {
        for (size_t i = 3 * c * kChunk; i < 3 * std::min(triangle_count, (c + 1) * kChunk); ++i) {
            std::atomic_ref<uint32_t> o(owner[mesh.indices[i]]);
            uint32_t seen = o.load(std::memory_order_relaxed);
            while (seen != c && seen != kSeveral &&
                   !o.compare_exchange_weak(seen, seen == kNoChunk ? uint32_t(c) : kSeveral, std::memory_order_relaxed)) {
            }
        }
    });
    std::vector<Vec3> tangent_sum(vertex_count), bitangent_sum(vertex_count);
    // Adds triangle t's terms to those of its vertices that `owner` gives `chunk`.
    auto add = [&](size_t t, uint32_t chunk) {
        Vec3 tangent, bitangent;
        float angles[3];
        if (!triangle_terms(mesh, t, tangent, bitangent, angles)) return;
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = mesh.indices[3 * t + k];
            if (owner[v] != chunk) continue;
            tangent_sum[v] += in_plane(tangent, mesh.normals[v]) * angles[k];
            bitangent_sum[v] += bitangent * angles[k];
        }
    };
    std::vector<std::vector<uint32_t>> with_several(chunks);  // per chunk: its triangles with such vertices
    parallel::parallel_for(size_t(0), chunks, [&](size_t c) {
        for (size_t t = c * kChunk; t < std::min(triangle_count, (c + 1) * kChunk); ++t) {
            const uint32_t* v = &mesh.indices[3 * t];
            if (owner[v[0]] == kSeveral || owner[v[1]] == kSeveral || owner[v[2]] == kSeveral)
                with_several[c].push_back(uint32_t(t));
            add(t, uint32_t(c));
        }
    });
    for (const std::vector<uint32_t>& triangles : with_several)
        for (uint32_t t : triangles) add(t, kSeveral);

    mesh.tangents.resize(vertex_count);
    parallel::parallel_for(tbb::blocked_range<size_t>(0, vertex_count, 1 << 14), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            const Vec3& n = mesh.normals[i];
            const Vec3 t = in_plane(tangent_sum[i], n);
            if (t == Vec3{} || !is_finite(t)) {
                mesh.tangents[i] = orthogonal_tangent(n);
                continue;
            }
            const float w = dot(cross(n, t), bitangent_sum[i]) < 0.0f ? -1.0f : 1.0f;
            mesh.tangents[i] = Vec4(t, w);
        }
    });
}

}  // namespace senca
