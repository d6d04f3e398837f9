// Displacement mapping: uniform subdivision, then every vertex moved along its normal by the
// material's height map, then normals and tangents of the moved surface.
#include "scene/displacement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>

#include "core/error.h"
#include "core/memory_budget.h"
#include "core/parallel.h"
#include "scene/scene_check.h"
#include "scene/tangents.h"
#include "scene/vertex_normals.h"
#include "texture/node.h"

namespace senca {

namespace {

// Two unit normals count as one direction within about 0.26 degrees: copies of a vertex carry
// the same bits, and averages of the same faces agree to rounding; a crease is far wider.
constexpr float kSameNormalCos = 0.99999f;
// Node values (heights before displacement_scale) this close count as equal at a shared
// position: a map sampled at a seam's two texture coordinates agrees to rounding, not exactly.
constexpr float kSameHeight = 1e-4f;

// The key of an edge: its two vertex indices, smaller first.
uint64_t edge_key(uint32_t a, uint32_t b) {
    if (a > b) std::swap(a, b);
    return (uint64_t(a) << 32) | b;
}

// splitmix64's finaliser (Steele, Lea and Flood 2014): spreads any bit pattern over the table.
uint64_t mix_bits(uint64_t x) {
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

// Slots of an open-addressing hash table (linear probing) for at most `entries`: a power of two
// above it, so a probe always ends; millions of edges and positions without a heap node each.
size_t table_size(size_t entries) {
    size_t size = 16;
    while (size <= entries) size <<= 1;
    return size;
}

// Edge midpoints by edge key: the vertex index of each edge's midpoint.
class MidpointTable {
public:
    explicit MidpointTable(size_t edges) : keys_(table_size(edges), kEmpty), values_(keys_.size()) {}
    // The midpoint stored for key, or nullopt after reserving its slot for `fresh`.
    std::optional<uint32_t> find_or_insert(uint64_t key, uint32_t fresh) {
        const size_t mask = keys_.size() - 1;
        for (size_t i = mix_bits(key) & mask;; i = (i + 1) & mask) {
            if (keys_[i] == key) return values_[i];
            if (keys_[i] == kEmpty) {
                keys_[i] = key;
                values_[i] = fresh;
                return std::nullopt;
            }
        }
    }

private:
    // No edge has this key: its smaller index would be 2^32 - 1, above its larger one.
    static constexpr uint64_t kEmpty = ~uint64_t(0);
    std::vector<uint64_t> keys_;
    std::vector<uint32_t> values_;
};

// "Equal position": the coordinate bits, -0 folded into +0 (they compare equal).
std::array<uint32_t, 3> position_bits(const Vec3& p) {
    std::array<uint32_t, 3> bits;
    for (int i = 0; i < 3; ++i) {
        const float c = p[i] == 0.0f ? 0.0f : p[i];
        std::memcpy(&bits[i], &c, sizeof c);
    }
    return bits;
}

// Vertices grouped by position, as lists (CSR layout): members of group g are
// member[start[g] .. start[g + 1]), in increasing vertex order.
struct PositionGroups {
    std::vector<uint32_t> group;  // per vertex
    std::vector<uint32_t> start;
    std::vector<uint32_t> member;
};
PositionGroups group_by_position(const std::vector<Vec3>& positions) {
    PositionGroups g;
    g.group.resize(positions.size());
    // Each slot holds the first vertex seen at a position; equal bits, equal group. Twice the
    // vertices keeps the load at 1/2 or less.
    constexpr uint32_t kEmpty = std::numeric_limits<uint32_t>::max();
    std::vector<uint32_t> slots(table_size(2 * positions.size()), kEmpty);
    const size_t mask = slots.size() - 1;
    uint32_t groups = 0;
    for (size_t v = 0; v < positions.size(); ++v) {
        const std::array<uint32_t, 3> bits = position_bits(positions[v]);
        const uint64_t hash = mix_bits((uint64_t(bits[0]) << 32 | bits[1]) ^ mix_bits(bits[2]));
        for (size_t i = hash & mask;; i = (i + 1) & mask) {
            if (slots[i] == kEmpty) {
                slots[i] = uint32_t(v);
                g.group[v] = groups++;
                break;
            }
            if (position_bits(positions[slots[i]]) == bits) {
                g.group[v] = g.group[slots[i]];
                break;
            }
        }
    }
    g.start.assign(size_t(groups) + 1, 0);
    for (uint32_t id : g.group) ++g.start[id + 1];
    std::partial_sum(g.start.begin(), g.start.end(), g.start.begin());
    g.member.resize(positions.size());
    std::vector<uint32_t> fill(g.start.begin(), g.start.end() - 1);
    for (size_t v = 0; v < positions.size(); ++v) g.member[fill[g.group[v]]++] = uint32_t(v);
    return g;
}

void subdivide_once(Mesh& mesh) {
    const bool normals = mesh.has_normals(), texcoords = mesh.has_texcoords(), colors = mesh.has_colors();
    const size_t triangles = mesh.triangle_count();
    // At most 3 edges per triangle (separate triangles); a closed mesh has 3/2, a load of 1/2 or less.
    MidpointTable midpoints(3 * triangles);
    auto midpoint = [&](uint32_t a, uint32_t b) -> uint32_t {
        // One order for both triangles of the edge, and commutative sums: copies of an edge
        // (a texture seam) get midpoints with the same bits, so their positions stay shared.
        if (a > b) std::swap(a, b);
        const uint32_t m = uint32_t(mesh.positions.size());
        if (std::optional<uint32_t> known = midpoints.find_or_insert(edge_key(a, b), m)) return *known;
        const Vec3 p = (mesh.positions[a] + mesh.positions[b]) * 0.5f;
        mesh.positions.push_back(p);
        if (normals) {
            const Vec3 sum = mesh.normals[a] + mesh.normals[b];
            const float len = length(sum);
            mesh.normals.push_back(len > 1e-6f ? sum * (1.0f / len) : mesh.normals[a]);
        }
        if (texcoords) {
            const Vec2 uv = (mesh.texcoords[a] + mesh.texcoords[b]) * 0.5f;
            mesh.texcoords.push_back(uv);
        }
        if (colors) mesh.colors.push_back((mesh.colors[a] + mesh.colors[b]) * 0.5f);
        return m;
    };
    std::vector<uint32_t> indices;
    indices.reserve(12 * triangles);
    for (size_t t = 0; t < triangles; ++t) {
        const uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1], c = mesh.indices[3 * t + 2];
        const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        // The three corners and the middle, each counter-clockwise as the parent.
        for (uint32_t i : {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca}) indices.push_back(i);
    }
    mesh.indices = std::move(indices);
    std::vector<uint32_t> materials;
    materials.reserve(4 * triangles);
    for (uint32_t id : mesh.material_ids) materials.insert(materials.end(), 4, id);
    mesh.material_ids = std::move(materials);
    if (!mesh.textured_triangles.empty()) {
        std::vector<uint8_t> flags;
        flags.reserve(4 * triangles);
        for (uint8_t f : mesh.textured_triangles) flags.insert(flags.end(), 4, f);
        mesh.textured_triangles = std::move(flags);
    }
}

// The triangles for which keep(t) holds, with their own compacted copies of their vertices.
template <class Keep>
Mesh extract_triangles(const Mesh& mesh, Keep keep) {
    Mesh out;
    const bool normals = mesh.has_normals(), texcoords = mesh.has_texcoords(), tangents = mesh.has_tangents();
    const bool flags = texcoords && !mesh.textured_triangles.empty(), colors = mesh.has_colors();
    constexpr uint32_t kUnused = std::numeric_limits<uint32_t>::max();
    std::vector<uint32_t> remap(mesh.vertex_count(), kUnused);
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        if (!keep(t)) continue;
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = mesh.indices[3 * t + k];
            if (remap[v] == kUnused) {
                remap[v] = uint32_t(out.positions.size());
                out.positions.push_back(mesh.positions[v]);
                if (normals) out.normals.push_back(mesh.normals[v]);
                if (texcoords) out.texcoords.push_back(mesh.texcoords[v]);
                if (tangents) out.tangents.push_back(mesh.tangents[v]);
                if (colors) out.colors.push_back(mesh.colors[v]);
            }
            out.indices.push_back(remap[v]);
        }
        out.material_ids.push_back(mesh.material_ids[t]);
        if (flags) out.textured_triangles.push_back(mesh.textured_triangles[t]);
    }
    if (flags && std::find(out.textured_triangles.begin(), out.textured_triangles.end(), uint8_t{0}) ==
                     out.textured_triangles.end())
        out.textured_triangles.clear();
    return out;
}

// Angle between two edge vectors; atan2 of |cross| and dot stays accurate near 0 and pi.
float angle_between(const Vec3& a, const Vec3& b) { return std::atan2(length(cross(a, b)), dot(a, b)); }

// Steps 3 and 4 of apply_displacement on one material's subdivided triangles.
void displace(Mesh& part, const Material& material, const MaterialSource& source) {
    const size_t n = part.vertex_count();
    const TextureNode& node = *material.textures.displacement;

    // The node at each vertex, as the renderers' ShadingPoint holds it: the texture coordinate
    // where a textured triangle uses the vertex ((0, 0) otherwise), the world position as the
    // solid-texture position, a point sample (footprint 0).
    std::vector<uint8_t> textured(n, 0);
    for (size_t t = 0; t < part.triangle_count(); ++t)
        if (part.triangle_has_texcoords(t))
            for (int k = 0; k < 3; ++k) textured[part.indices[3 * t + k]] = 1;
    std::vector<float> value(n);
    parallel::parallel_for(size_t(0), n, size_t(4096), [&](size_t begin) {
        const size_t end = std::min(n, begin + 4096);
        for (size_t v = begin; v < end; ++v) {
            ShadingPoint point;
            point.object_position = part.positions[v];
            if (textured[v]) point.lookup.uv = part.texcoords[v];
            value[v] = node.evaluate_scalar(point);
        }
    });

    // Per position: the move, and which vertices will share a normal (those whose normals agree).
    const PositionGroups groups = group_by_position(part.positions);
    std::vector<uint32_t> cluster(n);  // per vertex: its normal-sharing cluster
    std::vector<Vec3> cluster_normal;  // the original normal of each cluster
    std::vector<Vec3> moved(n);
    const float scale = material.displacement_scale;
    for (size_t g = 0; g + 1 < groups.start.size(); ++g) {
        const uint32_t first = groups.start[g], last = groups.start[g + 1];
        const size_t clusters_before = cluster_normal.size();
        Vec3 direction_sum{};
        float lo = value[groups.member[first]], hi = lo;
        for (uint32_t i = first; i < last; ++i) {
            const uint32_t v = groups.member[i];
            const Vec3& normal = part.normals[v];
            size_t c = clusters_before;
            while (c < cluster_normal.size() && dot(cluster_normal[c], normal) < kSameNormalCos) ++c;
            if (c == cluster_normal.size()) {
                cluster_normal.push_back(normal);
                direction_sum += normal;  // each distinct normal once, however many copies carry it
            }
            cluster[v] = uint32_t(c);
            lo = std::min(lo, value[v]);
            hi = std::max(hi, value[v]);
        }
        const float sum_length = length(direction_sum);
        // Opposite normals at one point (a two-sided sheet) have no mean: each keeps its own.
        const bool shared_direction = sum_length > 1e-3f;
        const bool shared_height = hi - lo <= kSameHeight;
        for (uint32_t i = first; i < last; ++i) {
            const uint32_t v = groups.member[i];
            const Vec3 d = shared_direction ? direction_sum * (1.0f / sum_length) : part.normals[v];
            const float h = scale * (shared_height ? value[groups.member[first]] : value[v]);
            moved[v] = part.positions[v] + d * h;
            if (!is_finite(moved[v]))
                throw InputError(source.file, source.line,
                                 "the displacement of material '" + material.name + "' moves a vertex beyond float range");
        }
    }
    part.positions = std::move(moved);

    // Normals of the displaced faces, weighted by their angle at the corner (Thuermer and
    // Wuethrich 1998), summed per cluster so copies of a vertex agree bit for bit.
    std::vector<Vec3> sum(cluster_normal.size());
    for (size_t t = 0; t < part.triangle_count(); ++t) {
        const Vec3 face = face_normal(part, t);
        if (face == Vec3{}) continue;  // degenerate: contributes nothing
        const uint32_t* tri = &part.indices[3 * t];
        for (int k = 0; k < 3; ++k) {
            const Vec3& p = part.positions[tri[k]];
            const Vec3 e1 = part.positions[tri[(k + 1) % 3]] - p, e2 = part.positions[tri[(k + 2) % 3]] - p;
            sum[cluster[tri[k]]] += face * angle_between(e1, e2);
        }
    }
    for (size_t v = 0; v < n; ++v) {
        const Vec3 normal = normalize(sum[cluster[v]]);
        part.normals[v] = normal == Vec3{} ? cluster_normal[cluster[v]] : normal;  // only degenerate faces around it
    }
    compute_tangents(part);
}

// The subdivision level a material asks for (before the triangle cap).
int requested_level(const Scene& scene, uint32_t id) {
    const Material& m = scene.materials[id];
    if (m.tessellation_level >= 0) return std::min(m.tessellation_level, kMaxTessellationLevel);
    if (m.tessellation_edge_pixels > 0)
        return tessellation_level_for_edges(scene.mesh, id, scene.camera, scene.output.width, scene.output.height,
                                            m.tessellation_edge_pixels);
    return 0;
}

}  // namespace

void subdivide_triangles(Mesh& mesh, int levels) {
    mesh.tangents.clear();
    for (int level = 0; level < levels; ++level) subdivide_once(mesh);
}

int tessellation_level_for_edges(const Mesh& mesh, uint32_t material, const Camera& camera, int width, int height,
                                 float edge_pixels) {
    const Mat4 view = camera.view();
    const Mat4 projection = camera.projection_matrix(float(width) / float(height));
    const bool perspective = camera.projection == Projection::Perspective;
    // Eye-space points to pixels: NDC [-1, 1] spans the width and the height.
    auto pixels = [&](const Vec3& eye) {
        const Vec4 clip = projection * Vec4(eye, 1.0f);
        const float inverse_w = 1.0f / clip.w;
        return Vec2{clip.x * inverse_w * 0.5f * float(width), clip.y * inverse_w * 0.5f * float(height)};
    };
    auto pixel_length = [&](const Vec3& a, const Vec3& b) {
        const Vec2 d = pixels(b) - pixels(a);
        return std::sqrt(d.x * d.x + d.y * d.y);
    };
    int level = 0;
    for (size_t t = 0; t < mesh.triangle_count() && level < kMaxTessellationLevel; ++t) {
        if (mesh.material_ids[t] != material) continue;
        for (int k = 0; k < 3; ++k) {
            const Vec3 a = transform_point(view, mesh.positions[mesh.indices[3 * t + k]]);
            const Vec3 b = transform_point(view, mesh.positions[mesh.indices[3 * t + (k + 1) % 3]]);
            if (perspective && (a.z >= 0.0f || b.z >= 0.0f)) return kMaxTessellationLevel;  // behind the eye
            // The first level at which both end pieces, (b - a) / 2^L long, are short enough.
            int edge_level = level;
            while (edge_level < kMaxTessellationLevel) {
                const Vec3 piece = (b - a) * std::ldexp(1.0f, -edge_level);
                if (pixel_length(a, a + piece) <= edge_pixels && pixel_length(b - piece, b) <= edge_pixels) break;
                ++edge_level;
            }
            level = edge_level;
        }
    }
    return level;
}

bool apply_displacement(Scene& scene, const std::vector<MaterialSource>& sources) {
    Mesh& mesh = scene.mesh;
    std::vector<int64_t> triangles_of(scene.materials.size(), 0);
    for (uint32_t id : mesh.material_ids) ++triangles_of[id];
    std::vector<uint32_t> displaced;
    for (uint32_t id = 0; id < scene.materials.size(); ++id)
        if (scene.materials[id].textures.displacement && triangles_of[id] > 0) displaced.push_back(id);
    if (displaced.empty()) return false;
    if (!mesh.has_normals()) {
        compute_vertex_normals(mesh, NormalWeighting::Angle, 60.0f);
        compute_tangents(mesh);
    }

    auto source_of = [&](uint32_t id) {
        if (id < sources.size() && !sources[id].file.empty()) return sources[id];
        const Material& m = scene.materials[id];
        if (m.maps.displacement) return MaterialSource{m.maps.displacement->source, m.maps.displacement->line};
        return MaterialSource{scene.source, 0};
    };

    // The levels, within the triangle cap over the whole mesh, in material order.
    std::vector<int> level(scene.materials.size(), 0);
    int64_t total = int64_t(mesh.triangle_count());
    // The triangle cap, lower still where the memory budget (core/memory_budget.h) is smaller.
    const int64_t cap = std::min(kMaxDisplacedTriangles, memory_budget() / kBytesPerTriangle);
    const std::string cap_text = std::to_string(cap) + (cap < kMaxDisplacedTriangles
                                                            ? " (what the memory budget of " + bytes_text(memory_budget()) +
                                                                  " holds at " + std::to_string(kBytesPerTriangle) +
                                                                  " bytes a triangle)"
                                                            : "");
    for (uint32_t id : displaced) {
        const Material& m = scene.materials[id];
        int l = requested_level(scene, id);
        auto grown = [&](int levels) { return triangles_of[id] * ((int64_t(1) << (2 * levels)) - 1); };
        if (total + grown(l) > cap) {
            const MaterialSource where = source_of(id);
            // An MTL map's level is senca's own choice, not the file's: lower it to fit.
            const bool automatic = m.maps.displacement && m.tessellation_level < 0;
            if (!automatic)
                throw InputError(where.file, where.line,
                                 "material '" + m.name + "': tessellation level " + std::to_string(l) + " makes " +
                                     std::to_string(total + grown(l)) + " triangles in the whole mesh, over the limit of " +
                                     cap_text +
                                     "; lower 'tessellation_level' or raise 'tessellation_edge_pixels'");
            const int wanted = l;
            while (l > 0 && total + grown(l) > cap) --l;
            scene.warnings.push_back(where.file + ":" + std::to_string(where.line) + ": disp of material '" + m.name +
                                     "': tessellation lowered from level " + std::to_string(wanted) + " to " +
                                     std::to_string(l) + " to stay within " + cap_text +
                                     " triangles");
        }
        level[id] = l;
        total += grown(l);
    }

    std::vector<uint8_t> is_displaced(scene.materials.size(), 0);
    for (uint32_t id : displaced) is_displaced[id] = 1;
    Mesh result = extract_triangles(mesh, [&](size_t t) { return !is_displaced[mesh.material_ids[t]]; });
    for (uint32_t id : displaced) {
        Mesh part = extract_triangles(mesh, [&](size_t t) { return mesh.material_ids[t] == id; });
        subdivide_triangles(part, level[id]);
        displace(part, scene.materials[id], source_of(id));
        for (size_t i = 0; i < part.positions.size(); ++i)
            if (auto problem = coordinate_problem(part.positions[i])) {
                const MaterialSource where = source_of(id);
                throw InputError(where.file, where.line,
                                 "material '" + scene.materials[id].name + "': the displacement moves vertex " +
                                     std::to_string(i) + " out of range: it " + *problem +
                                     "; lower 'displacement_scale' or the map's values");
            }
        append_mesh(result, part);
    }
    mesh = std::move(result);
    return true;
}

}  // namespace senca
