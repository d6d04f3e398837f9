#include "raster/shadow_maps.h"


#include <algorithm>
#include <cmath>
#include <limits>

#include "core/parallel.h"
#include "shading/surface.h"

namespace senca {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
// Rows of a map rasterized by one task.
constexpr int kBandRows = 64;

// A right-handed frame around a unit axis.
void frame_around(const Vec3& forward, Vec3& right, Vec3& up) {
    const Vec3 helper = std::fabs(forward.y) < 0.9f ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
    right = normalize(cross(forward, helper));
    up = cross(right, forward);
}

// The texels a lookup may reach beyond its point: the filter's half width, the normal offset and one
// more for the bilinear footprint, so a map's margin keeps every tap of an in-cone point on the map.
int margin_texels(const ShadowSettings& s) { return s.filter + int(std::ceil(s.normal_offset + s.bias)) + 2; }

// A vertex in the light's frame: map coordinates (texels) and the value interpolated linearly
// across the map (1/d for a perspective map, d for an orthographic one).
struct MapVertex {
    double s, t, value;
};


Vec3 to_local(const ShadowMaps::View& v, const Vec3& p) {
    const Vec3 q = p - v.origin;
    return {dot(q, v.right), dot(q, v.up), dot(q, v.forward)};
}

MapVertex to_map(const ShadowMaps::View& v, const Vec3& local) {
    const double half_size = 0.5 * v.size;
    double x = local.x, y = local.y, value = local.z;
    if (v.perspective) {
        x /= local.z;
        y /= local.z;
        value = 1.0 / local.z;
    }
    return {(x / v.half_extent + 1.0) * half_size, (1.0 - y / v.half_extent) * half_size, value};
}

// A cut-out triangle (a material with an alpha mask): whether its surface exists at a point of its
// plane. The point's barycentrics by Cramer's rule on the edges e1, e2 (Ericson, "Real-Time
// Collision Detection", 2005, section 3.4) give its texture coordinate; the opacity is point-sampled.
struct CutOut {
    const Material* material = nullptr;
    Vec3 p0, e1, e2;
    double d11 = 0, d12 = 0, d22 = 0, inv_denominator = 0;
    Vec2 uv0, uv1, uv2;

    CutOut(const Material& m, const Vec3& a, const Vec3& b, const Vec3& c, Vec2 ta, Vec2 tb, Vec2 tc)
        : material(&m), p0(a), e1(b - a), e2(c - a), uv0(ta), uv1(tb), uv2(tc) {
        d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2);
        const double denominator = d11 * d22 - d12 * d12;
        inv_denominator = denominator != 0.0 ? 1.0 / denominator : 0.0;
    }
    bool present(const Vec3& p) const {
        const Vec3 q = p - p0;
        const double q1 = dot(q, e1), q2 = dot(q, e2);
        const float u = float((d22 * q1 - d12 * q2) * inv_denominator), v = float((d11 * q2 - d12 * q1) * inv_denominator);
        ShadingPoint point;
        point.object_position = p;
        point.lookup.uv = uv0 * (1.0f - u - v) + uv1 * u + uv2 * v;
        return surface_present(*material, point);
    }
};

// The world point of map coordinates (s, t) at depth key `key` (to_map and the key inverted).
Vec3 from_map(const ShadowMaps::View& v, double s, double t, double key) {
    const double half_size = 0.5 * v.size;
    double x = (s / half_size - 1.0) * v.half_extent, y = (1.0 - t / half_size) * v.half_extent, z = key;
    if (v.perspective) {
        z = -1.0 / key;  // the key is -1/d
        x *= z;
        y *= z;
    }
    return v.origin + v.right * float(x) + v.up * float(y) + v.forward * float(z);
}

// Depth-only scan conversion of one triangle into rows [row_begin, row_end) of the map, a span per
// row: every texel whose centre the triangle covers keeps the nearer depth key. Edges count as
// inside, and the spans are widened by a hair so that a texel centre exactly on an edge shared by
// two triangles is never missed by both (drawing it twice is harmless: the nearer key stays).
// A cut-out keeps only the texels whose point on the triangle exists (CutOut::present).
void draw_triangle(ShadowMaps::View& view, const MapVertex& a, const MapVertex& b, const MapVertex& c, int row_begin,
                   int row_end, const CutOut* cut_out = nullptr) {
    const double area = (b.s - a.s) * (c.t - a.t) - (b.t - a.t) * (c.s - a.s);
    if (!(area != 0.0) || !std::isfinite(area)) return;
    const double min_t = std::min({a.t, b.t, c.t}), max_t = std::max({a.t, b.t, c.t});
    const int y0 = std::max(row_begin, int(std::ceil(min_t - 0.5))), y1 = std::min(row_end - 1, int(std::floor(max_t - 0.5)));
    if (y0 > y1) return;
    // Edge e from p to q, opposite its vertex: w_e(x, y) = A_e x + B_e y + C_e, >= 0 inside for
    // either orientation; w_e at a vertex over |area| is that vertex's barycentric weight.
    const double sign = area > 0 ? 1.0 : -1.0, inv_area = 1.0 / std::fabs(area);
    struct Edge {
        double a, b, c;
    };
    auto edge = [sign](const MapVertex& p, const MapVertex& q) {
        return Edge{-sign * (q.t - p.t), sign * (q.s - p.s), sign * ((q.t - p.t) * p.s - (q.s - p.s) * p.t)};
    };
    const Edge edges[3] = {edge(b, c), edge(c, a), edge(a, b)};  // weights of a, b, c
    // The key is linear on the map: key = kx x + ky y + k0 (the negated 1/d of a perspective map).
    const double values[3] = {a.value, b.value, c.value};
    const double key_sign = view.perspective ? -1.0 : 1.0;
    double kx = 0, ky = 0, k0 = 0;
    for (int e = 0; e < 3; ++e) {
        kx += edges[e].a * values[e];
        ky += edges[e].b * values[e];
        k0 += edges[e].c * values[e];
    }
    kx *= key_sign * inv_area;
    ky *= key_sign * inv_area;
    k0 *= key_sign * inv_area;
    constexpr double kHair = 1e-7;
    for (int y = y0; y <= y1; ++y) {
        const double cy = y + 0.5;
        // The span of texel centres cx = x + 0.5 where all three edge functions are >= 0.
        double lo = 0.5, hi = view.size - 0.5;
        bool empty = false;
        for (const Edge& e : edges) {
            const double rest = e.b * cy + e.c;
            const double tolerance = kHair * (std::fabs(e.a) + std::fabs(e.b));
            if (e.a > 0) {
                lo = std::max(lo, -(rest + tolerance) / e.a);
            } else if (e.a < 0) {
                hi = std::min(hi, -(rest + tolerance) / e.a);
            } else if (rest < -tolerance) {
                empty = true;
            }
        }
        if (empty || !(lo <= hi)) continue;
        const int x0 = std::max(0, int(std::ceil(lo - 0.5))), x1 = std::min(view.size - 1, int(std::floor(hi - 0.5)));
        float* row = view.depth.data() + size_t(y) * size_t(view.size);
        const double row_key = ky * cy + k0;
        if (cut_out) {
            for (int x = x0; x <= x1; ++x) {
                const double key = kx * (x + 0.5) + row_key;
                if (float(key) < row[x] && cut_out->present(from_map(view, x + 0.5, cy, key))) row[x] = float(key);
            }
            continue;
        }
        for (int x = x0; x <= x1; ++x) {
            const float key = float(kx * (x + 0.5) + row_key);
            if (key < row[x]) row[x] = key;
        }
    }
}

// A vertex of the mesh in a view: its coordinates in the light's frame and, when it lies beyond
// the near plane, on the map.
struct ViewVertex {
    Vec3 local;
    MapVertex map;
};

// Draws every triangle into rows [row_begin, row_end) of the view. A perspective view clips a
// triangle that reaches its near plane first (Sutherland-Hodgman against one plane: a quad at most).
// cut_out_of: per triangle, its index in cut_outs or -1 (empty when no triangle is a cut-out).
void draw_band(ShadowMaps::View& view, const std::vector<ViewVertex>& vertices, std::span<const uint32_t> indices,
               int row_begin, int row_end, const std::vector<int32_t>& cut_out_of, const std::vector<CutOut>& cut_outs) {
    const double band_top = row_begin - 0.5, band_bottom = row_end + 0.5;
    for (size_t i = 0; i + 2 < indices.size(); i += 3) {
        const int32_t cut = cut_out_of.empty() ? -1 : cut_out_of[i / 3];
        const CutOut* cut_out = cut >= 0 ? &cut_outs[size_t(cut)] : nullptr;
        const ViewVertex& a = vertices[indices[i]];
        const ViewVertex& b = vertices[indices[i + 1]];
        const ViewVertex& c = vertices[indices[i + 2]];
        const bool all_in_front = !view.perspective || (a.local.z >= view.near && b.local.z >= view.near && c.local.z >= view.near);
        if (all_in_front) {
            if (std::max({a.map.t, b.map.t, c.map.t}) < band_top || std::min({a.map.t, b.map.t, c.map.t}) > band_bottom)
                continue;
            draw_triangle(view, a.map, b.map, c.map, row_begin, row_end, cut_out);
            continue;
        }
        const Vec3 corners[3] = {a.local, b.local, c.local};
        Vec3 polygon[4];
        int count = 0;
        for (int k = 0; k < 3; ++k) {
            const Vec3& p = corners[k];
            const Vec3& q = corners[(k + 1) % 3];
            const bool p_in = p.z >= view.near, q_in = q.z >= view.near;
            if (p_in) polygon[count++] = p;
            if (p_in != q_in) polygon[count++] = lerp(p, q, (view.near - p.z) / (q.z - p.z));
        }
        if (count < 3) continue;
        MapVertex m[4];
        double min_t = kInfinity, max_t = -kInfinity;
        for (int k = 0; k < count; ++k) {
            m[k] = to_map(view, polygon[k]);
            min_t = std::min(min_t, m[k].t);
            max_t = std::max(max_t, m[k].t);
        }
        if (max_t < band_top || min_t > band_bottom) continue;
        for (int k = 1; k + 1 < count; ++k) draw_triangle(view, m[0], m[k], m[k + 1], row_begin, row_end, cut_out);
    }
}

}  // namespace

void ShadowMaps::plan(const Scene& scene, std::span<const Vec3> positions, bool any_triangles) {
    settings_ = scene.shadows;
    lights_.resize(scene.lights.size());
    Bounds bounds;
    for (const Vec3& p : positions) bounds.add(p);
    const bool any_geometry = any_triangles && !bounds.empty();
    const int margin = margin_texels(settings_);

    // Lay out the views of every shadow-casting light.
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const Light& light = scene.lights[i];
        LightMaps& maps = lights_[i];
        const bool casts = settings_.enabled && light.casts_shadows && any_geometry;
        maps.cube = false;
        maps.position = light.position;
        if (!casts) {
            maps.views.clear();
            continue;
        }
        const Vec3 lo = bounds.lo, hi = bounds.hi;
        const Vec3 corners[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z},
                                 {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}};
        if (light.type == LightType::Directional) {
            maps.views.resize(1);
            View& v = maps.views[0];
            v.forward = normalize(light.direction);
            frame_around(v.forward, v.right, v.up);
            v.perspective = false;
            v.size = shadow_map_layout(light, settings_).size;
            // Centre the map on the box as the light sees it; the origin sits behind every corner.
            const Vec3 centre = bounds.center();
            float half = 0, behind = 0;
            for (const Vec3& c : corners) {
                const Vec3 q = c - centre;
                half = std::max({half, std::fabs(dot(q, v.right)), std::fabs(dot(q, v.up))});
                behind = std::max(behind, -dot(q, v.forward));
            }
            half = std::max(half, 1e-6f);
            v.half_extent = half / (1.0f - 2.0f * float(margin) / float(v.size));
            v.origin = centre - v.forward * (behind + half);
        } else {
            float far = 0;
            for (const Vec3& c : corners) far = std::max(far, length(c - light.position));
            const float near = std::max(far * 1e-4f, 1e-6f);
            const ShadowMapLayout layout = shadow_map_layout(light, settings_);
            const bool spot_map = layout.maps == 1;
            maps.cube = !spot_map;
            maps.views.resize(size_t(layout.maps));
            for (size_t f = 0; f < maps.views.size(); ++f) {
                View& v = maps.views[f];
                v.perspective = true;
                v.origin = light.position;
                v.near = near;
                if (spot_map) {
                    v.forward = normalize(light.direction);
                    frame_around(v.forward, v.right, v.up);
                    v.size = layout.size;
                    v.half_extent = std::tan(radians(light.cutoff_degrees)) / (1.0f - 2.0f * float(margin) / float(v.size));
                } else {
                    static const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
                    v.forward = axes[f];
                    frame_around(v.forward, v.right, v.up);
                    v.size = layout.size;
                    v.half_extent = 1.0f / (1.0f - 2.0f * float(margin) / float(v.size));
                }
            }
        }
    }
}

void ShadowMaps::build(const Scene& scene, std::span<const Vec3> positions, std::span<const uint32_t> indices,
                       std::span<const Vec2> texcoords, std::span<const uint32_t> material_ids) {
    plan(scene, positions, !indices.empty());
    std::vector<View*> all_views;
    for (LightMaps& maps : lights_)
        for (View& v : maps.views) all_views.push_back(&v);
    if (all_views.empty()) return;

    // The cut-out triangles, each with what its alpha test reads.
    std::vector<int32_t> cut_out_of;
    std::vector<CutOut> cut_outs;
    const size_t triangles = indices.size() / 3;
    if (material_ids.size() >= triangles) {
        for (size_t t = 0; t < triangles; ++t) {
            if (material_ids[t] >= scene.materials.size() || !alpha_masked(scene.materials[material_ids[t]])) continue;
            if (cut_out_of.empty()) cut_out_of.assign(triangles, -1);
            const uint32_t* v = &indices[3 * t];
            auto uv = [&](uint32_t i) { return i < texcoords.size() ? texcoords[i] : Vec2{0, 0}; };
            cut_out_of[t] = int32_t(cut_outs.size());
            cut_outs.emplace_back(scene.materials[material_ids[t]], positions[v[0]], positions[v[1]], positions[v[2]],
                                  uv(v[0]), uv(v[1]), uv(v[2]));
        }
    }

    // Every view: the vertices in its frame, then its rows in bands of kBandRows, all in parallel.
    std::vector<std::vector<ViewVertex>> vertices(all_views.size());
    parallel::parallel_for(size_t(0), all_views.size(), [&](size_t k) {
        View& v = *all_views[k];
        v.depth.assign(size_t(v.size) * size_t(v.size), kInfinity);
        vertices[k].resize(positions.size());
        for (size_t i = 0; i < positions.size(); ++i) {
            ViewVertex& out = vertices[k][i];
            out.local = to_local(v, positions[i]);
            if (!v.perspective || out.local.z >= v.near) out.map = to_map(v, out.local);
        }
    });
    struct Band {
        size_t view;
        int row;
    };
    std::vector<Band> bands;
    for (size_t k = 0; k < all_views.size(); ++k)
        for (int row = 0; row < all_views[k]->size; row += kBandRows) bands.push_back({k, row});
    parallel::parallel_for(size_t(0), bands.size(), [&](size_t b) {
        View& v = *all_views[bands[b].view];
        draw_band(v, vertices[bands[b].view], indices, bands[b].row, std::min(v.size, bands[b].row + kBandRows), cut_out_of,
                  cut_outs);
    });
}

const ShadowMaps::View& ShadowMaps::view_for(const LightMaps& maps, const Vec3& p) const {
    if (!maps.cube) return maps.views[0];
    // The cube face of the major axis of the direction from the light (GL 4.6 section 8.13).
    const Vec3 d = p - maps.position;
    const float ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
    if (ax >= ay && ax >= az) return maps.views[d.x >= 0 ? 0 : 1];
    if (ay >= az) return maps.views[d.y >= 0 ? 2 : 3];
    return maps.views[d.z >= 0 ? 4 : 5];
}

float ShadowMaps::filtered_compare(const View& view, float s, float t, float key) const {
    const int size = view.size;
    auto lit = [&](int x, int y) -> float {
        if (x < 0 || y < 0 || x >= size || y >= size) return 1.0f;
        return key <= view.depth[size_t(y) * size_t(size) + size_t(x)] ? 1.0f : 0.0f;
    };
    const int k = settings_.filter;
    if (k == 0) return lit(int(std::floor(s)), int(std::floor(t)));
    // k x k bilinear compares at offsets j - (k - 1) / 2 texels share one fraction f, so together
    // they weigh texels i0 .. i0 + k by (1 - f, 1, ..., 1, f) along each axis, k in all.
    const float u = s - 0.5f - 0.5f * float(k - 1), v = t - 0.5f - 0.5f * float(k - 1);
    const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
    const float fx = u - float(x0), fy = v - float(y0);
    float sum = 0;
    for (int j = 0; j <= k; ++j) {
        const float wy = j == 0 ? 1.0f - fy : (j == k ? fy : 1.0f);
        float row = 0;
        for (int i = 0; i <= k; ++i) {
            const float wx = i == 0 ? 1.0f - fx : (i == k ? fx : 1.0f);
            row += wx * lit(x0 + i, y0 + j);
        }
        sum += wy * row;
    }
    return sum / float(k * k);
}

float ShadowMaps::visibility(size_t light, const Vec3& p, const Vec3& n) const {
    const LightMaps& maps = lights_[light];
    if (maps.views.empty()) return 1.0f;
    const View& view = view_for(maps, p);
    const Vec3 local = to_local(view, p);
    if (view.perspective && !(local.z > view.near)) return 1.0f;  // behind the light: it lights nothing there
    const float texel = 2.0f * view.half_extent * (view.perspective ? local.z : 1.0f) / float(view.size);
    const Vec3 offset_local = to_local(view, p + n * (settings_.normal_offset * texel));
    if (view.perspective && !(offset_local.z > view.near)) return 1.0f;
    const MapVertex m = to_map(view, offset_local);
    const float reference = offset_local.z - settings_.bias * texel;
    if (view.perspective && !(reference > 0.0f)) return 1.0f;
    return filtered_compare(view, float(m.s), float(m.t), view.perspective ? -1.0f / reference : reference);
}

}  // namespace senca
