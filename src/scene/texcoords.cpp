// Planar, spherical and cylindrical texture coordinates, with the seam and poles of the wrapping ones repaired.
#include "scene/texcoords.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace senca {

namespace {

// Below this fraction of its distance from the centre a point counts as on the axis: its
// longitude is rounding noise there (float positions carry ~1e-7 relative error).
constexpr float kPoleFraction = 1e-5f;

float wrap_unit(float u) {
    u -= std::floor(u);
    return u >= 1.0f ? 0.0f : u;  // floor of a value just below an integer can round up to 1
}

// Longitude about the frame's axis in [0, 1).
float longitude(const Vec3& d, const ProjectionFrame& f) {
    return wrap_unit(std::atan2(dot(d, cross(f.axis, f.zero)), dot(d, f.zero)) / (2.0f * kPi));
}

bool on_axis(const Vec3& d, const ProjectionFrame& f) {
    Vec3 across = d - f.axis * dot(d, f.axis);
    return !(length(across) > kPoleFraction * length(d));
}

}  // namespace

ProjectionFrame projection_frame(int axis) {
    switch (axis) {
        case 0: return {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}, {0, 1, 0}};
        case 1: return {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}, {1, 0, 0}};
        case 2: return {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}};
        default: throw std::invalid_argument("texcoords: axis must be 0, 1 or 2, got " + std::to_string(axis));
    }
}

Vec2 spherical_texcoord(const Vec3& d, int axis) {
    ProjectionFrame f = projection_frame(axis);
    float len = length(d);
    if (!(len > 0.0f)) return {0.0f, 0.5f};  // the centre itself: any value will do
    float cos_polar = std::clamp(dot(d, f.axis) / len, -1.0f, 1.0f);
    return {longitude(d, f), 1.0f - std::acos(cos_polar) / kPi};
}

void project_texcoords(Mesh& mesh, TexcoordProjection projection, int axis, const Bounds& bounds) {
    const ProjectionFrame f = projection_frame(axis);
    const Vec3 centre = bounds.empty() ? Vec3{} : bounds.center();
    const Vec3 extent = bounds.empty() ? Vec3{} : bounds.extent();
    mesh.texcoords.resize(mesh.vertex_count());
    mesh.textured_triangles.clear();
    mesh.tangents.clear();  // they belonged to the old texcoords

    if (projection == TexcoordProjection::Planar) {
        // The extents across the axis, along right and up (both are coordinate axes up to sign).
        float across = std::max(std::fabs(dot(extent, f.right)), std::fabs(dot(extent, f.up)));
        float scale = across > 0.0f && std::isfinite(across) ? 1.0f / across : 1.0f;
        for (size_t i = 0; i < mesh.vertex_count(); ++i) {
            Vec3 d = mesh.positions[i] - centre;
            mesh.texcoords[i] = {0.5f + dot(d, f.right) * scale, 0.5f + dot(d, f.up) * scale};
        }
        return;
    }

    std::vector<bool> pole(mesh.vertex_count(), false);
    const float height = std::fabs(dot(extent, f.axis));
    const float bottom = dot(centre, f.axis) - 0.5f * height;
    for (size_t i = 0; i < mesh.vertex_count(); ++i) {
        Vec3 d = mesh.positions[i] - centre;
        if (projection == TexcoordProjection::Spherical) {
            mesh.texcoords[i] = spherical_texcoord(d, axis);
            pole[i] = on_axis(d, f);
        } else {
            float v = height > 0.0f ? (dot(mesh.positions[i], f.axis) - bottom) / height : 0.5f;
            // The cylinder's axis runs through the centre; distance along it does not make a pole.
            Vec3 radial = d - f.axis * dot(d, f.axis);
            pole[i] = !(length(radial) > kPoleFraction * std::max(length(d), 1e-30f));
            mesh.texcoords[i] = {pole[i] ? 0.0f : longitude(d, f), v};
        }
    }
    fix_texcoord_seam(mesh, pole);
}

void scale_texcoords(Mesh& mesh, float scale_u, float scale_v) {
    for (Vec2& t : mesh.texcoords) t = {t.x * scale_u, t.y * scale_v};
}

void fix_texcoord_seam(Mesh& mesh, const std::vector<bool>& is_pole) {
    const size_t vertex_count = mesh.vertex_count();
    if (!mesh.has_texcoords() || is_pole.size() != vertex_count)
        throw std::invalid_argument("texcoord seam: needs texcoords and a pole flag per vertex");

    // Each vertex keeps its index for the first u a corner asks of it; a corner wanting another u
    // gets a copy, shared by every corner wanting that same u (keyed by the vertex and u's bits).
    std::vector<bool> claimed(vertex_count, false);
    std::vector<float> original_u(vertex_count);  // claiming a vertex may change its u; corners read this
    for (size_t v = 0; v < vertex_count; ++v) original_u[v] = mesh.texcoords[v].x;
    std::unordered_map<uint64_t, uint32_t> copies;
    auto vertex_with_u = [&](uint32_t v, float u) -> uint32_t {
        if (!claimed[v]) {
            claimed[v] = true;
            mesh.texcoords[v].x = u;
            return v;
        }
        if (mesh.texcoords[v].x == u) return v;
        uint32_t bits;
        std::memcpy(&bits, &u, sizeof bits);
        uint64_t key = (static_cast<uint64_t>(v) << 32) | bits;
        auto it = copies.find(key);
        if (it != copies.end()) return it->second;
        uint32_t copy = copy_vertex(mesh, v);
        mesh.texcoords[copy].x = u;
        copies.emplace(key, copy);
        return copy;
    };

    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        uint32_t* corner = &mesh.indices[3 * t];
        // The wanted u of every corner, from the vertex's u as projected.
        float u[3];
        bool pole[3];
        float lo = 2.0f, hi = -1.0f;
        for (int k = 0; k < 3; ++k) {
            pole[k] = is_pole[corner[k]];
            u[k] = original_u[corner[k]];
            if (!pole[k]) lo = std::min(lo, u[k]), hi = std::max(hi, u[k]);
        }
        int others = 0;
        float sum = 0.0f;
        for (int k = 0; k < 3; ++k) {
            if (pole[k]) continue;
            if (hi - lo > 0.5f && u[k] < 0.5f) u[k] += 1.0f;  // across the seam: continue past u = 1
            sum += u[k];
            ++others;
        }
        for (int k = 0; k < 3; ++k)
            if (pole[k]) u[k] = others > 0 ? sum / others : 0.5f;
        for (int k = 0; k < 3; ++k) corner[k] = vertex_with_u(corner[k], u[k]);
    }
}

}  // namespace senca
