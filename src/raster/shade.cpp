#include "raster/shade.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace senca::raster {

namespace {

// A texture lookup at one point with no footprint (Gouraud's vertices, flat's one point).
ShadingPoint point_sample(Vec2 uv, const Vec3& position, const Color& vertex_color) {
    ShadingPoint point;
    point.lookup.uv = uv;
    point.object_position = position;
    point.vertex_color = vertex_color;
    return point;
}

// The mesh's vertex colours (the split's), or null where it has none.
const Color* vertex_colors(const Frame& frame) { return frame.mesh.colors.empty() ? nullptr : frame.mesh.colors.data(); }

// Phong on a textured material: the sample's texture coordinate, interpolated as every other
// attribute, with its derivatives per pixel step in x and y taken exactly from the same
// interpolation, and the world-space width of the pixel there (meshes are in world space).
//   screen barycentrics are affine in the pixel position: b_1 = cross(p - v_0, v_2 - v_0) / A,
//   b_2 = cross(v_1 - v_0, p - v_0) / A, A = cross(v_1 - v_0, v_2 - v_0), so db/dx, db/dy are
//   constants of the triangle;
//   perspective-correct b'_k = q_k / Q with q_k = b_k / w_k, Q = sum q_k (Heckbert and Moreton,
//   "Interpolation for polygon texture mapping and shading", 1991), whose quotient rule gives
//   db'_k = (dq_k - b'_k dQ) / Q; screen-linear b' = b.
// The mesh triangle's weights, and so uv and the position, are linear in b'.
ShadingPoint textured_point(const Frame& frame, const VertexBuffers& vertices, const Chunk& chunk, uint32_t local,
                            const float screen_b[3], uint32_t t, const Vec3& position) {
    ShadingPoint point;
    point.object_position = position;
    if (!frame.scene.mesh.triangle_has_texcoords(t)) return point;  // uv (0, 0), everywhere alike
    const ShadeTriangle& s = chunk.shade[local];
    int32_t x[3], y[3];
    screen_vertices(frame, vertices, chunk, s, x, y);
    const double ax = double(x[1]) - x[0], ay = double(y[1]) - y[0];
    const double bx = double(x[2]) - x[0], by = double(y[2]) - y[0];
    const double per_pixel = double(kSubpixelScale) / (ax * by - ay * bx);  // vertices are in 1/256 pixel
    // d(b_0, b_1, b_2) per pixel step in x (index 0) and in y (index 1).
    double db[2][3] = {{0, by * per_pixel, -ay * per_pixel}, {0, -bx * per_pixel, ax * per_pixel}};
    for (auto& d : db) d[0] = -d[1] - d[2];
    double b[3] = {screen_b[0], screen_b[1], screen_b[2]};
    if (frame.perspective_correct) {
        double q[3], dq[2][3], sum = 0, dsum[2] = {0, 0};
        for (int k = 0; k < 3; ++k) {
            q[k] = b[k] * s.inv_w[k];
            sum += q[k];
            for (int axis = 0; axis < 2; ++axis) {
                dq[axis][k] = db[axis][k] * s.inv_w[k];
                dsum[axis] += dq[axis][k];
            }
        }
        for (int k = 0; k < 3; ++k) b[k] = q[k] / sum;
        for (int axis = 0; axis < 2; ++axis)
            for (int k = 0; k < 3; ++k) db[axis][k] = (dq[axis][k] - b[k] * dsum[axis]) / sum;
    }
    // From the screen triangle's vertices to the mesh triangle's (as interpolate_samples does).
    auto source_weights = [&](const double w[3]) -> std::array<double, 3> {
        if (s.clipped >= 0) {
            const auto& cb = chunk.clipped[size_t(s.clipped)].bary;
            return {cb[0].x * w[0] + cb[1].x * w[1] + cb[2].x * w[2], cb[0].y * w[0] + cb[1].y * w[1] + cb[2].y * w[2],
                    cb[0].z * w[0] + cb[1].z * w[1] + cb[2].z * w[2]};
        }
        if (s.swapped()) return {w[0], w[2], w[1]};
        return {w[0], w[1], w[2]};
    };
    const uint32_t* tri = &frame.mesh.indices[3 * t];
    const auto& texcoords = frame.mesh.texcoords;
    auto mix_uv = [&](const std::array<double, 3>& w) {
        double u = 0, v = 0;
        for (int j = 0; j < 3; ++j) u += w[j] * texcoords[tri[j]].x, v += w[j] * texcoords[tri[j]].y;
        return Vec2{float(u), float(v)};
    };
    // The length of a position difference with weight differences w (which sum to 0).
    auto span = [&](const std::array<double, 3>& w) {
        double d[3] = {0, 0, 0};
        for (int j = 0; j < 3; ++j) {
            const Vec3& p = frame.mesh.positions[tri[j]];
            d[0] += w[j] * p.x, d[1] += w[j] * p.y, d[2] += w[j] * p.z;
        }
        return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    };
    const std::array<double, 3> dx = source_weights(db[0]), dy = source_weights(db[1]);
    point.lookup.uv = mix_uv(source_weights(b));
    point.lookup.duv_dx = mix_uv(dx);
    point.lookup.duv_dy = mix_uv(dy);
    point.object_footprint = float(std::max(span(dx), span(dy)));
    return point;
}

// The frame in which a normal or bump map tilts the normal of a point of mesh triangle tri at
// vertex weights lambda (Phong's samples, flat's one point), the frame the path tracer builds:
// dP/du, dP/dv of the triangle, the tangent the mesh's interpolated one (or dP/du).
void set_triangle_frame(const Frame& frame, const uint32_t* tri, const Vec3& lambda, SurfacePoint& point) {
    point.frame = triangle_frame(frame.view, tri, lambda, point.normal, point.tangent);
    point.has_frame = true;
}

// Gouraud: the frame of vertex v: its normal, its tangent (or dP/du) and the mean dP/du, dP/dv
// of its triangles; none for a vertex of no triangle with texture coordinates.
void set_vertex_frame(const Frame& frame, size_t v, SurfacePoint& point) {
    SurfaceFrame& surface = point.frame;
    surface.normal = point.normal;
    surface.dp_du = frame.vertex_derivatives.dp_du[v];
    surface.dp_dv = frame.vertex_derivatives.dp_dv[v];
    if (!(length(cross(surface.dp_du, surface.dp_dv)) > 0)) return;
    point.tangent = surface.dp_du;
    if (!frame.mesh.tangents.empty()) {
        const Vec4& t = frame.mesh.tangents[v];
        point.tangent = Vec3{t.x, t.y, t.z};
        surface.handedness = t.w < 0 ? -1.0f : 1.0f;
    }
    point.has_frame = true;
}

// The colour into *color and, with passes, the terms into *terms.
inline void keep(const Frame& frame, const Shaded& shaded, Color* color, LightingTerms* terms) {
    *color = shaded.color;
    if (frame.passes) *terms = shaded.terms;
}

}  // namespace

Shaded shade(const Frame& frame, const SurfacePoint& point, const Material& material, Material* parameters) {
    if (!parameters && !material.textures.empty()) {
        // A copy to write the textured parameters into, made only here: a Material is costly to
        // make and destroy (and an empty std::optional<Material> on the hot path is not free).
        Material copy = material;
        return shade(frame, point, material, &copy);
    }
    const Material* lit = &material;
    Vec3 n = point.normal;
    if (!material.textures.empty()) {
        material_at(material, point.texture, *parameters);
        lit = parameters;
        if (point.has_frame && material.textures.perturbs_normal())
            n = tilted_normal(material, point.texture, point.frame, point.tangent);
    }
    if (point.back) n = -n;
    const LightingTerms terms = frame.lighting.evaluate(point.position, n, *lit);
    return {frame.lighting.finish(terms), terms};
}

Vec3Of<FloatLanes> shade(const Frame& frame, const Vec3Of<FloatLanes>& p, const Vec3Of<FloatLanes>& n,
                         const Material& material, LightingTermsOf<FloatLanes>* terms) {
    const LightingTermsOf<FloatLanes> t = LightingLanes::evaluate(frame.lighting, p, n, material);
    if (terms) *terms = t;
    return LightingLanes::finish(frame.lighting, t);
}

namespace {

// Gouraud's colours alone (no fog, no passes): the loop above, with each triangle's record,
// weights and vertex colours fetched once per run of its samples (neighbouring samples
// mostly share a triangle) and the same arithmetic, so the same bits.
struct GouraudTriangle {
    const ShadeTriangle* shade;
    const Vec3* clipped;  // the clipped piece's barycentric table, or null
    Color c0, c1, c2;     // the vertex colours of the mesh triangle, on the side drawn
};
GouraudTriangle gouraud_triangle(const Frame& frame, const std::vector<Chunk>& chunks, const LitColors& lit, uint32_t id) {
    const Chunk& chunk = chunks[chunk_of(id)];
    const ShadeTriangle& s = chunk.shade[local_of(id)];
    const uint32_t* tri = &frame.mesh.indices[3 * s.source_triangle()];
    const auto& vc = lit.vertex_color[frame.two_sided && !s.front() ? 1 : 0];
    return {&s, clipped_weights(chunk, s), vc[tri[0]], vc[tri[1]], vc[tri[2]]};
}
Color gouraud_color(const Frame& frame, const GouraudTriangle& g, float e1, float e2) {
    const Vec3 lambda = vertex_weights(frame, *g.shade, g.clipped, e1, e2);
    return barycentric(g.c0, g.c1, g.c2, lambda);
}
// gouraud_color at kLanes consecutive samples of one unclipped triangle (edge values e1_at[],
// e2_at[]), the same operations lane by lane, the colours to `out` as kLanes Colors.
__attribute__((always_inline)) inline void gouraud_colors(const Frame& frame, const GouraudTriangle& g, const float* e1_at, const float* e2_at, Color* out) {
    const ShadeTriangle& s = *g.shade;
    FloatLanes e1, e2;
    __builtin_memcpy(&e1, e1_at, sizeof e1);
    __builtin_memcpy(&e2, e2_at, sizeof e2);
    FloatLanes b[3];
    screen_barycentrics(e1, e2, FloatLanes{} + s.inv_area, b);
    if (frame.perspective_correct) {
        const FloatLanes inv_w[3] = {FloatLanes{} + s.inv_w[0], FloatLanes{} + s.inv_w[1], FloatLanes{} + s.inv_w[2]};
        perspective_barycentrics(inv_w, b);
    }
    if (s.swapped()) std::swap(b[1], b[2]);
    // barycentric's a0 w.x + a1 w.y + a2 w.z, per component.
    auto mix = [&](float a0, float a1, float a2) { return a0 * b[0] + a1 * b[1] + a2 * b[2]; };
    store_interleaved3({mix(g.c0.x, g.c1.x, g.c2.x), mix(g.c0.y, g.c1.y, g.c2.y), mix(g.c0.z, g.c1.z, g.c2.z)},
                       &out->x);
}
// Whether the kLanes entries from at all hold triangle id.
bool run_of(const uint32_t* at, uint32_t id) {
    MaskLanes ids;
    __builtin_memcpy(&ids, at, sizeof ids);
    return all_lanes(ids == int32_t(id));
}
void interpolate_vertex_colors(const Frame& frame, const std::vector<Chunk>& chunks, const LitColors& lit,
                               TileBuffers& buffer) {
    const uint32_t* const visible = buffer.visible.data();
    const uint32_t* const triangle = buffer.triangle.data();
    uint32_t cached = kNoTriangle;
    GouraudTriangle g{};
    for (size_t v = 0; v < buffer.visible_count; ++v) {
        const uint32_t at = visible[v];
        const uint32_t id = triangle[at];
        if (id != cached) g = gouraud_triangle(frame, chunks, lit, cached = id);
        buffer.color[at] = gouraud_color(frame, g, buffer.e1[at], buffer.e2[at]);
    }
}

// The commonest Gouraud frame (one sample per pixel, no fog, no passes, no sky) in one pass
// over the tile: each pixel's colour, or the background, straight into the image, the same
// values interpolate_samples and resolve_tile would write.
// Interpolates at every visible sample: the Gouraud or flat colour, or for Phong the point
// and normal to light next; the point also for fog.
template <int kSamples>
void interpolate_samples(const Frame& frame, const VertexBuffers& vertices, const std::vector<Chunk>& chunks,
                         const LitColors& lit, TileBuffers& buffer) {
    // The visible samples' indices, written without push_back's capacity checks (prepare
    // reserved a whole tile).
    uint32_t* const visible = buffer.visible.data();
    const uint32_t* const triangle = buffer.triangle.data();
    size_t visible_count = 0;
    for (int ly = buffer.touched_y0; ly <= buffer.touched_y1; ++ly) {
        const uint32_t row_begin = (uint32_t(ly) * kTileSize + uint32_t(buffer.touched_x0)) * kSamples;
        const uint32_t row_end = (uint32_t(ly) * kTileSize + uint32_t(buffer.touched_x1) + 1) * kSamples;
        for (uint32_t at = row_begin; at < row_end; ++at) {
            visible[visible_count] = at;
            visible_count += triangle[at] != kNoTriangle;
        }
    }
    buffer.visible_count = visible_count;
    if (frame.method == ShadingMethod::Gouraud && !frame.needs_position && !frame.passes) {
        interpolate_vertex_colors(frame, chunks, lit, buffer);
        return;
    }
    const auto& positions = frame.mesh.positions;
    TriangleMeshView no_uv = frame.view;  // Phong's samples' uv (and its derivatives): textured_point
    no_uv.texcoords = nullptr;
    Material scratch;
    uint32_t scratch_material = MaterialVertexSplit::kNoMaterial;
    SurfacePoint point;  // a textured sample's, made once: each sample sets what it uses
    // Phong: the last triangle whose material is constant (most samples' triangle is the one
    // before theirs), so its samples need no look-up of their material.
    uint32_t constant_id = kNoTriangle, constant_material = 0;
    for (size_t v = 0; v < visible_count; ++v) {
        const uint32_t at = visible[v];
        const uint32_t id = triangle[at];
        if (frame.method == ShadingMethod::Phong && id == constant_id) {
            buffer.material[at] = constant_material;
            continue;
        }
        const Chunk& chunk = chunks[chunk_of(id)];
        const ShadeTriangle& s = chunk.shade[local_of(id)];
        const uint32_t t = s.source_triangle();
        const uint32_t* tri = &frame.mesh.indices[3 * t];
        const bool back = frame.two_sided && !s.front();
        uint32_t material = 0;
        if (frame.method == ShadingMethod::Phong) {
            material = frame.scene.mesh.material_ids[t];
            buffer.material[at] = material;
            // A constant material's samples are interpolated and lit by light_samples, a
            // register's worth at a time.
            if (!(frame.any_textured && frame.textured[material])) {
                constant_id = id, constant_material = material;
                continue;
            }
        }
        // The sample's screen-space barycentrics (textured_point's footprint needs them) and
        // the weights of the mesh triangle's own vertices, from the raster stage's edge values.
        float screen_b[3];
        const Vec3 lambda = vertex_weights(frame, s, clipped_weights(chunk, s), buffer.e1[at], buffer.e2[at], screen_b);
        if (frame.method == ShadingMethod::Phong) {
            // A textured sample has its own parameters: shaded here, one at a time.
            const TrianglePoint surface = triangle_point(no_uv, tri, lambda);
            if (frame.needs_position) buffer.position[at] = surface.position;
            point.position = surface.position;
            point.normal = surface.normal;
            point.back = back;
            point.has_frame = false;
            point.texture = textured_point(frame, vertices, chunk, local_of(id), screen_b, t, surface.position);
            point.texture.vertex_color = vertex_color_at(vertex_colors(frame), tri, lambda);
            const Material& constants = frame.scene.materials[material];
            if (constants.textures.perturbs_normal() && frame.scene.mesh.triangle_has_texcoords(t))
                set_triangle_frame(frame, tri, lambda, point);
            // One copy of the material per run of its samples, whose textured parameters each
            // sample overwrites.
            if (material != scratch_material) scratch = constants, scratch_material = material;
            keep(frame, shade(frame, point, constants, &scratch), &buffer.color[at],
                 frame.passes ? &buffer.terms[at] : nullptr);
            continue;
        }
        if (frame.needs_position) buffer.position[at] = barycentric(positions[tri[0]], positions[tri[1]], positions[tri[2]], lambda);
        if (frame.method == ShadingMethod::Gouraud) {
            const int side = back ? 1 : 0;
            const auto& vc = lit.vertex_color[side];
            buffer.color[at] = barycentric(vc[tri[0]], vc[tri[1]], vc[tri[2]], lambda);
            if (frame.passes) {
                const auto& vt = lit.vertex_terms[side];
                auto mix = [&](Color LightingTerms::*part) {
                    return barycentric(vt[tri[0]].*part, vt[tri[1]].*part, vt[tri[2]].*part, lambda);
                };
                buffer.terms[at] = {mix(&LightingTerms::emission), mix(&LightingTerms::ambient),
                                    mix(&LightingTerms::diffuse), mix(&LightingTerms::specular),
                                    mix(&LightingTerms::reflection)};
            }
        } else {
            buffer.color[at] = lit.flat_color[t];
            if (frame.passes) buffer.terms[at] = lit.flat_terms[t];
        }
    }
}

}  // namespace

void shade_gouraud_tile(const Frame& frame, const std::vector<Chunk>& chunks, const LitColors& lit, const TileRect& rect,
                        const TileBuffers& buffer, Image& image) {
    const Color background = frame.scene.output.background;
    const int tile_w = rect.x1 - rect.x0 + 1, tile_h = rect.y1 - rect.y0 + 1;
    const uint32_t* const triangle = buffer.triangle.data();
    const float* const e1_of = buffer.e1.data();
    const float* const e2_of = buffer.e2.data();
    // As locals: the colour stores might otherwise alias them, and they would be reloaded.
    const int x0 = buffer.touched_x0, x1 = buffer.touched_x1, y0 = buffer.touched_y0, y1 = buffer.touched_y1;
    uint32_t cached = kNoTriangle;
    GouraudTriangle g{};
    for (int ly = 0; ly < tile_h; ++ly) {
        Color* const out = &image.at(rect.x0, rect.y0 + ly);
        if (ly < y0 || ly > y1) {
            std::fill_n(out, tile_w, background);
            continue;
        }
        std::fill_n(out, x0, background);
        std::fill_n(out + x1 + 1, tile_w - x1 - 1, background);
        for (int lx = x0; lx <= x1; ++lx) {
            const uint32_t at = uint32_t(ly) * kTileSize + uint32_t(lx);
            const uint32_t id = triangle[at];
            if (id == kNoTriangle) {
                out[lx] = background;
                continue;
            }
            // A run of kLanes pixels of one triangle (a large triangle's rows) on lanes; looked
            // for only from a triangle's second pixel on (a dense mesh's triangles mostly
            // cover one or two).
            if (id != cached) {
                g = gouraud_triangle(frame, chunks, lit, cached = id);
            } else if (!g.clipped && lx + kLanes - 1 <= x1 && triangle[at + kLanes - 1] == id &&
                       run_of(triangle + at, id)) {
                gouraud_colors(frame, g, e1_of + at, e2_of + at, out + lx);
                lx += kLanes - 1;
                continue;
            }
            out[lx] = gouraud_color(frame, g, e1_of[at], e2_of[at]);
        }
    }
}

// Phong: the lighting model at kLanes samples of one material at a time (a short run is
// padded with copies of its last sample, whose results are dropped); a textured material's
// samples one by one, each with its own parameters (shaded already, by interpolate_samples).
namespace {

// The points of a run of kLanes visible samples (visible[first..], padded): interpolate_samples'
// arithmetic for Phong (vertex_weights, then triangle_point's position and unit normal, turned
// to the side drawn), the same operations lane by lane, so the same bits; each lane reads its
// own triangle's records. A clipped triangle's weights are the scalar vertex_weights'.
void phong_points(const Frame& frame, const std::vector<Chunk>& chunks, const TileBuffers& buffer, size_t first,
                  size_t last, Vec3Of<FloatLanes>& position, Vec3Of<FloatLanes>& normal) {
    // Each triangle's values stored as floats once per run (neighbouring samples mostly share
    // one), in slot j of field[f], and permuted to the lanes by their slot numbers with AVX2
    // (without it, every lane is its own slot: a permute on two SSE registers costs more than
    // the stores it saves); either costs less than an insert per float.
    enum { kInvArea, kInvW0, kInvW1, kInvW2, kPosition = 4, kNormal = kPosition + 9, kFields = kNormal + 9 };
    alignas(64) float field[kFields][kLanes];
    alignas(64) float e1_of[kLanes], e2_of[kLanes];
    alignas(64) int32_t swapped_of[kLanes], back_of[kLanes], slot_of[kLanes];
    uint32_t clipped_lanes = 0;  // bit i: lane i's triangle was clipped
    Vec3 clipped_lambda[kLanes];
    const Vec3* const positions = frame.view.positions;
    const Vec3* const normals = frame.view.normals;
    [[maybe_unused]] uint32_t slot_id = kNoTriangle;
    int slots = 0;
    for (int i = 0; i < kLanes; ++i) {
        const uint32_t at = buffer.visible[std::min(first + size_t(i), last - 1)];
        const uint32_t id = buffer.triangle[at];
        const Chunk& chunk = chunks[chunk_of(id)];
        const ShadeTriangle& s = chunk.shade[local_of(id)];
        e1_of[i] = buffer.e1[at];
        e2_of[i] = buffer.e2[at];
        swapped_of[i] = s.swapped() ? -1 : 0;
        back_of[i] = frame.two_sided && !s.front() ? -1 : 0;
        if (s.clipped >= 0) {
            clipped_lanes |= 1u << i;
            clipped_lambda[i] = vertex_weights(frame, s, clipped_weights(chunk, s), e1_of[i], e2_of[i]);
        }
#if defined(__AVX2__)
        const bool new_slot = id != slot_id;  // a triangle the lane before did not have
        slot_id = id;
#else
        const bool new_slot = true;  // no permute: every lane its own slot
#endif
        if (new_slot) {
            const int j = slots++;
            field[kInvArea][j] = s.inv_area;
            for (int k = 0; k < 3; ++k) field[kInvW0 + k][j] = s.inv_w[k];
            const uint32_t* tri = &frame.mesh.indices[3 * size_t(s.source_triangle())];
            for (int k = 0; k < 3; ++k) {
                const Vec3& p = positions[tri[k]];
                field[kPosition + 3 * k][j] = p.x, field[kPosition + 3 * k + 1][j] = p.y, field[kPosition + 3 * k + 2][j] = p.z;
                const Vec3 n = normals ? normals[tri[k]] : Vec3{};
                field[kNormal + 3 * k][j] = n.x, field[kNormal + 3 * k + 1][j] = n.y, field[kNormal + 3 * k + 2][j] = n.z;
            }
        }
        slot_of[i] = slots - 1;
    }
    MaskLanes slot;
    __builtin_memcpy(&slot, slot_of, sizeof slot);
    auto lanes = [&](int f) {
        FloatLanes v;
        __builtin_memcpy(&v, field[f], sizeof v);
#if defined(__AVX2__)
        v = __builtin_shuffle(v, slot);
#endif
        return v;
    };
    auto floats = [](const float* of) {
        FloatLanes v;
        __builtin_memcpy(&v, of, sizeof v);
        return v;
    };
    auto mask = [](const int32_t* of) {
        MaskLanes m;
        __builtin_memcpy(&m, of, sizeof m);
        return m;
    };
    const FloatLanes e1 = floats(e1_of), e2 = floats(e2_of), inv_area = lanes(kInvArea);
    const FloatLanes inv_w[3] = {lanes(kInvW0), lanes(kInvW1), lanes(kInvW2)};
    const MaskLanes swapped = mask(swapped_of), back = mask(back_of);
    Vec3Of<FloatLanes> corner_position[3], corner_normal[3];
    for (int k = 0; k < 3; ++k) {
        corner_position[k] = {lanes(kPosition + 3 * k), lanes(kPosition + 3 * k + 1), lanes(kPosition + 3 * k + 2)};
        corner_normal[k] = {lanes(kNormal + 3 * k), lanes(kNormal + 3 * k + 1), lanes(kNormal + 3 * k + 2)};
    }
    // vertex_weights on lanes.
    FloatLanes b[3];
    screen_barycentrics(e1, e2, inv_area, b);
    if (frame.perspective_correct) perspective_barycentrics(inv_w, b);
    Vec3Of<FloatLanes> lambda{b[0], swapped ? b[2] : b[1], swapped ? b[1] : b[2]};
    for (int i = 0; i < kLanes; ++i)
        if (clipped_lanes & (1u << i))
            lambda.x[i] = clipped_lambda[i].x, lambda.y[i] = clipped_lambda[i].y, lambda.z[i] = clipped_lambda[i].z;
    // triangle_point on lanes: barycentric() and normalize() as math.h computes them.
    auto mix = [&](const Vec3Of<FloatLanes> corner[3]) {
        return corner[0] * lambda.x + corner[1] * lambda.y + corner[2] * lambda.z;
    };
    position = mix(corner_position);
    const Vec3Of<FloatLanes> n = mix(corner_normal);
    const FloatLanes length = square_root(dot(n, n));
    const MaskLanes nonzero = length > 0.0f;
    const FloatLanes inv_length = 1.0f / (nonzero ? length : FloatLanes{} + 1.0f);
    const Vec3Of<FloatLanes> unit{nonzero ? n.x * inv_length : FloatLanes{}, nonzero ? n.y * inv_length : FloatLanes{},
                                  nonzero ? n.z * inv_length : FloatLanes{}};
    normal = {back ? -unit.x : unit.x, back ? -unit.y : unit.y, back ? -unit.z : unit.z};
}

void light_samples(const Frame& frame, const std::vector<Chunk>& chunks, TileBuffers& buffer) {
    const size_t count = buffer.visible_count;
    for (size_t first = 0; first < count;) {
        const uint32_t material_id = buffer.material[buffer.visible[first]];
        // A constant material's run fills the lanes; a textured one's (shaded already, by
        // interpolate_samples) runs to its end.
        const size_t longest = frame.textured[material_id] ? count : size_t(kLanes);
        size_t last = first + 1;
        while (last < count && last - first < longest && buffer.material[buffer.visible[last]] == material_id) ++last;
        if (frame.textured[material_id]) {
            first = last;
            continue;
        }
        Vec3Of<FloatLanes> p, n;
        phong_points(frame, chunks, buffer, first, last, p, n);
        LightingTermsOf<FloatLanes> terms;
        const Vec3Of<FloatLanes> color = shade(frame, p, n, frame.scene.materials[material_id], frame.passes ? &terms : nullptr);
        for (size_t i = 0; i < last - first; ++i) {
            const uint32_t at = buffer.visible[first + i];
            if (frame.needs_position) buffer.position[at] = Vec3{p.x[i], p.y[i], p.z[i]};
            buffer.color[at] = {color.x[i], color.y[i], color.z[i]};
            if (frame.passes) buffer.terms[at] = lane(terms, int(i));
        }
        first = last;
    }
}

}  // namespace

// Gouraud: the lighting model at each vertex, clamped there as OpenGL does; kLanes at a
// time when the block has one untextured material.
void light_vertices(const Frame& frame, size_t v_begin, size_t v_end, const Vec3Of<FloatLanes>& block_positions,
                    LitColors& lit) {
    const auto& positions = frame.mesh.positions;
    const auto& normals = frame.mesh.normals;
    const auto& vertex_material = frame.mesh.vertex_material;
    bool one_material = v_end - v_begin == size_t(kLanes);
    for (size_t v = v_begin + 1; v < v_end && one_material; ++v)
        one_material = vertex_material[v] == vertex_material[v_begin];
    one_material = one_material && vertex_material[v_begin] != MaterialVertexSplit::kNoMaterial &&
                   !frame.textured[vertex_material[v_begin]];
    if (one_material) {
        const Vec3Of<FloatLanes>& p = block_positions;
        const Vec3Of<FloatLanes> n = load_interleaved3(&normals[v_begin].x);
        const Material& material = frame.scene.materials[vertex_material[v_begin]];
        for (int side = 0; side < frame.sides; ++side) {
            LightingTermsOf<FloatLanes> terms;
            const Vec3Of<FloatLanes> color = shade(frame, p, side == 0 ? n : -n, material, frame.passes ? &terms : nullptr);
            store_interleaved3(color, &lit.vertex_color[side][v_begin].x);
            if (frame.passes)
                for (int i = 0; i < kLanes; ++i) lit.vertex_terms[side][v_begin + i] = lane(terms, i);
        }
        return;
    }
    for (size_t v = v_begin; v < v_end; ++v) {
        if (vertex_material[v] == MaterialVertexSplit::kNoMaterial) continue;  // in no triangle: never drawn
        const Material& material = frame.scene.materials[vertex_material[v]];
        // Gouraud lights vertices, so a texture counts at the vertices alone: looked up at the
        // vertex's texture coordinate as a point sample, and interpolated with the colour.
        // Normal and bump maps tilt the vertex's normal there too, in the vertex's own frame.
        SurfacePoint point;
        point.position = positions[v];
        point.normal = normals[v];
        if (frame.textured[vertex_material[v]]) {
            point.texture = point_sample(frame.mesh.texcoords.empty() ? Vec2{0, 0} : frame.mesh.texcoords[v], positions[v],
                                         frame.mesh.colors.empty() ? Color(1.0f) : frame.mesh.colors[v]);
            if (material.textures.perturbs_normal() && !frame.vertex_derivatives.dp_du.empty())
                set_vertex_frame(frame, v, point);
        }
        for (int side = 0; side < frame.sides; ++side) {
            point.back = side == 1;
            keep(frame, shade(frame, point, material), &lit.vertex_color[side][v],
                 frame.passes ? &lit.vertex_terms[side][v] : nullptr);
        }
    }
}

// Flat: the lighting model once per triangle, at the centroid with the face normal, or at
// OpenGL's provoking vertex (the last one) with its normal.
void light_flat(const Frame& frame, size_t t, bool front, LitColors& lit) {
    const Material& material = frame.scene.materials[frame.scene.mesh.material_ids[t]];
    const uint32_t* tri = &frame.mesh.indices[3 * t];
    const auto& positions = frame.mesh.positions;
    const bool provoking = frame.shading.flat == FlatSource::ProvokingVertex;
    SurfacePoint point;
    if (provoking) {
        point.position = positions[tri[2]];
        point.normal = frame.mesh.normals[tri[2]];
    } else {
        const Vec3 &a = positions[tri[0]], &b = positions[tri[1]], &d = positions[tri[2]];
        point.position = (a + b + d) * (1.0f / 3.0f);
        point.normal = normalize(cross(b - a, d - a));
    }
    point.back = frame.two_sided && !front;
    if (frame.textured[frame.scene.mesh.material_ids[t]]) {
        // One colour per triangle, so its textures are point-sampled where it is lit, and its
        // normal and bump maps tilt the normal there (the triangle's frame at that point).
        Vec2 uv{0, 0};
        const bool has_texcoords = frame.scene.mesh.triangle_has_texcoords(t);
        if (has_texcoords) {
            const auto& tc = frame.mesh.texcoords;
            uv = provoking ? tc[tri[2]] : (tc[tri[0]] + tc[tri[1]] + tc[tri[2]]) * (1.0f / 3.0f);
        }
        // The vertex colour where the texture is looked up: the provoking vertex's, or the centroid's.
        Color color(1.0f);
        if (const Color* c = vertex_colors(frame))
            color = provoking ? c[tri[2]] : (c[tri[0]] + c[tri[1]] + c[tri[2]]) * (1.0f / 3.0f);
        point.texture = point_sample(uv, point.position, color);
        if (material.textures.perturbs_normal() && has_texcoords)
            set_triangle_frame(frame, tri, provoking ? Vec3{0, 0, 1} : Vec3{1, 1, 1} * (1.0f / 3.0f), point);
    }
    keep(frame, shade(frame, point, material), &lit.flat_color[t], frame.passes ? &lit.flat_terms[t] : nullptr);
}

void shade_samples(const Frame& frame, const VertexBuffers& vertices, const std::vector<Chunk>& chunks, const LitColors& lit,
                   TileBuffers& buffer) {
    // The sample count fixed at compile time, so the per-sample loops unroll.
    switch (frame.samples) {
        case 1: interpolate_samples<1>(frame, vertices, chunks, lit, buffer); break;
        case 4: interpolate_samples<4>(frame, vertices, chunks, lit, buffer); break;
        default: interpolate_samples<16>(frame, vertices, chunks, lit, buffer); break;
    }
    if (frame.method == ShadingMethod::Phong) light_samples(frame, chunks, buffer);
}

}  // namespace senca::raster
