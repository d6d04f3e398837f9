// Vertex normals as weighted averages of face normals, with welding by position and crease splitting.
#include "scene/vertex_normals.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace senca {

namespace {

struct Edges {
    Vec3 ab, ac, bc;
};

Edges edges(const Mesh& mesh, size_t t) {
    const Vec3& a = mesh.positions[mesh.indices[3 * t]];
    const Vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
    const Vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
    return {b - a, c - a, c - b};
}

// Twice the triangle's area along its normal, or zero when the triangle is degenerate: its cross
// product is below what float rounding of its own edges can produce (|e1 x e2| <= ~1e-7 |e1| |e2|
// for collinear points), so the direction would be noise. 1e-6 of the longest edge squared leaves a
// margin; a real triangle that thin (altitude under a millionth of its length) has no usable normal.
Vec3 area_vector(const Edges& e) {
    Vec3 n = cross(e.ab, e.ac);
    float longest = std::max({dot(e.ab, e.ab), dot(e.ac, e.ac), dot(e.bc, e.bc)});
    float len = length(n);
    if (!(len > 1e-6f * longest) || !std::isfinite(len)) return Vec3{};
    return n;
}

// Angle between two edge vectors; atan2 of |cross| and dot stays accurate near 0 and pi.
float angle_between(const Vec3& a, const Vec3& b) { return std::atan2(length(cross(a, b)), dot(a, b)); }

// Sort key for "equal position": the coordinate bits, with -0 folded into +0 (they compare equal)
// and every NaN folded into one pattern so the ordering stays strict.
struct PositionKey {
    uint32_t bits[3];
    bool operator<(const PositionKey& o) const { return std::lexicographical_compare(bits, bits + 3, o.bits, o.bits + 3); }
    bool operator==(const PositionKey& o) const { return std::equal(bits, bits + 3, o.bits); }
};

PositionKey position_key(const Vec3& p) {
    PositionKey k;
    for (int i = 0; i < 3; ++i) {
        float c = p[i];
        if (c == 0.0f) c = 0.0f;
        if (std::isnan(c)) c = std::numeric_limits<float>::quiet_NaN();
        std::memcpy(&k.bits[i], &c, sizeof c);
    }
    return k;
}

}  // namespace

Vec3 face_normal(const Mesh& mesh, size_t t) { return normalize(area_vector(edges(mesh, t))); }

void compute_vertex_normals(Mesh& mesh, NormalWeighting weighting, float crease_degrees) {
    if (std::isnan(crease_degrees) || crease_degrees < 0.0f)
        throw std::invalid_argument("vertex normals: crease angle must be >= 0 degrees, got " + std::to_string(crease_degrees));
    const size_t vertex_count = mesh.positions.size();
    const size_t triangle_count = mesh.triangle_count();
    for (uint32_t i : mesh.indices)
        if (i >= vertex_count) throw std::invalid_argument("vertex normals: index " + std::to_string(i) + " out of range");

    // Inclusive threshold with a little slack, so that faces exactly crease_degrees apart (a cube's
    // 90 degrees with crease 90) and coplanar faces with crease 0 join despite rounding.
    const bool smooth_all = crease_degrees >= 180.0f;
    const float min_cos = std::cos(radians(std::min(crease_degrees, 180.0f))) - 1e-5f;

    // Face normals, and each corner's weight: 1, the face's doubled area (the length of the
    // unnormalised cross product), or the face's angle at that corner (Thuermer and Wuethrich 1998).
    std::vector<Vec3> normal(triangle_count);
    std::vector<float> weight(3 * triangle_count, 0.0f);
    std::vector<bool> usable(3 * triangle_count, false);  // per corner: its face is not degenerate
    for (size_t t = 0; t < triangle_count; ++t) {
        Edges e = edges(mesh, t);
        Vec3 area = area_vector(e);
        normal[t] = normalize(area);
        if (normal[t] == Vec3{}) continue;  // degenerate: contributes nothing
        for (int k = 0; k < 3; ++k) {
            usable[3 * t + k] = true;
            switch (weighting) {
                case NormalWeighting::Uniform: weight[3 * t + k] = 1.0f; break;
                case NormalWeighting::Area: weight[3 * t + k] = length(area); break;
                case NormalWeighting::Angle: {
                    float angle = k == 0 ? angle_between(e.ab, e.ac) : k == 1 ? angle_between(-e.ab, e.bc) : angle_between(e.ac, e.bc);
                    weight[3 * t + k] = angle;
                    break;
                }
            }
        }
    }

    // Vertices at equal positions form one group; list each group's usable corners (CSR layout).
    std::vector<uint32_t> group(vertex_count);
    size_t group_count = 0;
    {
        std::vector<PositionKey> keys(vertex_count);
        for (size_t v = 0; v < vertex_count; ++v) keys[v] = position_key(mesh.positions[v]);
        std::vector<uint32_t> order(vertex_count);
        std::iota(order.begin(), order.end(), 0u);
        std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
        for (size_t r = 0; r < vertex_count; ++r) {
            if (r > 0 && !(keys[order[r]] == keys[order[r - 1]])) ++group_count;
            group[order[r]] = static_cast<uint32_t>(group_count);
        }
        if (vertex_count > 0) ++group_count;
    }
    std::vector<uint32_t> group_start(group_count + 1, 0);
    for (size_t c = 0; c < 3 * triangle_count; ++c)
        if (usable[c]) ++group_start[group[mesh.indices[c]] + 1];
    std::partial_sum(group_start.begin(), group_start.end(), group_start.begin());
    std::vector<uint32_t> group_corners(group_start.back());
    {
        std::vector<uint32_t> fill(group_start.begin(), group_start.end() - 1);
        for (size_t c = 0; c < 3 * triangle_count; ++c)
            if (usable[c]) group_corners[fill[group[mesh.indices[c]]]++] = static_cast<uint32_t>(c);
    }

    // The normal at a corner of face f: the weighted sum over the faces at the corner's position
    // whose normals lie within the crease angle of f's (f itself always among them). Summing in the
    // group's fixed order makes corners that gather the same faces agree bit for bit.
    auto corner_normal = [&](uint32_t g, const Vec3* own) {
        Vec3 sum{};
        for (uint32_t i = group_start[g]; i < group_start[g + 1]; ++i) {
            uint32_t c = group_corners[i];
            const Vec3& n = normal[c / 3];
            if (own && !smooth_all && dot(*own, n) < min_cos) continue;
            sum += n * weight[c];
        }
        return normalize(sum);
    };

    // Each vertex keeps its index for the first normal it receives; a corner that needs a different
    // normal gets a copy of the vertex (the crease split), shared by all corners wanting that normal.
    // A copy takes every other attribute of its vertex along: the same texcoord, so a split at a
    // crease leaves the texture continuous.
    const bool texcoords = mesh.has_texcoords();
    std::vector<Vec3> positions = mesh.positions;
    std::vector<Vec2> uvs = texcoords ? mesh.texcoords : std::vector<Vec2>{};
    const bool colors = mesh.has_colors();
    std::vector<Color> vertex_colors = colors ? mesh.colors : std::vector<Color>{};
    std::vector<Vec3> normals(vertex_count);
    std::vector<bool> assigned(vertex_count, false);
    std::vector<std::vector<uint32_t>> copies(vertex_count);
    for (size_t c = 0; c < 3 * triangle_count; ++c) {
        if (!usable[c]) continue;  // a degenerate face's corner takes whatever its vertex gets
        uint32_t v = mesh.indices[c];
        const Vec3& own = normal[c / 3];
        Vec3 n = corner_normal(group[v], &own);
        if (n == Vec3{}) n = own;  // the accepted normals cancelled out (a two-sided sheet)
        if (!assigned[v]) {
            normals[v] = n;
            assigned[v] = true;
            continue;
        }
        if (normals[v] == n) continue;
        uint32_t copy = 0;
        bool found = false;
        for (uint32_t w : copies[v])
            if (normals[w] == n) {
                copy = w;
                found = true;
                break;
            }
        if (!found) {
            copy = static_cast<uint32_t>(positions.size());
            positions.push_back(mesh.positions[v]);
            if (texcoords) uvs.push_back(mesh.texcoords[v]);
            if (colors) vertex_colors.push_back(mesh.colors[v]);
            normals.push_back(n);
            copies[v].push_back(copy);
        }
        mesh.indices[c] = copy;
    }

    // Vertices no usable face reached directly (only on degenerate faces, or on none): the smooth
    // average of the faces at their position if there are any, else +y. Never zero, never NaN.
    for (size_t v = 0; v < vertex_count; ++v) {
        if (assigned[v]) continue;
        Vec3 n = corner_normal(group[v], nullptr);
        normals[v] = n == Vec3{} ? Vec3(0, 1, 0) : n;
    }

    mesh.positions = std::move(positions);
    mesh.normals = std::move(normals);
    if (texcoords) mesh.texcoords = std::move(uvs);
    else mesh.texcoords.clear();
    if (colors) mesh.colors = std::move(vertex_colors);
    else mesh.colors.clear();
    mesh.tangents.clear();  // they were orthogonal to the old normals: compute_tangents again
}

}  // namespace senca
