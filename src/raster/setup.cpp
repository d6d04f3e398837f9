#include "raster/setup.h"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <cstddef>

#include "core/parallel.h"
#include "raster/shade.h"
#include "raster/vertex_stage.h"

namespace senca::raster {

namespace {

// Screen-linear interpolation across a clipped triangle: clipping gives the new vertices
// their clip-space (perspective-correct) weights, but screen-linear shading needs the weights
// of their screen positions in the projected original triangle, or the pieces of a triangle
// cut at the guard band would each interpolate differently. Only defined when the whole
// triangle lies in front of the eye (all w > 0); otherwise the clip-space weights stay.
void screen_linear_weights(const Vec4& a, const Vec4& b, const Vec4& c, ClipVertex* polygon, int n) {
    if (!(a.w > 0 && b.w > 0 && c.w > 0)) return;
    double x0 = double(a.x) / a.w, y0 = double(a.y) / a.w;
    double x1 = double(b.x) / b.w, y1 = double(b.y) / b.w;
    double x2 = double(c.x) / c.w, y2 = double(c.y) / c.w;
    double area = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0);
    if (area == 0) return;
    for (int k = 0; k < n; ++k) {
        double px = double(polygon[k].position.x) / polygon[k].position.w;
        double py = double(polygon[k].position.y) / polygon[k].position.w;
        double w1 = ((px - x0) * (y2 - y0) - (py - y0) * (x2 - x0)) / area;
        double w2 = ((x1 - x0) * (py - y0) - (y1 - y0) * (px - x0)) / area;
        polygon[k].source_bary = {float(1 - w1 - w2), float(w1), float(w2)};
    }
}

// Makes room for at least n triangles in the chunk (sizes only grow, so a later frame
// allocates nothing).
void reserve_setups(Chunk& chunk, size_t n) {
    if (chunk.shade.size() >= n) return;
    chunk.shade.resize(std::max(n, chunk.shade.size() * 3 / 2));
}

struct EmitContext {
    int32_t offset_min_x, offset_min_y, offset_max_x, offset_max_y;  // the sample points' extent in a pixel
    int last_x, last_y;  // the viewport's last pixel
    int tiles_x;
    Culling cull;
    bool one_sample;  // one sample per pixel, at offset_min (= offset_max)
    std::vector<RasterTriangle>* bins;  // the chunk's, per tile
    const Frame& frame;
    LitColors& lit;  // flat: the colours of the triangles lit in setup
};

// The pixels with a sample point inside a bounding box [min_x, max_x] x [min_y, max_y]
// (1/256 pixel), clipped to the viewport: px*256 + offset in [min_x, max_x] (arithmetic
// shift = floor). For one triangle (I = int32_t) or a register's worth (I = NativeInts).
template <class I>
void pixel_bounds(const EmitContext& context, I min_x, I max_x, I min_y, I max_y, I& px0, I& px1, I& py0,
                         I& py1) {
    auto larger = [](I a, I b) { return a > b ? a : b; };
    auto smaller = [](I a, I b) { return a < b ? a : b; };
    px0 = larger(-((context.offset_max_x - min_x) >> kSubpixelBits), I{});
    py0 = larger(-((context.offset_max_y - min_y) >> kSubpixelBits), I{});
    px1 = smaller((max_x - context.offset_min_x) >> kSubpixelBits, I{} + context.last_x);
    py1 = smaller((max_y - context.offset_min_y) >> kSubpixelBits, I{} + context.last_y);
}

// -1 where the block path's block at pixel (px0, py0) lies in one tile: the raster stage then
// takes a tiny triangle's coverage as it is (RasterTriangle::coverage).
template <class I>
I block_in_tile(I px0, I py0) {
    constexpr int kLast = kTileSize - block_pixels(1);  // the last block corner within a tile
    return as_mask((px0 & (kTileSize - 1)) <= kLast) & as_mask((py0 & (kTileSize - 1)) <= kLast);
}

// Files a raster record in the bin of every tile it touches.
__attribute__((always_inline)) inline void bin_record(const EmitContext& context, const RasterTriangle& r) {
    const int tx0 = r.px0 >> kTileBits, tx1 = r.px1 >> kTileBits;
    const int ty0 = r.py0 >> kTileBits, ty1 = r.py1 >> kTileBits;
    if (tx0 == tx1 && ty0 == ty1) {
        context.bins[ty0 * context.tiles_x + tx0].push_back(r);
    } else {
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) context.bins[ty * context.tiles_x + tx].push_back(r);
    }
}

// Stores an emitted triangle: its shade record, its raster record (r, all but its index in
// the chunk) in the bin of every tile it touches; flat lighting once per mesh triangle. A
// clipped one (bary given) keeps its screen vertices x, y with its clipping weights.
__attribute__((always_inline)) inline void store_triangle(const EmitContext& context, Chunk& chunk, size_t t,
                                                   RasterTriangle& r, float inv_area, const float inv_w[3],
                                                   bool swapped, bool front, const Vec3* bary, const int32_t* x,
                                                   const int32_t* y, bool& flat_done) {
    const uint32_t i = chunk.count++;
    r.tag |= i;
    ShadeTriangle& sh = chunk.shade[i];
    sh.inv_area = inv_area;
    sh.inv_w[0] = inv_w[0], sh.inv_w[1] = inv_w[1], sh.inv_w[2] = inv_w[2];
    sh.source = uint32_t(t) | (swapped ? ShadeTriangle::kSwapped : 0) | (front ? ShadeTriangle::kFront : 0);
    sh.clipped = -1;
    if (bary) {
        sh.clipped = int32_t(chunk.clipped.size());
        ClippedTriangle& clipped = chunk.clipped.emplace_back();
        clipped.bary = {bary[0], bary[swapped ? 2 : 1], bary[swapped ? 1 : 2]};
        std::copy_n(x, 3, clipped.x);
        std::copy_n(y, 3, clipped.y);
    }
    if (context.frame.method == ShadingMethod::Flat && !flat_done) {
        light_flat(context.frame, t, front, context.lit);
        flat_done = true;
    }
    bin_record(context, r);
}

// Emits one screen triangle of mesh triangle t; bary is null for an unclipped triangle.
// Inlined: it runs once per triangle, and most calls have no clipped weights.
__attribute__((always_inline)) inline void emit(const EmitContext& context, Chunk& chunk, size_t t, const ScreenVertex& a,
                                         ScreenVertex b, ScreenVertex d, const Vec3* bary, bool& flat_done) {
    const int32_t xs[3] = {a.x, b.x, d.x}, ys[3] = {a.y, b.y, d.y};
    int64_t area = signed_area(xs, ys);
    if (area == 0) return;  // degenerate on screen: covers no sample
    bool front = area < 0;  // counter-clockwise with y up is clockwise with y down
    if (context.cull == Culling::Back && !front) return;
    if (context.cull == Culling::Front && front) return;
    bool swapped = false;
    if (area < 0) {
        std::swap(b, d);
        area = -area;
        swapped = true;
    }
    const int32_t min_x = std::min({a.x, b.x, d.x}), max_x = std::max({a.x, b.x, d.x});
    const int32_t min_y = std::min({a.y, b.y, d.y}), max_y = std::max({a.y, b.y, d.y});
    // A sliver between sample points covers none and stops here.
    int32_t px0, px1, py0, py1;
    pixel_bounds(context, min_x, max_x, min_y, max_y, px0, px1, py0, py1);
    if (px0 > px1 || py0 > py1) return;
    const float inv_area = 1.0f / float(area);
    RasterTriangle r;
    const int32_t x[3] = {a.x, b.x, d.x}, y[3] = {a.y, b.y, d.y};
    r.z0 = a.z;
    r.dz1 = (b.z - a.z) * inv_area;
    r.dz2 = (d.z - a.z) * inv_area;
    r.px0 = int16_t(px0), r.py0 = int16_t(py0), r.px1 = int16_t(px1), r.py1 = int16_t(py1);
    const bool block_path = max_x - min_x < kSmallTriangleExtent && max_y - min_y < kSmallTriangleExtent;
    if (block_path) {
        int32_t at_corner[3], edge_a[3], edge_b[3], bias[3];
        edges_at_corner<int32_t>(x, y, px0 * kSubpixelScale, py0 * kSubpixelScale, at_corner, edge_a, edge_b, bias);
        int32_t coverage = 0;
        if (context.one_sample &&
            !tiny_triangle_coverage<kTinySpan, int32_t>(at_corner, edge_a, edge_b, bias, px0, px1, py0, py1,
                                                        context.offset_min_x, context.offset_min_y, coverage))
            return;
        set_edges(r, at_corner, edge_a, edge_b, bias);
        r.tag |= uint32_t(coverage & block_in_tile(px0, py0)) << RasterTriangle::kCoverageShift;
    } else {
        std::copy_n(x, 3, r.vertices.x);
        std::copy_n(y, 3, r.vertices.y);
        r.tag = 0;
    }
    const float inv_w[3] = {a.inv_w, b.inv_w, d.inv_w};
    store_triangle(context, chunk, t, r, inv_area, inv_w, swapped, front, bary, x, y, flat_done);
}

// Sets up kNativeLanes triangles from t at once on SIMD lanes: emit's arithmetic for a group
// whose every triangle either lies outside one view-volume plane or needs no clipping and
// spreads less than kSmallTriangleExtent (so twice its area fits int32); the same records,
// bit for bit (the same integers, the same float operations), stored in the same order.
// For any other group it stores nothing and returns false: its triangles go one by one.
// (One triangle at a time, a dense mesh's setup is mostly waiting on its division and on
// branches that data decides.)
bool set_up_lanes(const EmitContext& context, const VertexBuffers& vertices, Chunk& chunk, size_t t) {
    const Frame& frame = context.frame;
    using I = NativeInts;
    using F = NativeFloats;
    const uint32_t* const first = frame.mesh.indices.data() + 3 * t;  // corner k of lane l: first[3 * l + k]
    // Lanes not wholly outside one plane. In a frame where no vertex needs clipping every
    // vertex has a screen position, so the outcodes need not be read: a triangle outside
    // the viewport then has no pixels in its bounds, and is dropped there.
    I live = I{} - 1;
    if (vertices.any_needs_clip.load(std::memory_order_relaxed)) {
        I corner_of_lane;  // where lane l's vertex indices start, from triangle t's
        for (int l = 0; l < kNativeLanes; ++l) corner_of_lane[l] = 3 * l;
        I code[3];
        for (int k = 0; k < 3; ++k)
            code[k] = gather_bytes(vertices.outcode.data(),
                                   gather_lanes(reinterpret_cast<const int32_t*>(first) + k, corner_of_lane));
        live = (code[0] & code[1] & code[2] & int32_t(kOutsidePlanes)) == 0;
        if (any_lane(live & (((code[0] | code[1] | code[2]) & int32_t(kNeedsClip)) != 0))) return false;
    }
    static_assert(sizeof(ScreenVertex) == 4 * sizeof(int32_t));
    const int32_t* const screen = reinterpret_cast<const int32_t*>(vertices.screen.data());
    I x[3], y[3];
    F z[3], inv_w[3];
    for (int k = 0; k < 3; ++k) {
        I field[4];  // the corner's screen vertices: x, y, z, 1/w
        load_records4(screen, first + k, 3, field);
        // Zero on the other lanes: their vertices have no screen position.
        x[k] = field[0] & live;
        y[k] = field[1] & live;
        z[k] = F(field[2]);
        inv_w[k] = F(field[3]);
    }
    auto min3 = [](I a, I b, I c) { const I m = a < b ? a : b; return m < c ? m : c; };
    auto max3 = [](I a, I b, I c) { const I m = a > b ? a : b; return m > c ? m : c; };
    const I min_x = min3(x[0], x[1], x[2]), max_x = max3(x[0], x[1], x[2]);
    const I min_y = min3(y[0], y[1], y[2]), max_y = max3(y[0], y[1], y[2]);
    if (any_lane((max_x - min_x >= kSmallTriangleExtent) | (max_y - min_y >= kSmallTriangleExtent))) return false;
    // From here emit's steps, lane by lane.
    const I signed_area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    const I front = signed_area < 0;
    I keep = live & (signed_area != 0);
    if (context.cull == Culling::Back) keep &= front;
    if (context.cull == Culling::Front) keep &= ~front;
    const I swapped = front;  // negative area: vertices 1 and 2 exchanged
    const I x1 = swapped ? x[2] : x[1], x2 = swapped ? x[1] : x[2];
    const I y1 = swapped ? y[2] : y[1], y2 = swapped ? y[1] : y[2];
    const F z1 = swapped ? z[2] : z[1], z2 = swapped ? z[1] : z[2];
    const F inv_w1 = swapped ? inv_w[2] : inv_w[1], inv_w2 = swapped ? inv_w[1] : inv_w[2];
    const I area = swapped ? -signed_area : signed_area;
    I px0, px1, py0, py1;
    pixel_bounds(context, min_x, max_x, min_y, max_y, px0, px1, py0, py1);
    keep &= (px0 <= px1) & (py0 <= py1);
    if (!any_lane(keep)) return true;
    const F inv_area = 1.0f / __builtin_convertvector(keep ? area : I{} + 1, F);
    const F dz1 = (z1 - z[0]) * inv_area, dz2 = (z2 - z[0]) * inv_area;
    const I xs[3] = {x[0], x1, x2}, ys[3] = {y[0], y1, y2};
    I at_corner[3], edge_a[3], edge_b[3], bias[3];
    edges_at_corner<I>(xs, ys, px0 * kSubpixelScale, py0 * kSubpixelScale, at_corner, edge_a, edge_b, bias);
    I coverage = I{};
    if (context.one_sample)
        keep &= tiny_triangle_coverage<kTinySpan, I>(at_corner, edge_a, edge_b, bias, px0, px1, py0, py1,
                                                     context.offset_min_x, context.offset_min_y, coverage);
    // The kept lanes' records, their words made on lanes and transposed into place, then
    // filed in lane order as store_triangle files one: the chunk's next index in the tag, the
    // shade record, the bins. (Extracted word by word, the records cost a setup as much again.)
    static_assert(sizeof(RasterTriangle) == 12 * sizeof(int32_t) && offsetof(RasterTriangle, edges.a) == 12 &&
                  offsetof(RasterTriangle, z0) == 24 && offsetof(RasterTriangle, px0) == 36 &&
                  offsetof(RasterTriangle, tag) == 44);
    static_assert(sizeof(ShadeTriangle) == 6 * sizeof(int32_t) && offsetof(ShadeTriangle, inv_w) == 4 &&
                  offsetof(ShadeTriangle, source) == 16 && offsetof(ShadeTriangle, clipped) == 20);
    auto pack16 = [](I low, I high) { return (low & 0xffff) | (high << 16); };  // two int16 fields, low first
    auto bits = [](F f) { return I(f); };
    // emit's tag: set_edges' with the coverage.
    I tag = (I{} + int32_t(RasterTriangle::kBlockPath)) | ((coverage & block_in_tile(px0, py0)) << RasterTriangle::kCoverageShift);
    for (int k = 0; k < 3; ++k) tag |= bias[k] & int32_t(1u << (RasterTriangle::kBiasShift + k));
    const I raster_words[12] = {at_corner[0],          at_corner[1],          at_corner[2],
                                pack16(edge_a[0], edge_a[1]), pack16(edge_a[2], edge_b[0]), pack16(edge_b[1], edge_b[2]),
                                bits(z[0]),            bits(dz1),             bits(dz2),
                                pack16(px0, py0),      pack16(px1, py1),      tag};
    alignas(64) RasterTriangle staged[kNativeLanes];
    for (int q = 0; q < 3; ++q)
        store_records4(raster_words + 4 * q, reinterpret_cast<int32_t*>(staged) + 4 * q, sizeof(RasterTriangle) / 4);
    const I shade_words[4] = {bits(inv_area), bits(inv_w[0]), bits(inv_w1), bits(inv_w2)};
    alignas(64) ShadeTriangle staged_shade[kNativeLanes];
    store_records4(shade_words, reinterpret_cast<int32_t*>(staged_shade), sizeof(ShadeTriangle) / 4);
    I lane_index;
    for (int l = 0; l < kNativeLanes; ++l) lane_index[l] = l;
    alignas(64) int32_t source_of[kNativeLanes];
    const I source = (int32_t(t) + lane_index) | (swapped & int32_t(ShadeTriangle::kSwapped)) |
                     (front & int32_t(ShadeTriangle::kFront));
    __builtin_memcpy(source_of, &source, sizeof source_of);
    // Each lane's bin where it touches one tile (bin_record's test on lanes), -1 elsewhere.
    const I tile_x = px0 >> kTileBits, tile_y = py0 >> kTileBits;
    const I one_tile = as_mask(tile_x == (px1 >> kTileBits)) & as_mask(tile_y == (py1 >> kTileBits));
    const I bin = one_tile ? tile_y * context.tiles_x + tile_x : I{} - 1;
    alignas(64) int32_t bin_of[kNativeLanes];
    __builtin_memcpy(bin_of, &bin, sizeof bin_of);
    // As locals: the records' stores might otherwise alias them, and they would be reloaded.
    uint32_t count = chunk.count;
    ShadeTriangle* const shade = chunk.shade.data();
    const bool flat = frame.method == ShadingMethod::Flat;
    for (uint32_t kept = lane_bits(keep); kept != 0; kept &= kept - 1) {
        const int l = __builtin_ctz(kept);
        const uint32_t i = count++;
        ShadeTriangle& sh = shade[i];
        __builtin_memcpy(&sh, &staged_shade[l], 4 * sizeof(float));  // inv_area, inv_w
        sh.source = uint32_t(source_of[l]);
        sh.clipped = -1;
        if (flat) light_flat(frame, t + size_t(l), (uint32_t(source_of[l]) & ShadeTriangle::kFront) != 0, context.lit);
        RasterTriangle& r = staged[l];
        r.tag |= i;
        if (bin_of[l] >= 0)
            context.bins[bin_of[l]].push_back(r);
        else
            bin_record(context, r);
    }
    chunk.count = count;
    return true;
}

// Sets up chunk c of the mesh's triangles into chunks[c].
void set_up_chunk(const Frame& frame, const VertexBuffers& vertices, std::vector<Chunk>& chunks, size_t c,
                  LitColors& lit) {
    Chunk& chunk = chunks[c];
    chunk.count = 0;
    chunk.clipped.clear();
    chunk.bins.resize(size_t(frame.tile_count));
    for (std::vector<RasterTriangle>& bin : chunk.bins) bin.clear();
    const size_t t_begin = c * kChunkTriangles, t_end = std::min(frame.triangle_count, t_begin + kChunkTriangles);
    // Room for every triangle of the chunk unclipped; clipping makes more, so it grows there.
    reserve_setups(chunk, t_end - t_begin);
    const ClipPlane planes[kMaxClipPlanes] = {{0, 0, 1, 1},  {0, 0, -1, 1},  {1, 0, 0, frame.guard_x},
                                              {-1, 0, 0, frame.guard_x}, {0, 1, 0, frame.guard_y}, {0, -1, 0, frame.guard_y}};
    // The frame's constants as locals: the compiler then keeps them in registers instead of
    // reloading them after every store of a record (which might alias a member).
    const EmitContext context{frame.sample_offset_min.x, frame.sample_offset_min.y, frame.sample_offset_max.x, frame.sample_offset_max.y,
                              frame.width - 1, frame.height - 1, frame.tiles_x, frame.shading.cull, frame.samples == 1, chunk.bins.data(),
                              frame, lit};
    const uint32_t* const indices = frame.mesh.indices.data();
    const uint8_t* const outcode = vertices.outcode.data();
    const ScreenVertex* const screen = vertices.screen.data();
    size_t group_end = t_begin;  // triangles before it were set up on lanes
    for (size_t t = t_begin; t < t_end; ++t) {
        if (t == group_end && frame.lane_setup && t + kNativeLanes <= t_end) {
            // A group on lanes where it can be; otherwise its triangles one by one below.
            group_end = t + kNativeLanes;
            if (set_up_lanes(context, vertices, chunk, t)) {
                t = group_end - 1;
                continue;
            }
        }
        const uint32_t* tri = &indices[3 * t];
        const uint8_t c0 = outcode[tri[0]], c1 = outcode[tri[1]], c2 = outcode[tri[2]];
        if (c0 & c1 & c2 & kOutsidePlanes) continue;  // all outside one plane
        bool flat_done = false;
        if (!((c0 | c1 | c2) & kNeedsClip)) {
            emit(context, chunk, t, screen[tri[0]], screen[tri[1]], screen[tri[2]], nullptr, flat_done);
            continue;
        }
        ClipVertex polygon[kMaxClipVertices];
        const Vec4 &a = vertices.clip[tri[0]], &b = vertices.clip[tri[1]], &d = vertices.clip[tri[2]];
        int n = clip_triangle(a, b, d, planes, kMaxClipPlanes, polygon);
        if (n < 3) continue;
        reserve_setups(chunk, chunk.count + size_t(n - 2) + (t_end - t - 1));
        ScreenVertex projected[kMaxClipVertices];
        for (int k = 0; k < n; ++k) projected[k] = project(frame, polygon[k].position);
        if (!frame.perspective_correct) screen_linear_weights(a, b, d, polygon, n);
        for (int k = 1; k + 1 < n; ++k) {
            Vec3 bary[3] = {polygon[0].source_bary, polygon[k].source_bary, polygon[k + 1].source_bary};
            emit(context, chunk, t, projected[0], projected[k], projected[k + 1], bary, flat_done);
        }
    }
}

}  // namespace

void run_setup_stage(const Frame& frame, const VertexBuffers& vertices, std::vector<Chunk>& chunks, LitColors& lit) {
    if (frame.method == ShadingMethod::Flat) {
        lit.flat_color.resize(frame.triangle_count);
        if (frame.passes) lit.flat_terms.resize(frame.triangle_count);
    }
    chunks.resize(frame.chunk_count);
    parallel::parallel_for(tbb::blocked_range<size_t>(0, frame.chunk_count, 1), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t c = r.begin(); c != r.end(); ++c) set_up_chunk(frame, vertices, chunks, c, lit);
    });
}

}  // namespace senca::raster
