#include "raster/tile_raster.h"

#include <algorithm>

namespace senca::raster {

namespace {

// Where part p of a block lies in a tile buffer, relative to the block's first entry: the
// block's rows are kRowEntries consecutive entries, kRowStride apart.
template <int kRowEntries, size_t kRowStride>
size_t part_offset(int p) {
    const int lane = p * kNativeLanes;
    return size_t(lane / kRowEntries) * kRowStride + size_t(lane % kRowEntries);
}
// A part's lanes from the buffer and back: whole rows, or a piece of one row. A part of
// several rows is put together in registers, one 16-byte row at a time: assembled through
// memory instead (row stores, then one wide load) the wide load cannot take its bytes from
// the pending narrow stores and waits for them to reach the cache, for every small triangle.
template <int kRowEntries, size_t kRowStride, class V, class T>
V load_part(const T* at) {
    constexpr int kRows = kNativeLanes > kRowEntries ? kNativeLanes / kRowEntries : 1;
    constexpr size_t kRowBytes = sizeof(V) / kRows;
    if constexpr (kRows > 1 && kRowBytes == 16 && sizeof(V) == 64) {
#if defined(__AVX512F__)
        auto row = [&](int r) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(at + r * kRowStride)); };
        __m512i v = _mm512_zextsi128_si512(row(0));
        v = _mm512_inserti32x4(v, row(1), 1);
        v = _mm512_inserti32x4(v, row(2), 2);
        v = _mm512_inserti32x4(v, row(3), 3);
        return V(v);
#endif
    } else if constexpr (kRows == 2 && kRowBytes == 16 && sizeof(V) == 32) {
#if defined(__AVX2__)
        auto row = [&](int r) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(at + r * kRowStride)); };
        return V(_mm256_inserti128_si256(_mm256_zextsi128_si256(row(0)), row(1), 1));
#endif
    }
    V lanes;
    for (int r = 0; r < kRows; ++r)
        __builtin_memcpy(reinterpret_cast<char*>(&lanes) + r * kRowBytes, at + r * kRowStride, kRowBytes);
    return lanes;
}
// (Stores need no such care: narrow loads of a wide store are served from it.)
template <int kRowEntries, size_t kRowStride, class V, class T>
void store_part(const V& lanes, T* at) {
    constexpr int kRows = kNativeLanes > kRowEntries ? kNativeLanes / kRowEntries : 1;
    constexpr size_t kRowBytes = sizeof(V) / kRows;
    for (int r = 0; r < kRows; ++r)
        __builtin_memcpy(at + r * kRowStride, reinterpret_cast<const char*>(&lanes) + r * kRowBytes, kRowBytes);
}

// The material of triangle `local` of the chunk when it has a cut-out mask, else null. A
// scene without masks answers without touching the triangle's records (this runs for every
// triangle of every tile).
const Material* cut_out_material(const Frame& frame, const Chunk& chunk, uint32_t local) {
    if (!frame.any_masked) return nullptr;
    const Material& material = frame.scene.materials[frame.scene.mesh.material_ids[chunk.shade[local].source_triangle()]];
    return alpha_masked(material) ? &material : nullptr;
}

// Whether a sample of a cut-out triangle, at edge values (e1, e2), lies on its surface
// (shading/surface.h, surface_present). Its texture coordinate and position are interpolated
// as interpolate_samples does (perspective-correct when the scene is), and the opacity is
// point-sampled (zero footprint: the base level of an image), so a cut-out's edge is as sharp
// as its texels and antialiased by the samples of a pixel.
bool sample_present(const Frame& frame, const Chunk& chunk, uint32_t local, const Material& material, float e1,
                    float e2) {
    const ShadeTriangle& s = chunk.shade[local];
    const Vec3 lambda = vertex_weights(frame, s, clipped_weights(chunk, s), e1, e2);
    const uint32_t t = s.source_triangle();
    const uint32_t* tri = &frame.mesh.indices[3 * t];
    ShadingPoint point;
    const auto& positions = frame.mesh.positions;
    const auto& texcoords = frame.mesh.texcoords;
    point.object_position = barycentric(positions[tri[0]], positions[tri[1]], positions[tri[2]], lambda);
    if (frame.scene.mesh.triangle_has_texcoords(t))
        point.lookup.uv = barycentric(texcoords[tri[0]], texcoords[tri[1]], texcoords[tri[2]], lambda);
    return surface_present(material, point);
}

// Window depth at a sample from its unbiased edge values; one expression for the block
// and the general path (and one for float and BlockFloats), so both give the same bits.
template <class F>
F depth_at(const RasterTriangle& s, F e1, F e2) {
    return s.z0 + e1 * s.dz1 + e2 * s.dz2;
}

// Coverage and depth of every triangle binned here, in submission order; each sample keeps
// its nearest triangle and that triangle's edge values there.
template <int kSamples>
void raster_tile_of(const Frame& frame, const VertexBuffers& vertices, const std::vector<Chunk>& chunks, int tile,
                    const TileRect& rect, TileBuffers& buffer) {
    constexpr int kBlock = block_pixels(kSamples);         // the block is kBlock x kBlock pixels
    constexpr int kRowEntries = kBlockLanes / kBlock;      // consecutive buffer entries per block row
    constexpr size_t kRowStride = size_t(kTileSize) * kSamples;
    // Clear what the previous tile touched: glClearDepth(1) (with GL_LESS), no triangle.
    for (int ly = buffer.touched_y0; ly <= buffer.touched_y1; ++ly) {
        const size_t from = (size_t(ly) * kTileSize + size_t(buffer.touched_x0)) * kSamples;
        const size_t count = size_t(buffer.touched_x1 - buffer.touched_x0 + 1) * kSamples;
        std::fill_n(buffer.depth.begin() + from, count, 1.0f);
        std::fill_n(buffer.triangle.begin() + from, count, kNoTriangle);
    }
    float* const depth = buffer.depth.data();
    uint32_t* const triangle = buffer.triangle.data();
    float* const e1_of = buffer.e1.data();
    float* const e2_of = buffer.e2.data();
    // The union of the records' pixel bounds, clipped to the tile once at the end (the union of
    // the clipped bounds is the clipped union).
    int bounds_x0 = rect.x1 + 1, bounds_y0 = rect.y1 + 1, bounds_x1 = rect.x0 - 1, bounds_y1 = rect.y0 - 1;
    // The frame's switches as locals: the compiler would otherwise reload them after every
    // store to the buffers.
    const bool block_path = frame.block_path, any_masked = frame.any_masked;
    for (size_t c = 0; c < frame.chunk_count; ++c) {
        const Chunk& chunk = chunks[c];
        // The start of a later chunk's records for this tile, a cache miss each otherwise.
        if (c + 2 < frame.chunk_count) {
            const std::vector<RasterTriangle>& ahead = chunks[c + 2].bins[tile];
            // The first records' lines (a 48-byte record may end in the next line).
            if (!ahead.empty()) __builtin_prefetch(ahead.data());
            if (ahead.size() > 1) __builtin_prefetch(ahead.data() + 1);
        }
        for (const RasterTriangle& s : chunk.bins[tile]) {
            const uint32_t local = s.local();
            const uint32_t id = triangle_id(c, local);
            const int x0 = std::max(int(s.px0), rect.x0), x1 = std::min(int(s.px1), rect.x1);
            const int y0 = std::max(int(s.py0), rect.y0), y1 = std::min(int(s.py1), rect.y1);
            bounds_x0 = std::min(bounds_x0, int(s.px0));
            bounds_x1 = std::max(bounds_x1, int(s.px1));
            bounds_y0 = std::min(bounds_y0, int(s.py0));
            bounds_y1 = std::max(bounds_y1, int(s.py1));
            // A cut-out material's triangles take the general path, which tests alpha per sample.
            const Material* const mask = any_masked ? cut_out_material(frame, chunk, local) : nullptr;
            // The depth test and the writes of part p of a block (its first entry at `first`):
            // the samples inside that are nearer keep this triangle and its edge values.
            auto depth_test_part = [&](int p, size_t first, NativeInts inside, NativeInts e1_int, NativeInts e2_int) {
                const NativeFloats e1 = __builtin_convertvector(e1_int, NativeFloats);
                const NativeFloats e2 = __builtin_convertvector(e2_int, NativeFloats);
                const NativeFloats z = depth_at(s, e1, e2);
                const size_t at = first + part_offset<kRowEntries, kRowStride>(p);
                const NativeFloats old_depth = load_part<kRowEntries, kRowStride, NativeFloats>(depth + at);
                const NativeInts pass = inside & (z < old_depth);
                if (!any_lane(pass)) return;
                // The shade stage reads this triangle's record soon after: fetch it now.
                __builtin_prefetch(&chunk.shade[local]);
                store_part<kRowEntries, kRowStride>(NativeFloats(pass ? z : old_depth), depth + at);
                const NativeInts old_triangle = load_part<kRowEntries, kRowStride, NativeInts>(triangle + at);
                store_part<kRowEntries, kRowStride>(NativeInts(pass ? NativeInts{} + int32_t(id) : old_triangle),
                                                     triangle + at);
                const NativeFloats old_e1 = load_part<kRowEntries, kRowStride, NativeFloats>(e1_of + at);
                store_part<kRowEntries, kRowStride>(NativeFloats(pass ? e1 : old_e1), e1_of + at);
                const NativeFloats old_e2 = load_part<kRowEntries, kRowStride, NativeFloats>(e2_of + at);
                store_part<kRowEntries, kRowStride>(NativeFloats(pass ? e2 : old_e2), e2_of + at);
            };
            const uint32_t coverage = s.coverage();
            if (kSamples == 1 && coverage != 0 && block_path && !mask) {
                // A tiny triangle whose block (at its first pixel) lies in this tile: setup found
                // the samples it covers, and only E_1 and E_2 are left to evaluate.
                const size_t first = size_t(s.py0 - rect.y0) * kTileSize + size_t(s.px0 - rect.x0);
                const BlockLayout& layout = frame.block_layout;
                const int part_hi = layout.last_part_of_row[s.py1 - s.py0];
                const int32_t at1 = s.edges.at_corner[1], at2 = s.edges.at_corner[2];
                const int32_t a1 = s.edges.a[1], b1 = s.edges.b[1], a2 = s.edges.a[2], b2 = s.edges.b[2];
                for (int p = 0; p <= part_hi; ++p) {
                    const NativeInts inside = (layout.tiny_bit.part[p] & int32_t(coverage)) != 0;
                    if (!any_lane(inside)) continue;
                    const NativeInts ox = layout.offset_x.part[p], oy = layout.offset_y.part[p];
                    depth_test_part(p, first, inside, at1 + a1 * ox + b1 * oy, at2 + a2 * ox + b2 * oy);
                }
                continue;
            }
            if (block_path && s.takes_block_path() && !mask) {
                // The block path: all samples of a block at once; blocks stay inside the
                // tile's buffer (which is whole tiles even at the image's edge).
                for_each_block(block_edges(s), s.px0, s.py0, frame.block_layout, x0, x1, y0, y1, rect.x0 + kTileSize,
                               rect.y0 + kTileSize, [&](const BlockCoverage& cover, int bx, int by) {
                    const size_t first = (size_t(by - rect.y0) * kTileSize + size_t(bx - rect.x0)) * kSamples;
                    for (int p = cover.part_lo; p <= cover.part_hi; ++p)
                        if (any_lane(cover.inside.part[p]))
                            depth_test_part(p, first, cover.inside.part[p], cover.e1.part[p], cover.e2.part[p]);
                });
                continue;
            }
            // A block-path record holds its edges, not its vertices (the union's other member):
            // those come from its shade record.
            TriangleVertices v;
            if (s.takes_block_path())
                screen_vertices(frame, vertices, chunk, chunk.shade[local], v.x, v.y);
            else
                v = s.vertices;
            const EdgeFunctions edges(v.x, v.y);
            for_each_covered_sample_of<kSamples>(
                edges, frame.pattern, x0, x1, y0, y1, [&](int px, int py, int i, int64_t, int64_t edge1, int64_t edge2) {
                    const size_t at = (size_t(py - rect.y0) * kTileSize + size_t(px - rect.x0)) * kSamples + i;
                    const float e1 = float(edge1), e2 = float(edge2);
                    const float z = depth_at(s, e1, e2);
                    // The alpha test discards a cut-out sample before it writes depth (its
                    // result does not depend on the order; the depth compare is cheaper first).
                    if (z < depth[at] && (!mask || sample_present(frame, chunk, local, *mask, e1, e2))) {
                        depth[at] = z;
                        triangle[at] = id;
                        e1_of[at] = e1;
                        e2_of[at] = e2;
                    }
                });
        }
    }
    // Nothing binned here: an empty rectangle (x0 > x1), as before any record.
    buffer.touched_x0 = std::max(bounds_x0, rect.x0) - rect.x0, buffer.touched_x1 = std::min(bounds_x1, rect.x1) - rect.x0;
    buffer.touched_y0 = std::max(bounds_y0, rect.y0) - rect.y0, buffer.touched_y1 = std::min(bounds_y1, rect.y1) - rect.y0;
}

}  // namespace

void raster_tile(const Frame& frame, const VertexBuffers& vertices, const std::vector<Chunk>& chunks, int tile,
                 const TileRect& rect, TileBuffers& buffer) {
    // The sample count fixed at compile time, so the per-sample loops unroll.
    switch (frame.samples) {
        case 1: raster_tile_of<1>(frame, vertices, chunks, tile, rect, buffer); break;
        case 4: raster_tile_of<4>(frame, vertices, chunks, tile, rect, buffer); break;
        default: raster_tile_of<16>(frame, vertices, chunks, tile, rect, buffer); break;
    }
}

}  // namespace senca::raster
