// The rasterizer's frame: the records the stages hand each other (llvmpipe's lp_scene.h), the
// buffers they live in between frames, and the constants of one frame that every stage reads.
//
//   vertex_stage.h  mesh -> VertexBuffers (clip and screen positions, outcodes); Gouraud: LitColors per vertex
//   setup.h         VertexBuffers -> Chunk records binned by tile; flat: LitColors per triangle
//   tile_raster.h   a tile's bins -> TileBuffers (per sample: the nearest triangle, its depth, edge values)
//   shade.h         TileBuffers -> a colour (and the lighting terms) per visible sample
//   resolve.h       TileBuffers -> the image's pixels (fog, the mean of the samples, the background)
//
// Internal to src/raster/: nothing outside the rasterizer includes it.
#pragma once

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/color.h"
#include "core/parallel.h"
#include "raster/clip.h"
#include "raster/edge_functions.h"
#include "raster/material_split.h"
#include "raster/sample_pattern.h"
#include "raster/shadow_maps.h"
#include "raster/small_triangle.h"
#include "scene/scene.h"
#include "shading/fog.h"
#include "shading/lighting.h"
#include "shading/lighting_lanes.h"
#include "shading/surface.h"

namespace senca {

class EnvironmentMap;

namespace raster {

// 128x128-pixel tiles: on the million-triangle sphere a Gouraud frame about 4 % faster than
// with 64x64 (fewer triangles binned to two tiles, fewer bins to start per tile); Phong
// frames within a few per cent either way. In the ThreadSanitizer build 32x32, and chunks of
// 1024 triangles (below), so that the threaded tests' small scenes, which it runs 20-30 times
// slower, still give every thread several tiles and chunks.
constexpr int kTileBits = parallel::kThreadSanitizer ? 5 : 7;
constexpr int kTileSize = 1 << kTileBits;
constexpr uint32_t kNoTriangle = 0xffffffffu;
// Triangles are set up in fixed chunks (not one per thread) so that binning, and with it
// every tile's triangle order, is the same whatever the thread count.
constexpr size_t kChunkTriangles = parallel::kThreadSanitizer ? 1024 : 16384;
// A visible sample remembers its triangle as one 32-bit id: its chunk and its index in the
// chunk (triangle_id, chunk_of, local_of). Clipping makes at most kMaxClipVertices - 2
// triangles of one, so a chunk's indices stay below 2^kLocalBits.
constexpr int kLocalBits = 17;
static_assert(kChunkTriangles * (kMaxClipVertices - 2) < (size_t(1) << kLocalBits));
constexpr size_t kMaxTriangles = (size_t(1) << (32 - kLocalBits)) * kChunkTriangles - 1;
inline uint32_t triangle_id(size_t chunk, uint32_t local) { return uint32_t(chunk << kLocalBits) | local; }
inline uint32_t chunk_of(uint32_t id) { return id >> kLocalBits; }
inline uint32_t local_of(uint32_t id) { return id & ((1u << kLocalBits) - 1); }

// Screen coordinates stay within +-kGuardBandPixels of the viewport, so snapped positions
// fit 24 bits and edge functions (products of two differences) fit comfortably in int64.
constexpr float kGuardBandPixels = 8192.0f;

// Outcode bits: outside one of the six view-volume planes.
enum : uint8_t { kLeft = 1, kRight = 2, kBottom = 4, kTop = 8, kNear = 16, kFar = 32, kOutsidePlanes = 63 };
// With the outcode, one more bit: outside near, far or the guard band, so the vertex has no
// screen position and its triangles go through clipping.
constexpr uint8_t kNeedsClip = 64;

// A vertex projected to the screen: valid only when its clip position needed no clipping.
struct ScreenVertex {
    int32_t x, y;  // position in 1/256 pixel, y down
    float z;       // window depth in [0, 1]
    float inv_w;   // 1 / w_clip, for perspective-correct interpolation
};

// What the raster stage reads of a triangle on screen: written once in setup, read once per
// tile it touches, so kept to 48 bytes (the shade stage's part is separate, ShadeTriangle).
struct TriangleVertices {
    int32_t x[3], y[3];  // 1/256 pixel, y down, positive area
};
// A block-path triangle's edge functions at the top-left corner of its first pixel (px0, py0),
// as the block path takes them (BlockEdges; the bias is in the tag): set up in setup, a
// register's worth at a time, instead of per triangle and tile in the raster stage.
struct TriangleEdges {
    int32_t at_corner[3];
    int16_t a[3], b[3];  // |A_k|, |B_k| < kSmallTriangleExtent
};
struct RasterTriangle {
    // Which of the two is stored is told by takes_block_path(); only that one is read.
    union {
        TriangleVertices vertices;  // a triangle that does not take the block path
        TriangleEdges edges;        // one that does (its vertices: screen_vertices)
    };
    float z0, dz1, dz2;          // window depth: z0 + E_1 dz1 + E_2 dz2 at a sample
    int16_t px0, py0, px1, py1;  // covered pixels, inclusive, inside the viewport
    uint32_t tag;                // its index in the chunk (its ShadeTriangle's), kBlockPath, coverage, bias bits

    // Vertices within kSmallTriangleExtent: it may take the block path, and has edges.
    static constexpr uint32_t kBlockPath = 1u << 31;
    // Bit kBiasShift + k: edge k is not top or left (its bias is -1).
    static constexpr int kBiasShift = 28;
    // A block-path triangle of one sample per pixel whose pixels span at most kTinySpan x
    // kTinySpan, and whose block at (px0, py0) lies in one tile: bit kCoverageShift + dy *
    // kTinySpan + dx set where it covers the sample of pixel (px0 + dx, py0 + dy), as setup
    // found (tiny_triangle_coverage); all clear otherwise.
    static constexpr int kCoverageShift = kLocalBits;
    static constexpr uint32_t kLocalMask = (1u << kLocalBits) - 1;

    bool takes_block_path() const { return tag & kBlockPath; }
    uint32_t local() const { return tag & kLocalMask; }  // the index in its chunk
    uint32_t coverage() const { return (tag >> kCoverageShift) & ((1u << (kTinySpan * kTinySpan)) - 1); }
    int32_t bias(int k) const { return -int32_t((tag >> (kBiasShift + k)) & 1u); }
};
static_assert(RasterTriangle::kCoverageShift + kTinySpan * kTinySpan <= RasterTriangle::kBiasShift);
static_assert(sizeof(RasterTriangle) == 48);

// A block-path triangle's record: its edges, and kBlockPath with the bias bits in its tag (its
// local index is or-ed in when it is stored).
template <class T>
inline void set_edges(RasterTriangle& r, const T at_corner[3], const T a[3], const T b[3], const T bias[3]) {
    r.tag = RasterTriangle::kBlockPath;
    for (int k = 0; k < 3; ++k) {
        r.edges.at_corner[k] = at_corner[k];
        r.edges.a[k] = int16_t(a[k]);
        r.edges.b[k] = int16_t(b[k]);
        r.tag |= bias[k] ? 1u << (RasterTriangle::kBiasShift + k) : 0u;
    }
}
// And back: the block path's edges of a block-path triangle's record, at the corner of pixel
// (px0, py0).
inline BlockEdges block_edges(const RasterTriangle& r) {
    BlockEdges edges;
    for (int k = 0; k < 3; ++k) {
        edges.at_origin[k] = r.edges.at_corner[k];
        edges.a[k] = r.edges.a[k];
        edges.b[k] = r.edges.b[k];
        edges.bias[k] = r.bias(k);
    }
    return edges;
}

// What the shade stage reads of a triangle, once per visible sample.
struct ShadeTriangle {
    float inv_area;   // 1 / (twice the signed area), area in (1/256 pixel)^2
    float inv_w[3];   // 1 / w_clip, for perspective-correct interpolation
    uint32_t source;  // the mesh triangle it came from, and the flags below
    int32_t clipped;  // index into the chunk's barycentric table, or -1 when not clipped
    static constexpr uint32_t kSwapped = 1u << 31;  // vertices 1 and 2 were exchanged for positive area
    static constexpr uint32_t kFront = 1u << 30;    // counter-clockwise in NDC (OpenGL's GL_CCW)
    static constexpr uint32_t kSourceMask = kFront - 1;

    uint32_t source_triangle() const { return source & kSourceMask; }
    bool swapped() const { return source & kSwapped; }
    bool front() const { return source & kFront; }
};
static_assert(kMaxTriangles <= ShadeTriangle::kSourceMask);

// A clipped triangle's vertices: where they lie in the source triangle, and on screen.
struct ClippedTriangle {
    std::array<Vec3, 3> bary;  // source barycentrics of its vertices
    int32_t x[3], y[3];        // as its RasterTriangle's
};

// The triangles that one chunk of the mesh produced. The arrays keep their size (and the
// bins their capacity) between frames (count says how many entries are this frame's), so
// setup writes each record once instead of value-initialising it first.
struct Chunk {
    uint32_t count = 0;
    std::vector<ShadeTriangle> shade;
    std::vector<ClippedTriangle> clipped;
    // The raster records binned by tile as setup makes them (one copy per tile a triangle
    // touches, in submission order), so each tile reads the chunk's triangles as one stream.
    // (Records in submission order and a counting sort into tile order after the chunk cost
    // a second copy of every record.)
    std::vector<std::vector<RasterTriangle>> bins;
};

// The vertex stage's output.
struct VertexBuffers {
    std::vector<Vec4> clip;
    std::vector<ScreenVertex> screen;
    std::vector<uint8_t> outcode;  // and kNeedsClip
    std::atomic<bool> any_needs_clip{false};  // some vertex of this frame needs clipping
};

// The colours lit before the tiles: Gouraud's per vertex (vertex stage), flat's per mesh
// triangle (setup); with passes also their lighting terms.
struct LitColors {
    // Gouraud: the lit (and in classic mode clamped) colour of each vertex, front and back.
    std::vector<Color> vertex_color[2];
    std::vector<LightingTerms> vertex_terms[2];
    // Flat: one colour per mesh triangle.
    std::vector<Color> flat_color;
    std::vector<LightingTerms> flat_terms;
};

// A tile's visibility buffer: per sample the nearest triangle so far, its depth, and its
// edge values there (E_1, E_2: the screen-space barycentrics of vertices 1 and 2 times twice
// the area), kept for the shade stage.
struct TileBuffers {
    std::vector<float> depth;
    std::vector<uint32_t> triangle;
    std::vector<float> e1, e2;  // the edge values E_1, E_2 (times ShadeTriangle::inv_area: barycentrics)
    // The shade stage's per-sample values, and the list of visible samples in tile order.
    std::vector<uint32_t> visible;  // the first visible_count entries are this tile's
    size_t visible_count = 0;
    std::vector<Vec3> position;  // where fog needs it
    std::vector<uint32_t> material;
    std::vector<Color> color;
    std::vector<LightingTerms> terms;
    // The tile-local pixel rectangle the last tile's triangles touched: only it needs clearing
    // before the next tile, and only it holds samples to shade. Starts as the whole tile.
    int touched_x0 = 0, touched_y0 = 0, touched_x1 = kTileSize - 1, touched_y1 = kTileSize - 1;
};

struct TileRect {
    int x0, y0, x1, y1;  // the tile's pixels, inclusive
};

// Per-frame buffers, kept between frames so a second frame allocates (and page-faults) nothing.
struct FrameBuffers {
    VertexBuffers vertices;
    LitColors lit;
    std::vector<Chunk> chunks;
    tbb::enumerable_thread_specific<TileBuffers> tile_buffers;
    ShadowMaps shadows;  // drawn at the start of every frame
    // One arena for all frames: a fresh arena per frame makes TBB juggle workers between
    // the dying and the new one.
    std::unique_ptr<tbb::task_arena> arena;
    int arena_threads = -1;
};

// The constants of one frame, made from the scene and the options at its start; every stage
// reads them and none writes them.
struct Frame {
    const Scene& scene;
    const MaterialVertexSplit& mesh;          // the scene's mesh, split by material
    TriangleMeshView view;                    // mesh's arrays (shading/surface.h)
    const VertexDerivatives& vertex_derivatives;  // Gouraud's normal and bump maps; empty when unused
    const EnvironmentMap* environment;        // what mirrors reflect; the sky with an [environment]
    int width, height;
    SamplePattern pattern;
    BlockLayout block_layout;
    bool block_path;  // small triangles take the block path (RenderOptions::block_path)
    bool lane_setup;
    int samples;
    const ShadingSettings& shading;
    ShadingMethod method;
    bool two_sided, perspective_correct;
    bool needs_position;  // fog: the visible samples keep their world positions
    bool passes;
    int sides;
    LightingModel lighting;
    FogModel fog;
    Mat4 view_projection;
    size_t vertex_count, triangle_count;
    int tiles_x, tile_count;
    size_t chunk_count;
    float guard_x, guard_y;  // guard-band planes: x/w within +-guard_x keeps screen x within the band
    SampleOffset sample_offset_min{kSubpixelScale, kSubpixelScale}, sample_offset_max{0, 0};
    std::vector<uint8_t> textured;  // per material: has texture nodes
    bool any_textured = false;
    bool any_masked = false;  // some material is a cut-out (alpha_masked)

    Frame(const Scene& scene, const MaterialVertexSplit& mesh, const VertexDerivatives& vertex_derivatives,
          const EnvironmentMap* environment, const MaterialEnvironments& material_environments,
          const LightVisibility* shadows, bool block_path, bool lane_setup, bool passes);
};

// A shade record's clipped-piece table, or null.
inline const Vec3* clipped_weights(const Chunk& chunk, const ShadeTriangle& s) {
    return s.clipped >= 0 ? chunk.clipped[size_t(s.clipped)].bary.data() : nullptr;
}

// The weights of the mesh triangle's own vertices at a sample with edge values (e1, e2): the
// screen-space barycentrics (also written to screen_b when given), perspective-correct when
// the scene asks (attributes are linear in clip space, not on screen: interpolate b/w and
// renormalise; screen interpolation is the notes' linear I_a, I_b, I_p), then mapped through
// a clipped piece's barycentric table (null when unclipped) or the swap of vertices 1 and 2.
// Its two steps, for one sample (F = float) or a register's worth (F = FloatLanes), the same
// operations either way: the screen-space barycentrics b from the edge values, and b made
// perspective-correct with the vertices' 1/w.
template <class F>
inline void screen_barycentrics(F e1, F e2, F inv_area, F b[3]) {
    b[1] = e1 * inv_area;
    b[2] = e2 * inv_area;
    b[0] = 1.0f - b[1] - b[2];
}
template <class F>
inline void perspective_barycentrics(const F inv_w[3], F b[3]) {
    const F q0 = b[0] * inv_w[0], q1 = b[1] * inv_w[1], q2 = b[2] * inv_w[2];
    const F inv = 1.0f / (q0 + q1 + q2);
    b[0] = q0 * inv;
    b[1] = q1 * inv;
    b[2] = q2 * inv;
}
inline Vec3 vertex_weights(const Frame& frame, const ShadeTriangle& s, const Vec3* clipped, float e1, float e2,
                           float* screen_b = nullptr) {
    float b[3];
    screen_barycentrics(e1, e2, s.inv_area, b);
    if (screen_b) std::copy(b, b + 3, screen_b);
    if (frame.perspective_correct) perspective_barycentrics(s.inv_w, b);
    if (clipped) return clipped[0] * b[0] + clipped[1] * b[1] + clipped[2] * b[2];
    if (s.swapped()) return {b[0], b[2], b[1]};
    return {b[0], b[1], b[2]};
}

// A triangle's screen vertices as setup emitted them (its RasterTriangle's x, y): a clipped
// one's are kept with its clipping weights; an unclipped one's are its mesh vertices', with
// vertices 1 and 2 exchanged where setup exchanged them.
inline void screen_vertices(const Frame& frame, const VertexBuffers& vertices, const Chunk& chunk,
                            const ShadeTriangle& s, int32_t x[3], int32_t y[3]) {
    if (s.clipped >= 0) {
        const ClippedTriangle& clipped = chunk.clipped[size_t(s.clipped)];
        std::copy_n(clipped.x, 3, x);
        std::copy_n(clipped.y, 3, y);
        return;
    }
    const uint32_t* tri = &frame.mesh.indices[3 * size_t(s.source_triangle())];
    const bool swapped = s.swapped();
    for (int k = 0; k < 3; ++k) {
        const ScreenVertex& v = vertices.screen[tri[swapped && k > 0 ? 3 - k : k]];
        x[k] = v.x, y[k] = v.y;
    }
}

}  // namespace raster
}  // namespace senca
