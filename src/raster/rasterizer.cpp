#include "raster/rasterizer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "raster/clip.h"
#include "raster/edge_functions.h"
#include "raster/sample_pattern.h"
#include "raster/small_triangle.h"
#include "shading/environment_map.h"
#include "shading/fog.h"
#include "raster/shadow_maps.h"
#include "shading/lighting.h"
#include "shading/surface.h"

namespace senca {

namespace {

constexpr int kTileBits = 7;
// 128x128-pixel tiles: on the million-triangle sphere a Gouraud frame about 4 % faster than
// with 64x64 (fewer triangles binned to two tiles, fewer bins to start per tile); Phong
// frames within a few per cent either way.
constexpr int kTileSize = 1 << kTileBits;
constexpr uint32_t kNoTriangle = 0xffffffffu;
// Setup drops triangles covering no sample when their bounds span at most this many pixels
// (tiny_triangle_covers): 3 measured faster than 2 and 4 on the million-triangle sphere.
constexpr int kTinySpan = 3;
// Triangles are set up in fixed chunks (not one per thread) so that binning, and with it
// every tile's triangle order, is the same whatever the thread count.
constexpr size_t kChunkTriangles = 16384;
// A visible sample remembers its triangle as (chunk << kLocalBits) | index in the chunk;
// clipping makes at most kMaxClipVertices - 2 triangles of one, so a chunk stays below 2^17.
constexpr int kLocalBits = 17;
static_assert(kChunkTriangles * (kMaxClipVertices - 2) < (size_t(1) << kLocalBits));
constexpr size_t kMaxTriangles = (size_t(1) << (32 - kLocalBits)) * kChunkTriangles - 1;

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
// A small triangle's edge functions at the top-left corner of its first pixel (px0, py0),
// as the block path takes them (BlockEdges; the bias is in the tag): set up in setup, a
// register's worth at a time, instead of per triangle and tile in the raster stage.
struct TriangleEdges {
    int32_t at_corner[3];
    int16_t a[3], b[3];  // |A_k|, |B_k| < kSmallTriangleExtent
};
struct RasterTriangle {
    union {
        TriangleVertices vertices;  // a triangle that is not kSmall
        TriangleEdges edges;        // a kSmall one (its vertices: screen_vertices)
    };
    float z0, dz1, dz2;          // window depth: z0 + E_1 dz1 + E_2 dz2 at a sample
    int16_t px0, py0, px1, py1;  // covered pixels, inclusive, inside the viewport
    uint32_t tag;                // its index in the chunk (its ShadeTriangle's), kSmall and the bias bits
    // Vertices within kSmallTriangleExtent: it may take the block path, and has edges.
    static constexpr uint32_t kSmall = 1u << 31;
    // Bit kBiasShift + k: edge k is not top or left (its bias is -1).
    static constexpr int kBiasShift = 28;
    static constexpr uint32_t kIndexMask = (1u << kBiasShift) - 1;
};
static_assert(sizeof(RasterTriangle) == 48);

// What the shade stage reads of a triangle, once per visible sample.
struct ShadeTriangle {
    float inv_area;   // 1 / (twice the signed area), area in (1/256 pixel)^2
    float inv_w[3];   // 1 / w_clip, for perspective-correct interpolation
    uint32_t source;  // the mesh triangle it came from, and the flags below
    int32_t clipped;  // index into the chunk's barycentric table, or -1 when not clipped
    static constexpr uint32_t kSwapped = 1u << 31;  // vertices 1 and 2 were exchanged for positive area
    static constexpr uint32_t kFront = 1u << 30;    // counter-clockwise in NDC (OpenGL's GL_CCW)
    static constexpr uint32_t kSourceMask = kFront - 1;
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

// A tile's visibility buffer: per sample the nearest triangle so far, its depth, and its
// edge values there (the screen-space barycentrics of vertices 1 and 2 times the area), kept
// for the shade stage.
struct TileBuffers {
    std::vector<float> depth;
    std::vector<uint32_t> triangle;
    std::vector<float> w1, w2;  // the edge values E_1, E_2 (times 1/area: barycentrics)
    // The shade stage's per-sample values, and the list of visible samples in tile order.
    std::vector<uint32_t> visible;  // the first visible_count entries are this tile's
    size_t visible_count = 0;
    std::vector<Vec3> position, normal;
    std::vector<uint32_t> material;
    std::vector<ShadingPoint> point;  // Phong with textured materials: where their textures are looked up
    std::vector<Color> color;
    std::vector<LightingTerms> terms;
    // The tile-local pixel rectangle the last tile's triangles touched: only it needs clearing
    // before the next tile, and only it holds samples to shade. Starts as the whole tile.
    int touched_x0 = 0, touched_y0 = 0, touched_x1 = kTileSize - 1, touched_y1 = kTileSize - 1;
};

}  // namespace

// Per-frame buffers, kept between frames so a second frame allocates (and page-faults) nothing.
struct Rasterizer::Workspace {
    std::vector<Vec4> clip;
    std::vector<ScreenVertex> screen;
    std::vector<uint8_t> outcode;  // and kNeedsClip
    // Gouraud: the lit (and in classic mode clamped) colour of each vertex, front and back.
    std::vector<Color> vertex_color[2];
    std::vector<LightingTerms> vertex_terms[2];
    // Flat: one colour per mesh triangle.
    std::vector<Color> flat_color;
    std::vector<LightingTerms> flat_terms;
    std::vector<Chunk> chunks;
    tbb::enumerable_thread_specific<TileBuffers> tile_buffers;
    ShadowMaps shadows;  // drawn at the start of every frame
    // One arena for all frames: a fresh arena per frame makes TBB juggle workers between
    // the dying and the new one.
    std::unique_ptr<tbb::task_arena> arena;
    int arena_threads = -1;
};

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

}  // namespace

Rasterizer::Rasterizer(const Scene& scene) : scene_(scene), workspace_(std::make_unique<Workspace>()) {
    const Mesh& mesh = scene.mesh;
    if (!mesh.has_normals() && mesh.vertex_count() > 0) throw RenderError("mesh has no vertex normals");
    if (mesh.triangle_count() > kMaxTriangles)
        throw RenderError("too many triangles (" + std::to_string(mesh.triangle_count()) + "; at most " +
                          std::to_string(kMaxTriangles) + ")");
    environment_ = scene.environment ? std::make_unique<EnvironmentMap>(*scene.environment)
                                     : std::make_unique<EnvironmentMap>(scene.output.background);
    positions_ = mesh.positions;
    normals_ = mesh.normals;
    texcoords_ = mesh.has_texcoords() ? mesh.texcoords : std::vector<Vec2>(mesh.vertex_count());
    if (mesh.has_tangents()) tangents_ = mesh.tangents;
    indices_ = mesh.indices;
    vertex_material_.assign(mesh.vertex_count(), kNoTriangle);
    // Split vertices shared by triangles of different materials.
    std::unordered_map<uint64_t, uint32_t> copies;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        uint32_t material = mesh.material_ids[t];
        for (int k = 0; k < 3; ++k) {
            uint32_t& v = indices_[3 * t + k];
            if (vertex_material_[v] == kNoTriangle) vertex_material_[v] = material;
            if (vertex_material_[v] == material) continue;
            uint64_t key = (uint64_t(v) << 32) | material;
            auto [it, inserted] = copies.try_emplace(key, uint32_t(positions_.size()));
            if (inserted) {
                positions_.push_back(positions_[v]);
                normals_.push_back(normals_[v]);
                texcoords_.push_back(texcoords_[v]);
                if (!tangents_.empty()) tangents_.push_back(tangents_[v]);
                vertex_material_.push_back(material);
            }
            v = it->second;
        }
    }
    for (const Material& material : scene.materials) {
        const Environment* own = material.reflection_environment.get();
        if (!own || !own->has_image()) continue;
        bool known = false;
        for (const auto& entry : material_environment_table_) known = known || entry.first == own;
        if (known) continue;
        material_environments_.push_back(std::make_unique<EnvironmentMap>(*own));
        material_environment_table_.emplace_back(own, material_environments_.back().get());
    }
    // Gouraud lights the vertices, so its normal and bump maps need each vertex's surface frame:
    // the mean of its triangles' dP/du and dP/dv (equal on a flat, evenly mapped surface).
    const bool perturbs = std::any_of(scene.materials.begin(), scene.materials.end(),
                                      [](const Material& m) { return m.textures.perturbs_normal(); });
    if (perturbs && mesh.has_texcoords()) {
        vertex_dp_du_.assign(positions_.size(), Vec3{});
        vertex_dp_dv_.assign(positions_.size(), Vec3{});
        std::vector<int> count(positions_.size(), 0);
        for (size_t t = 0; t < mesh.triangle_count(); ++t) {
            if (!mesh.triangle_has_texcoords(t)) continue;
            const uint32_t* tri = &indices_[3 * t];
            Vec3 dp_du, dp_dv;
            position_derivatives(positions_[tri[0]], positions_[tri[1]], positions_[tri[2]], texcoords_[tri[0]],
                                 texcoords_[tri[1]], texcoords_[tri[2]], dp_du, dp_dv);
            if (!(length(cross(dp_du, dp_dv)) > 0)) continue;
            for (int k = 0; k < 3; ++k) {
                vertex_dp_du_[tri[k]] += dp_du;
                vertex_dp_dv_[tri[k]] += dp_dv;
                ++count[tri[k]];
            }
        }
        for (size_t v = 0; v < positions_.size(); ++v)
            if (count[v] > 1) {
                vertex_dp_du_[v] = vertex_dp_du_[v] * (1.0f / float(count[v]));
                vertex_dp_dv_[v] = vertex_dp_dv_[v] * (1.0f / float(count[v]));
            }
    }
}

Rasterizer::~Rasterizer() = default;

RenderOutput Rasterizer::render(const RenderOptions& options) const {
    RenderOutput output;
    render(options, output);
    return output;
}

// One frame: the constants every stage reads, and the stages as member functions.
class Rasterizer::FrameRenderer {
public:
    FrameRenderer(const Rasterizer& r, const RenderOptions& options, RenderOutput& output)
        : r_(r),
          scene_(r.scene_),
          options_(options),
          output_(output),
          ws_(*r.workspace_),
          width_(scene_.output.width),
          height_(scene_.output.height),
          pattern_(sample_pattern(scene_.output.samples)),
          block_layout_(pattern_),
          small_path_(options.block_path),
          lane_setup_(options.lane_setup),
          samples_(pattern_.count),
          shading_(scene_.shading),
          method_(shading_.method),
          two_sided_(shading_.two_sided),
          perspective_correct_(shading_.interpolation == Interpolation::Perspective),
          needs_position_(method_ == ShadingMethod::Phong || scene_.fog.mode != FogMode::None),
          passes_(options.passes),
          sides_(two_sided_ ? 2 : 1),
          lighting_(scene_, scene_.shadows.enabled ? &ws_.shadows : nullptr, r.environment_.get(), r.material_environment_table_),
          fog_(scene_.fog, scene_.camera),
          view_projection_(scene_.camera.projection_matrix(float(width_) / float(height_)) * scene_.camera.view()),
          vertex_count_(r.positions_.size()),
          triangle_count_(r.indices_.size() / 3),
          tiles_x_((width_ + kTileSize - 1) / kTileSize),
          tile_count_(tiles_x_ * ((height_ + kTileSize - 1) / kTileSize)),
          chunk_count_((triangle_count_ + kChunkTriangles - 1) / kChunkTriangles),
          // Guard-band planes: x/w within +-guard_x keeps screen x within the band.
          guard_x_(1.0f + 2.0f * kGuardBandPixels / float(width_)),
          guard_y_(1.0f + 2.0f * kGuardBandPixels / float(height_)) {
        // The extent of the sample points within a pixel, for tight bounding boxes.
        for (int i = 0; i < samples_; ++i) {
            const SampleOffset& o = pattern_.offsets[i];
            sample_offset_min_ = {std::min(sample_offset_min_.x, o.x), std::min(sample_offset_min_.y, o.y)};
            sample_offset_max_ = {std::max(sample_offset_max_.x, o.x), std::max(sample_offset_max_.y, o.y)};
        }
        // Which materials have textures: only their samples leave the constant-material lanes.
        textured_.resize(scene_.materials.size());
        for (size_t m = 0; m < scene_.materials.size(); ++m) {
            textured_[m] = !scene_.materials[m].textures.empty();
            any_textured_ = any_textured_ || textured_[m];
            any_masked_ = any_masked_ || alpha_masked(scene_.materials[m]);
        }
        ws_.clip.resize(vertex_count_);
        ws_.screen.resize(vertex_count_);
        ws_.outcode.resize(vertex_count_ + 3);  // gather_bytes reads up to 3 bytes past a vertex's
        if (method_ == ShadingMethod::Gouraud)
            for (int side = 0; side < sides_; ++side) {
                ws_.vertex_color[side].resize(vertex_count_);
                if (passes_) ws_.vertex_terms[side].resize(vertex_count_);
            }
        if (method_ == ShadingMethod::Flat) {
            ws_.flat_color.resize(triangle_count_);
            if (passes_) ws_.flat_terms.resize(triangle_count_);
        }
        ws_.chunks.resize(chunk_count_);
        for (Image* image : {&output.color, &output.ambient, &output.diffuse, &output.specular, &output.emission}) {
            if (image != &output.color && !passes_) continue;
            if (image->width != width_ || image->height != height_) *image = Image(width_, height_);
        }
    }

    void run() {
        if (!ws_.arena || ws_.arena_threads != options_.threads) {
            int concurrency = options_.threads > 0 ? options_.threads : int(tbb::task_arena::automatic);
            ws_.arena = std::make_unique<tbb::task_arena>(concurrency);
            ws_.arena_threads = options_.threads;
        }
        using Clock = std::chrono::steady_clock;
        auto ms_since = [](Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); };
        RenderStats& stats = output_.stats;
        stats = {};
        ws_.arena->execute([&] {
            auto start = Clock::now();
            if (scene_.shadows.enabled)
                ws_.shadows.build(scene_, r_.positions_, r_.indices_, r_.texcoords_, scene_.mesh.material_ids);
            stats.shadow_ms = ms_since(start);

            // Vertices go in blocks of kLanes at fixed offsets, so whether a vertex is lit in a
            // block or alone does not depend on how the work was split (the results are equal anyway).
            start = Clock::now();
            const size_t vertex_blocks = (vertex_count_ + kLanes - 1) / kLanes;
            tbb::parallel_for(tbb::blocked_range<size_t>(0, vertex_blocks, 256), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t block = r.begin(); block != r.end(); ++block) process_vertex_block(block);
            });
            stats.vertex_ms = ms_since(start);

            start = Clock::now();
            tbb::parallel_for(tbb::blocked_range<size_t>(0, chunk_count_, 1), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t c = r.begin(); c != r.end(); ++c) set_up_chunk(c);
            });
            stats.setup_ms = ms_since(start);
            for (const Chunk& chunk : ws_.chunks) stats.screen_triangles += chunk.count;

            start = Clock::now();
            std::atomic<int> tiles_done{0};
            tbb::parallel_for(tbb::blocked_range<int>(0, tile_count_, 1), [&](const tbb::blocked_range<int>& r) {
                TileBuffers& buffer = ws_.tile_buffers.local();
                prepare(buffer);
                for (int tile = r.begin(); tile != r.end(); ++tile) {
                    render_tile(tile, buffer);
                    int done = ++tiles_done;
                    if (options_.progress) options_.progress(float(done) / float(tile_count_));
                }
            });
            stats.tiles_ms = ms_since(start);
        });
    }

private:
    // ---- Vertex stage: clip coordinates, outcodes, screen positions; Gouraud lighting ----

    // Perspective division and the viewport transform (glViewport over the whole image,
    // glDepthRange(0, 1)), with y flipped so row 0 is the top; x, y snapped to 1/256 pixel
    // (rounded to nearest even; the guard band keeps them in range). For one clip position
    // (F = float) or kLanes of them (F = FloatLanes), with the same operations.
    template <class F, class I>
    void project_of(F x, F y, F z, F w, I& screen_x, I& screen_y, F& depth, F& inv_w) const {
        inv_w = 1.0f / w;
        const F sx = (x * inv_w + 1.0f) * 0.5f * float(width_);
        const F sy = (1.0f - y * inv_w) * 0.5f * float(height_);
        screen_x = round_to_int(sx * float(kSubpixelScale));
        screen_y = round_to_int(sy * float(kSubpixelScale));
        depth = (z * inv_w) * 0.5f + 0.5f;
    }
    ScreenVertex project(const Vec4& c) const {
        ScreenVertex v;
        project_of(c.x, c.y, c.z, c.w, v.x, v.y, v.z, v.inv_w);
        return v;
    }

    // A block of kLanes vertices on SIMD lanes (a short last block repeats its last vertex on
    // the spare lanes and keeps only its own): clip position, outcode, screen position.
    void process_vertex_block(size_t block) {
        const size_t v_begin = block * kLanes, v_end = std::min(vertex_count_, v_begin + kLanes);
        const int count = int(v_end - v_begin);
        static_assert(sizeof(Vec3) == 3 * sizeof(float) && sizeof(Vec4) == 4 * sizeof(float));
        static_assert(sizeof(ScreenVertex) == 4 * sizeof(float));
        const bool whole = count == kLanes;
        Vec3Of<FloatLanes> p;
        if (whole) {
            p = load_interleaved3(&r_.positions_[v_begin].x);
        } else {
            for (int i = 0; i < kLanes; ++i) {
                const Vec3& pi = r_.positions_[v_begin + size_t(std::min(i, count - 1))];
                p.x[i] = pi.x, p.y[i] = pi.y, p.z[i] = pi.z;
            }
        }
        // view_projection_ * (p, 1), the terms in Mat4 * Vec4's order.
        const Mat4& m = view_projection_;
        FloatLanes c[4];
        for (int row = 0; row < 4; ++row) c[row] = m.m[row][0] * p.x + m.m[row][1] * p.y + m.m[row][2] * p.z + m.m[row][3];
        const FloatLanes &x = c[0], &y = c[1], &z = c[2], &w = c[3];
        auto bit = [](MaskLanes outside, uint8_t plane) { return outside & int32_t(plane); };
        const MaskLanes code = bit(x < -w, kLeft) | bit(x > w, kRight) | bit(y < -w, kBottom) | bit(y > w, kTop) |
                               bit(z < -w, kNear) | bit(z > w, kFar);
        auto abs = [](FloatLanes a) { return a < 0.0f ? -a : a; };
        const MaskLanes outside_band = (abs(x) > guard_x_ * w) | (abs(y) > guard_y_ * w);
        const MaskLanes needs_clip = ((code & int32_t(kNear | kFar)) != 0) | outside_band | ~(w > 0.0f);
        MaskLanes screen_x, screen_y;
        FloatLanes depth, inv_w;
        project_of(x, y, z, w, screen_x, screen_y, depth, inv_w);
        bool any_needs_clip = false;
        for (int i = 0; i < count; ++i) {
            const size_t v = v_begin + size_t(i);
            any_needs_clip = any_needs_clip || needs_clip[i];
            ws_.outcode[v] = uint8_t(code[i] | (needs_clip[i] & kNeedsClip));
        }
        // The screen position is meaningless where the vertex needs clipping: its triangles
        // never read it.
        if (whole) {
            store_interleaved4(x, y, z, w, &ws_.clip[v_begin]);
            store_interleaved4(FloatLanes(screen_x), FloatLanes(screen_y), depth, inv_w, &ws_.screen[v_begin]);
        } else {
            for (int i = 0; i < count; ++i) {
                ws_.clip[v_begin + size_t(i)] = Vec4{x[i], y[i], z[i], w[i]};
                ws_.screen[v_begin + size_t(i)] = ScreenVertex{screen_x[i], screen_y[i], depth[i], inv_w[i]};
            }
        }
        if (any_needs_clip) any_needs_clip_.store(true, std::memory_order_relaxed);
        if (method_ == ShadingMethod::Gouraud) light_vertices(v_begin, v_end, p);
    }

    // Gouraud: the lighting model at each vertex, clamped there as OpenGL does; kLanes at a
    // time when the block has one untextured material.
    void light_vertices(size_t v_begin, size_t v_end, const Vec3Of<FloatLanes>& block_positions) {
        const auto& positions = r_.positions_;
        const auto& normals = r_.normals_;
        const auto& vertex_material = r_.vertex_material_;
        bool one_material = v_end - v_begin == size_t(kLanes);
        for (size_t v = v_begin + 1; v < v_end && one_material; ++v)
            one_material = vertex_material[v] == vertex_material[v_begin];
        one_material = one_material && vertex_material[v_begin] != kNoTriangle && !textured_[vertex_material[v_begin]];
        if (one_material) {
            const Vec3Of<FloatLanes>& p = block_positions;
            const Vec3Of<FloatLanes> n = load_interleaved3(&normals[v_begin].x);
            const Material& material = scene_.materials[vertex_material[v_begin]];
            for (int side = 0; side < sides_; ++side) {
                const LightingTermsOf<FloatLanes> lanes = lighting_.evaluate(p, side == 0 ? n : -n, material);
                store_interleaved3(lighting_.finish(lanes), &ws_.vertex_color[side][v_begin].x);
                if (passes_)
                    for (int i = 0; i < kLanes; ++i) ws_.vertex_terms[side][v_begin + i] = lane(lanes, i);
            }
            return;
        }
        for (size_t v = v_begin; v < v_end; ++v) {
            if (vertex_material[v] == kNoTriangle) continue;  // in no triangle: never drawn, no material
            const Material& constants = scene_.materials[vertex_material[v]];
            // Gouraud lights vertices, so a texture counts at the vertices alone: looked up at the
            // vertex's texture coordinate as a point sample, and interpolated with the colour.
            // Normal and bump maps tilt the vertex's normal there too, in the vertex's own frame.
            Material textured;
            Vec3 n = normals[v];
            if (textured_[vertex_material[v]]) {
                const ShadingPoint point = point_sample(r_.texcoords_[v], positions[v]);
                textured = material_at(constants, point);
                if (constants.textures.perturbs_normal() && !r_.vertex_dp_du_.empty())
                    n = vertex_mapped_normal(constants, point, v);
            }
            const Material& material = textured_[vertex_material[v]] ? textured : constants;
            for (int side = 0; side < sides_; ++side) {
                LightingTerms terms = lighting_.evaluate(positions[v], side == 0 ? n : -n, material);
                ws_.vertex_color[side][v] = lighting_.finish(terms);
                if (passes_) ws_.vertex_terms[side][v] = terms;
            }
        }
    }

    // ---- Setup stage: reject, clip, snap, cull; flat lighting; binning into tiles ----

    void set_up_chunk(size_t c) {
        Chunk& chunk = ws_.chunks[c];
        chunk.count = 0;
        chunk.clipped.clear();
        chunk.bins.resize(size_t(tile_count_));
        for (std::vector<RasterTriangle>& bin : chunk.bins) bin.clear();
        const size_t t_begin = c * kChunkTriangles, t_end = std::min(triangle_count_, t_begin + kChunkTriangles);
        // Room for every triangle of the chunk unclipped; clipping makes more, so it grows there.
        reserve_setups(chunk, t_end - t_begin);
        const ClipPlane planes[kMaxClipPlanes] = {{0, 0, 1, 1},  {0, 0, -1, 1},  {1, 0, 0, guard_x_},
                                                  {-1, 0, 0, guard_x_}, {0, 1, 0, guard_y_}, {0, -1, 0, guard_y_}};
        // The frame's constants as locals: the compiler then keeps them in registers instead of
        // reloading them after every store of a record (which might alias a member).
        const EmitContext context{sample_offset_min_.x, sample_offset_min_.y, sample_offset_max_.x, sample_offset_max_.y,
                                  width_ - 1, height_ - 1, tiles_x_, shading_.cull, samples_ == 1, chunk.bins.data()};
        const uint32_t* const indices = r_.indices_.data();
        const uint8_t* const outcode = ws_.outcode.data();
        const ScreenVertex* const screen = ws_.screen.data();
        size_t group_end = t_begin;  // triangles before it were set up on lanes
        for (size_t t = t_begin; t < t_end; ++t) {
            if (t == group_end && lane_setup_ && t + kPartLanes <= t_end) {
                // A group on lanes where it can be; otherwise its triangles one by one below.
                group_end = t + kPartLanes;
                if (set_up_lanes(context, chunk, t)) {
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
            const Vec4 &a = ws_.clip[tri[0]], &b = ws_.clip[tri[1]], &d = ws_.clip[tri[2]];
            int n = clip_triangle(a, b, d, planes, kMaxClipPlanes, polygon);
            if (n < 3) continue;
            reserve_setups(chunk, chunk.count + size_t(n - 2) + (t_end - t - 1));
            ScreenVertex projected[kMaxClipVertices];
            for (int k = 0; k < n; ++k) projected[k] = project(polygon[k].position);
            if (!perspective_correct_) screen_linear_weights(a, b, d, polygon, n);
            for (int k = 1; k + 1 < n; ++k) {
                Vec3 bary[3] = {polygon[0].source_bary, polygon[k].source_bary, polygon[k + 1].source_bary};
                emit(context, chunk, t, projected[0], projected[k], projected[k + 1], bary, flat_done);
            }
        }
    }

    // Makes room for at least n triangles in the chunk (sizes only grow, so a later frame
    // allocates nothing).
    static void reserve_setups(Chunk& chunk, size_t n) {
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
    };

    // Emits one screen triangle of mesh triangle t; bary is null for an unclipped triangle.
    // Inlined: it runs once per triangle, and most calls have no clipped weights.
    __attribute__((always_inline)) void emit(const EmitContext& context, Chunk& chunk, size_t t, const ScreenVertex& a,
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
        const bool small = max_x - min_x < kSmallTriangleExtent && max_y - min_y < kSmallTriangleExtent;
        if (small) {
            int32_t at_corner[3], edge_a[3], edge_b[3], bias[3];
            edges_at_corner<int32_t>(x, y, px0 * kSubpixelScale, py0 * kSubpixelScale, at_corner, edge_a, edge_b, bias);
            if (context.one_sample &&
                !tiny_triangle_covers<kTinySpan, int32_t>(at_corner, edge_a, edge_b, bias, px0, px1, py0, py1,
                                                          context.offset_min_x, context.offset_min_y))
                return;
            set_edges(r, at_corner, edge_a, edge_b, bias);
        } else {
            std::copy_n(x, 3, r.vertices.x);
            std::copy_n(y, 3, r.vertices.y);
            r.tag = 0;
        }
        const float inv_w[3] = {a.inv_w, b.inv_w, d.inv_w};
        store_triangle(context, chunk, t, r, inv_area, inv_w, swapped, front, bary, x, y, flat_done);
    }

    // The pixels with a sample point inside a bounding box [min_x, max_x] x [min_y, max_y]
    // (1/256 pixel), clipped to the viewport: px*256 + offset in [min_x, max_x] (arithmetic
    // shift = floor). For one triangle (I = int32_t) or a register's worth (I = PartInts).
    template <class I>
    static void pixel_bounds(const EmitContext& context, I min_x, I max_x, I min_y, I max_y, I& px0, I& px1, I& py0,
                             I& py1) {
        auto larger = [](I a, I b) { return a > b ? a : b; };
        auto smaller = [](I a, I b) { return a < b ? a : b; };
        px0 = larger(-((context.offset_max_x - min_x) >> kSubpixelBits), I{});
        py0 = larger(-((context.offset_max_y - min_y) >> kSubpixelBits), I{});
        px1 = smaller((max_x - context.offset_min_x) >> kSubpixelBits, I{} + context.last_x);
        py1 = smaller((max_y - context.offset_min_y) >> kSubpixelBits, I{} + context.last_y);
    }

    // A small triangle's record: its edges, and kSmall with the bias bits in its tag.
    template <class T>
    static void set_edges(RasterTriangle& r, const T at_corner[3], const T a[3], const T b[3], const T bias[3]) {
        r.tag = RasterTriangle::kSmall;
        for (int k = 0; k < 3; ++k) {
            r.edges.at_corner[k] = at_corner[k];
            r.edges.a[k] = int16_t(a[k]);
            r.edges.b[k] = int16_t(b[k]);
            r.tag |= bias[k] ? 1u << (RasterTriangle::kBiasShift + k) : 0u;
        }
    }
    // And back: the block path's edges of a small triangle's record, at the corner of pixel
    // (px0, py0).
    static BlockEdges block_edges(const RasterTriangle& r) {
        BlockEdges edges;
        for (int k = 0; k < 3; ++k) {
            edges.at_origin[k] = r.edges.at_corner[k];
            edges.a[k] = r.edges.a[k];
            edges.b[k] = r.edges.b[k];
            edges.bias[k] = -int32_t((r.tag >> (RasterTriangle::kBiasShift + k)) & 1u);
        }
        return edges;
    }

    // Stores an emitted triangle: its shade record, its raster record (r, all but its index in
    // the chunk) in the bin of every tile it touches; flat lighting once per mesh triangle. A
    // clipped one (bary given) keeps its screen vertices x, y with its clipping weights.
    __attribute__((always_inline)) void store_triangle(const EmitContext& context, Chunk& chunk, size_t t,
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
        if (method_ == ShadingMethod::Flat && !flat_done) {
            light_flat(t, front);
            flat_done = true;
        }
        const int tx0 = r.px0 >> kTileBits, tx1 = r.px1 >> kTileBits;
        const int ty0 = r.py0 >> kTileBits, ty1 = r.py1 >> kTileBits;
        if (tx0 == tx1 && ty0 == ty1) {
            context.bins[ty0 * context.tiles_x + tx0].push_back(r);
        } else {
            for (int ty = ty0; ty <= ty1; ++ty)
                for (int tx = tx0; tx <= tx1; ++tx) context.bins[ty * context.tiles_x + tx].push_back(r);
        }
    }

    // Sets up kPartLanes triangles from t at once on SIMD lanes: emit's arithmetic for a group
    // whose every triangle either lies outside one view-volume plane or needs no clipping and
    // spreads less than kSmallTriangleExtent (so twice its area fits int32); the same records,
    // bit for bit (the same integers, the same float operations), stored in the same order.
    // For any other group it stores nothing and returns false: its triangles go one by one.
    // (One triangle at a time, a dense mesh's setup is mostly waiting on its division and on
    // branches that data decides.)
    bool set_up_lanes(const EmitContext& context, Chunk& chunk, size_t t) {
        using I = PartInts;
        using F = PartFloats;
        I corner_of_lane;  // where lane l's vertex indices start, from triangle t's
        for (int l = 0; l < kPartLanes; ++l) corner_of_lane[l] = 3 * l;
        const int32_t* const first = reinterpret_cast<const int32_t*>(r_.indices_.data() + 3 * t);
        // The index stream, four groups ahead: gathers do not set the hardware prefetcher going.
        if (t + 5 * kPartLanes <= triangle_count_)
            for (int line = 0; line < 3 * kPartLanes; line += 16) __builtin_prefetch(first + 12 * kPartLanes + line);
        I vertex[3];
        for (int k = 0; k < 3; ++k) vertex[k] = gather_lanes(first + k, corner_of_lane);
        // Lanes not wholly outside one plane. In a frame where no vertex needs clipping every
        // vertex has a screen position, so the outcodes need not be read: a triangle outside
        // the viewport then has no pixels in its bounds, and is dropped there.
        I live = I{} - 1;
        if (any_needs_clip_.load(std::memory_order_relaxed)) {
            I code[3];
            for (int k = 0; k < 3; ++k) code[k] = gather_bytes(ws_.outcode.data(), vertex[k]);
            live = (code[0] & code[1] & code[2] & int32_t(kOutsidePlanes)) == 0;
            if (any_lane(live & (((code[0] | code[1] | code[2]) & int32_t(kNeedsClip)) != 0))) return false;
        }
        static_assert(sizeof(ScreenVertex) == 4 * sizeof(int32_t));
        const int32_t* const screen = reinterpret_cast<const int32_t*>(ws_.screen.data());
        I x[3], y[3];
        F z[3], inv_w[3];
        for (int k = 0; k < 3; ++k) {
            const I at = vertex[k] * 4;
            // Zero on the other lanes: their vertices have no screen position.
            x[k] = gather_lanes(screen, at) & live;
            y[k] = gather_lanes(screen + 1, at) & live;
            z[k] = F(gather_lanes(screen + 2, at));
            inv_w[k] = F(gather_lanes(screen + 3, at));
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
        const F w1 = swapped ? inv_w[2] : inv_w[1], w2 = swapped ? inv_w[1] : inv_w[2];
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
        if (context.one_sample)
            keep &= tiny_triangle_covers<kTinySpan, I>(at_corner, edge_a, edge_b, bias, px0, px1, py0, py1,
                                                       context.offset_min_x, context.offset_min_y);
        for (int l = 0; l < kPartLanes; ++l) {
            if (!keep[l]) continue;
            RasterTriangle r;
            const int32_t lane_at[3] = {at_corner[0][l], at_corner[1][l], at_corner[2][l]};
            const int32_t lane_a[3] = {edge_a[0][l], edge_a[1][l], edge_a[2][l]};
            const int32_t lane_b[3] = {edge_b[0][l], edge_b[1][l], edge_b[2][l]};
            const int32_t lane_bias[3] = {bias[0][l], bias[1][l], bias[2][l]};
            set_edges(r, lane_at, lane_a, lane_b, lane_bias);
            r.z0 = z[0][l];
            r.dz1 = dz1[l];
            r.dz2 = dz2[l];
            r.px0 = int16_t(px0[l]), r.py0 = int16_t(py0[l]), r.px1 = int16_t(px1[l]), r.py1 = int16_t(py1[l]);
            const float lane_inv_w[3] = {inv_w[0][l], w1[l], w2[l]};
            bool flat_done = false;
            store_triangle(context, chunk, t + size_t(l), r, inv_area[l], lane_inv_w, swapped[l] != 0, front[l] != 0,
                           nullptr, nullptr, nullptr, flat_done);
        }
        return true;
    }

    // Flat: the lighting model once per triangle, at the centroid with the face normal, or at
    // OpenGL's provoking vertex (the last one) with its normal.
    void light_flat(size_t t, bool front) {
        const Material& material = scene_.materials[scene_.mesh.material_ids[t]];
        const uint32_t* tri = &r_.indices_[3 * t];
        const auto& positions = r_.positions_;
        Vec3 p, n;
        if (shading_.flat == FlatSource::ProvokingVertex) {
            p = positions[tri[2]];
            n = r_.normals_[tri[2]];
        } else {
            const Vec3 &a = positions[tri[0]], &b = positions[tri[1]], &d = positions[tri[2]];
            p = (a + b + d) * (1.0f / 3.0f);
            n = normalize(cross(b - a, d - a));
        }
        if (textured_[scene_.mesh.material_ids[t]]) {
            // One colour per triangle, so its textures are point-sampled where it is lit, and its
            // normal and bump maps tilt the normal there (the triangle's frame at that point).
            Vec2 uv{0, 0};
            const bool has_texcoords = scene_.mesh.triangle_has_texcoords(t);
            const bool provoking = shading_.flat == FlatSource::ProvokingVertex;
            if (has_texcoords) {
                const auto& tc = r_.texcoords_;
                uv = provoking ? tc[tri[2]] : (tc[tri[0]] + tc[tri[1]] + tc[tri[2]]) * (1.0f / 3.0f);
            }
            const ShadingPoint point = point_sample(uv, p);
            if (material.textures.perturbs_normal() && has_texcoords)
                n = mapped_normal(material, point, n, tri, provoking ? Vec3{0, 0, 1} : Vec3{1, 1, 1} * (1.0f / 3.0f));
            if (two_sided_ && !front) n = -n;
            LightingTerms terms = lighting_.evaluate(p, n, material_at(material, point));
            ws_.flat_color[t] = lighting_.finish(terms);
            if (passes_) ws_.flat_terms[t] = terms;
            return;
        }
        if (two_sided_ && !front) n = -n;
        LightingTerms terms = lighting_.evaluate(p, n, material);
        ws_.flat_color[t] = lighting_.finish(terms);
        if (passes_) ws_.flat_terms[t] = terms;
    }

    // ---- Tile stage: raster, interpolate, light (Phong), fog and resolve ----

    void prepare(TileBuffers& buffer) const {
        const size_t tile_samples = size_t(kTileSize) * kTileSize * samples_;
        if (buffer.depth.size() != tile_samples) {
            buffer.touched_x0 = buffer.touched_y0 = 0;
            buffer.touched_x1 = buffer.touched_y1 = kTileSize - 1;
        }
        buffer.depth.resize(tile_samples);
        buffer.triangle.resize(tile_samples);
        buffer.w1.resize(tile_samples);
        buffer.w2.resize(tile_samples);
        buffer.visible.resize(tile_samples);
        buffer.color.resize(tile_samples);
        if (needs_position_) buffer.position.resize(tile_samples);
        if (method_ == ShadingMethod::Phong) {
            buffer.normal.resize(tile_samples);
            buffer.material.resize(tile_samples);
            if (any_textured_) buffer.point.resize(tile_samples);
        }
        if (passes_) buffer.terms.resize(tile_samples);
    }

    struct TileRect {
        int x0, y0, x1, y1;  // the tile's pixels, inclusive
    };

    void render_tile(int tile, TileBuffers& buffer) const {
        TileRect rect;
        rect.x0 = (tile % tiles_x_) * kTileSize;
        rect.y0 = (tile / tiles_x_) * kTileSize;
        rect.x1 = std::min(width_, rect.x0 + kTileSize) - 1;
        rect.y1 = std::min(height_, rect.y0 + kTileSize) - 1;
        // The sample count fixed at compile time, so the per-sample loops unroll.
        switch (samples_) {
            case 1: render_tile_of<1>(tile, rect, buffer); break;
            case 4: render_tile_of<4>(tile, rect, buffer); break;
            default: render_tile_of<16>(tile, rect, buffer); break;
        }
    }

    template <int kSamples>
    void render_tile_of(int tile, const TileRect& rect, TileBuffers& buffer) const {
        raster_tile<kSamples>(tile, rect, buffer);
        if (kSamples == 1 && method_ == ShadingMethod::Gouraud && !needs_position_ && !passes_ && !scene_.environment) {
            shade_gouraud_tile(rect, buffer);
            return;
        }
        interpolate_samples<kSamples>(rect, buffer);
        if (method_ == ShadingMethod::Phong) light_samples(buffer);
        resolve_tile<kSamples>(rect, buffer);
    }

    // Window depth at a sample from its unbiased edge values; one expression for the block
    // and the general path (and one for float and BlockFloats), so both give the same bits.
    template <class F>
    static F depth_at(const RasterTriangle& s, F w1, F w2) {
        return s.z0 + w1 * s.dz1 + w2 * s.dz2;
    }

    // Coverage and depth of every triangle binned here, in submission order; each sample keeps
    // its nearest triangle and that triangle's edge values there.
    template <int kSamples>
    void raster_tile(int tile, const TileRect& rect, TileBuffers& buffer) const {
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
        float* const w1_of = buffer.w1.data();
        float* const w2_of = buffer.w2.data();
        int touched_x0 = kTileSize, touched_y0 = kTileSize, touched_x1 = -1, touched_y1 = -1;
        for (size_t c = 0; c < chunk_count_; ++c) {
            const Chunk& chunk = ws_.chunks[c];
            // The start of a later chunk's records for this tile, a cache miss each otherwise.
            if (c + 2 < chunk_count_) {
                const std::vector<RasterTriangle>& ahead = ws_.chunks[c + 2].bins[tile];
                // The first records' lines (a 48-byte record may end in the next line).
                if (!ahead.empty()) __builtin_prefetch(ahead.data());
                if (ahead.size() > 1) __builtin_prefetch(ahead.data() + 1);
            }
            for (const RasterTriangle& s : chunk.bins[tile]) {
                const uint32_t local = s.tag & RasterTriangle::kIndexMask;
                const uint32_t id = uint32_t(c << kLocalBits) | local;
                const int x0 = std::max(int(s.px0), rect.x0), x1 = std::min(int(s.px1), rect.x1);
                const int y0 = std::max(int(s.py0), rect.y0), y1 = std::min(int(s.py1), rect.y1);
                touched_x0 = std::min(touched_x0, x0 - rect.x0);
                touched_x1 = std::max(touched_x1, x1 - rect.x0);
                touched_y0 = std::min(touched_y0, y0 - rect.y0);
                touched_y1 = std::max(touched_y1, y1 - rect.y0);
                // A cut-out material's triangles take the general path, which tests alpha per sample.
                const Material* const mask = cut_out_material(chunk, local);
                if (small_path_ && (s.tag & RasterTriangle::kSmall) && !mask) {
                    // The block path: all samples of a block at once; blocks stay inside the
                    // tile's buffer (which is whole tiles even at the image's edge).
                    for_each_block(block_edges(s), s.px0, s.py0, block_layout_, x0, x1, y0, y1, rect.x0 + kTileSize,
                                   rect.y0 + kTileSize, [&](const BlockCoverage& cover, int bx, int by) {
                        const size_t first = (size_t(by - rect.y0) * kTileSize + size_t(bx - rect.x0)) * kSamples;
                        for (int p = 0; p < kBlockParts; ++p) {
                            const PartInts inside = cover.inside.part[p];
                            if (!any_lane(inside)) continue;
                            const PartFloats w1 = __builtin_convertvector(cover.e1.part[p], PartFloats);
                            const PartFloats w2 = __builtin_convertvector(cover.e2.part[p], PartFloats);
                            const PartFloats z = depth_at(s, w1, w2);
                            const size_t at = first + part_offset<kRowEntries, kRowStride>(p);
                            const PartFloats old_depth = load_part<kRowEntries, kRowStride, PartFloats>(depth + at);
                            const PartInts pass = inside & (z < old_depth);
                            if (!any_lane(pass)) continue;
                            // The shade stage reads this triangle's record soon after: fetch it now.
                            __builtin_prefetch(&chunk.shade[local]);
                            store_part<kRowEntries, kRowStride>(PartFloats(pass ? z : old_depth), depth + at);
                            const PartInts old_triangle = load_part<kRowEntries, kRowStride, PartInts>(triangle + at);
                            store_part<kRowEntries, kRowStride>(PartInts(pass ? PartInts{} + int32_t(id) : old_triangle),
                                                                 triangle + at);
                            const PartFloats old_w1 = load_part<kRowEntries, kRowStride, PartFloats>(w1_of + at);
                            store_part<kRowEntries, kRowStride>(PartFloats(pass ? w1 : old_w1), w1_of + at);
                            const PartFloats old_w2 = load_part<kRowEntries, kRowStride, PartFloats>(w2_of + at);
                            store_part<kRowEntries, kRowStride>(PartFloats(pass ? w2 : old_w2), w2_of + at);
                        }
                    });
                    continue;
                }
                TriangleVertices v = s.vertices;
                if (s.tag & RasterTriangle::kSmall) screen_vertices(chunk, chunk.shade[local], v.x, v.y);
                const EdgeFunctions edges(v.x, v.y);
                for_each_covered_sample_of<kSamples>(
                    edges, pattern_, x0, x1, y0, y1, [&](int px, int py, int i, int64_t, int64_t e1, int64_t e2) {
                        const size_t at = (size_t(py - rect.y0) * kTileSize + size_t(px - rect.x0)) * kSamples + i;
                        const float w1 = float(e1), w2 = float(e2);
                        const float z = depth_at(s, w1, w2);
                        // The alpha test discards a cut-out sample before it writes depth (its
                        // result does not depend on the order; the depth compare is cheaper first).
                        if (z < depth[at] && (!mask || sample_present(chunk, local, *mask, w1, w2))) {
                            depth[at] = z;
                            triangle[at] = id;
                            w1_of[at] = w1;
                            w2_of[at] = w2;
                        }
                    });
            }
        }
        buffer.touched_x0 = touched_x0, buffer.touched_x1 = touched_x1;
        buffer.touched_y0 = touched_y0, buffer.touched_y1 = touched_y1;
    }

    // Where part p of a block lies in a tile buffer, relative to the block's first entry: the
    // block's rows are kRowEntries consecutive entries, kRowStride apart.
    template <int kRowEntries, size_t kRowStride>
    static size_t part_offset(int p) {
        const int lane = p * kPartLanes;
        return size_t(lane / kRowEntries) * kRowStride + size_t(lane % kRowEntries);
    }
    // A part's lanes from the buffer and back: whole rows, or a piece of one row. A part of
    // several rows is put together in registers, one 16-byte row at a time: assembled through
    // memory instead (row stores, then one wide load) the wide load cannot take its bytes from
    // the pending narrow stores and waits for them to reach the cache, for every small triangle.
    template <int kRowEntries, size_t kRowStride, class V, class T>
    static V load_part(const T* at) {
        constexpr int kRows = kPartLanes > kRowEntries ? kPartLanes / kRowEntries : 1;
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
    static void store_part(const V& lanes, T* at) {
        constexpr int kRows = kPartLanes > kRowEntries ? kPartLanes / kRowEntries : 1;
        constexpr size_t kRowBytes = sizeof(V) / kRows;
        for (int r = 0; r < kRows; ++r)
            __builtin_memcpy(at + r * kRowStride, reinterpret_cast<const char*>(&lanes) + r * kRowBytes, kRowBytes);
    }

    // A texture lookup at one point with no footprint (Gouraud's vertices, flat's one point).
    static ShadingPoint point_sample(Vec2 uv, const Vec3& position) {
        ShadingPoint point;
        point.lookup.uv = uv;
        point.object_position = position;
        return point;
    }

    // The material of triangle `local` of the chunk when it has a cut-out mask, else null. A
    // scene without masks answers without touching the triangle's records (this runs for every
    // triangle of every tile).
    const Material* cut_out_material(const Chunk& chunk, uint32_t local) const {
        if (!any_masked_) return nullptr;
        const Material& material = scene_.materials[scene_.mesh.material_ids[chunk.shade[local].source & ShadeTriangle::kSourceMask]];
        return alpha_masked(material) ? &material : nullptr;
    }

    // The weights of the mesh triangle's own vertices at a sample with edge values (w1, w2): the
    // screen-space barycentrics (also written to screen_b when given), perspective-correct when
    // the scene asks (attributes are linear in clip space, not on screen: interpolate b/w and
    // renormalise; screen interpolation is the notes' linear I_a, I_b, I_p), then mapped through
    // a clipped piece's barycentric table (null when unclipped) or the swap of vertices 1 and 2.
    Vec3 vertex_weights(const ShadeTriangle& s, const Vec3* clipped, float w1, float w2,
                        float* screen_b = nullptr) const {
        float b[3] = {0, w1 * s.inv_area, w2 * s.inv_area};
        b[0] = 1.0f - b[1] - b[2];
        if (screen_b) std::copy(b, b + 3, screen_b);
        if (perspective_correct_) {
            const float q0 = b[0] * s.inv_w[0], q1 = b[1] * s.inv_w[1], q2 = b[2] * s.inv_w[2];
            const float inv = 1.0f / (q0 + q1 + q2);
            b[0] = q0 * inv;
            b[1] = q1 * inv;
            b[2] = q2 * inv;
        }
        if (clipped) return clipped[0] * b[0] + clipped[1] * b[1] + clipped[2] * b[2];
        if (s.source & ShadeTriangle::kSwapped) return {b[0], b[2], b[1]};
        return {b[0], b[1], b[2]};
    }
    // A shade record's clipped-piece table, or null.
    static const Vec3* clipped_weights(const Chunk& chunk, const ShadeTriangle& s) {
        return s.clipped >= 0 ? chunk.clipped[size_t(s.clipped)].bary.data() : nullptr;
    }

    // A triangle's screen vertices as setup emitted them (its RasterTriangle's x, y): a clipped
    // one's are kept with its clipping weights; an unclipped one's are its mesh vertices', with
    // vertices 1 and 2 exchanged where setup exchanged them.
    void screen_vertices(const Chunk& chunk, const ShadeTriangle& s, int32_t x[3], int32_t y[3]) const {
        if (s.clipped >= 0) {
            const ClippedTriangle& clipped = chunk.clipped[size_t(s.clipped)];
            std::copy_n(clipped.x, 3, x);
            std::copy_n(clipped.y, 3, y);
            return;
        }
        const uint32_t* tri = &r_.indices_[3 * size_t(s.source & ShadeTriangle::kSourceMask)];
        const bool swapped = s.source & ShadeTriangle::kSwapped;
        for (int k = 0; k < 3; ++k) {
            const ScreenVertex& v = ws_.screen[tri[swapped && k > 0 ? 3 - k : k]];
            x[k] = v.x, y[k] = v.y;
        }
    }

    // Whether a sample of a cut-out triangle, at edge values (w1, w2), lies on its surface
    // (shading/surface.h, surface_present). Its texture coordinate and position are interpolated
    // as interpolate_samples does (perspective-correct when the scene is), and the opacity is
    // point-sampled (zero footprint: the base level of an image), so a cut-out's edge is as sharp
    // as its texels and antialiased by the samples of a pixel.
    bool sample_present(const Chunk& chunk, uint32_t local, const Material& material, float w1, float w2) const {
        const ShadeTriangle& s = chunk.shade[local];
        const Vec3 lambda = vertex_weights(s, clipped_weights(chunk, s), w1, w2);
        const uint32_t t = s.source & ShadeTriangle::kSourceMask;
        const uint32_t* tri = &r_.indices_[3 * t];
        ShadingPoint point;
        point.object_position =
            r_.positions_[tri[0]] * lambda.x + r_.positions_[tri[1]] * lambda.y + r_.positions_[tri[2]] * lambda.z;
        if (scene_.mesh.triangle_has_texcoords(t))
            point.lookup.uv =
                r_.texcoords_[tri[0]] * lambda.x + r_.texcoords_[tri[1]] * lambda.y + r_.texcoords_[tri[2]] * lambda.z;
        return surface_present(material, point);
    }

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
    ShadingPoint textured_point(const Chunk& chunk, uint32_t local, const float screen_b[3], uint32_t t,
                                const Vec3& position) const {
        ShadingPoint point;
        point.object_position = position;
        if (!scene_.mesh.triangle_has_texcoords(t)) return point;  // uv (0, 0), everywhere alike
        const ShadeTriangle& s = chunk.shade[local];
        int32_t x[3], y[3];
        screen_vertices(chunk, s, x, y);
        const double ax = double(x[1]) - x[0], ay = double(y[1]) - y[0];
        const double bx = double(x[2]) - x[0], by = double(y[2]) - y[0];
        const double per_pixel = double(kSubpixelScale) / (ax * by - ay * bx);  // vertices are in 1/256 pixel
        // d(b_0, b_1, b_2) per pixel step in x (index 0) and in y (index 1).
        double db[2][3] = {{0, by * per_pixel, -ay * per_pixel}, {0, -bx * per_pixel, ax * per_pixel}};
        for (auto& d : db) d[0] = -d[1] - d[2];
        double b[3] = {screen_b[0], screen_b[1], screen_b[2]};
        if (perspective_correct_) {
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
            if (s.source & ShadeTriangle::kSwapped) return {w[0], w[2], w[1]};
            return {w[0], w[1], w[2]};
        };
        const uint32_t* tri = &r_.indices_[3 * t];
        auto mix_uv = [&](const std::array<double, 3>& w) {
            double u = 0, v = 0;
            for (int j = 0; j < 3; ++j) u += w[j] * r_.texcoords_[tri[j]].x, v += w[j] * r_.texcoords_[tri[j]].y;
            return Vec2{float(u), float(v)};
        };
        // The length of a position difference with weight differences w (which sum to 0).
        auto span = [&](const std::array<double, 3>& w) {
            double d[3] = {0, 0, 0};
            for (int j = 0; j < 3; ++j) {
                const Vec3& p = r_.positions_[tri[j]];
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

    // Phong: the normal and bump maps tilt the interpolated (outward) normal n, in the frame the
    // path tracer builds: dP/du, dP/dv of the mesh triangle, the tangent the mesh's interpolated
    // one (or dP/du) made orthogonal to n.
    Vec3 mapped_normal(const Material& material, const ShadingPoint& point, const Vec3& n, const uint32_t* tri,
                       const Vec3& lambda) const {
        const auto& p = r_.positions_;
        const auto& tc = r_.texcoords_;
        SurfaceFrame frame;
        frame.normal = n;
        position_derivatives(p[tri[0]], p[tri[1]], p[tri[2]], tc[tri[0]], tc[tri[1]], tc[tri[2]], frame.dp_du, frame.dp_dv);
        Vec3 tangent = frame.dp_du;
        if (!r_.tangents_.empty()) {
            const Vec4 &t0 = r_.tangents_[tri[0]], &t1 = r_.tangents_[tri[1]], &t2 = r_.tangents_[tri[2]];
            tangent = Vec3{t0.x, t0.y, t0.z} * lambda.x + Vec3{t1.x, t1.y, t1.z} * lambda.y + Vec3{t2.x, t2.y, t2.z} * lambda.z;
            frame.handedness = t0.w < 0 ? -1.0f : 1.0f;
        }
        return normal_in_frame(material, point, frame, tangent);
    }

    // perturbed_normal in `frame` (its normal, dP/du, dP/dv and handedness set) with the tangent
    // made orthogonal to the normal; the normal unchanged where that leaves no tangent.
    static Vec3 normal_in_frame(const Material& material, const ShadingPoint& point, SurfaceFrame& frame, Vec3 tangent) {
        tangent = tangent - frame.normal * dot(tangent, frame.normal);  // Gram-Schmidt against the normal
        if (!(length(tangent) > 0)) return frame.normal;
        frame.tangent = normalize(tangent);
        return perturbed_normal(material, point, frame);
    }

    // Gouraud: the normal and bump maps at vertex v, point-sampled at its texture coordinate, in
    // its own frame: its normal, its tangent (or dP/du) and the mean dP/du, dP/dv of its
    // triangles. A vertex of no triangle with texture coordinates keeps its normal.
    Vec3 vertex_mapped_normal(const Material& material, const ShadingPoint& point, size_t v) const {
        SurfaceFrame frame;
        frame.normal = r_.normals_[v];
        frame.dp_du = r_.vertex_dp_du_[v];
        frame.dp_dv = r_.vertex_dp_dv_[v];
        if (!(length(cross(frame.dp_du, frame.dp_dv)) > 0)) return frame.normal;
        Vec3 tangent = frame.dp_du;
        if (!r_.tangents_.empty()) {
            const Vec4& t = r_.tangents_[v];
            tangent = Vec3{t.x, t.y, t.z};
            frame.handedness = t.w < 0 ? -1.0f : 1.0f;
        }
        return normal_in_frame(material, point, frame, tangent);
    }

    // Interpolates at every visible sample: the Gouraud or flat colour, or for Phong the point
    // and normal to light next; the point also for fog.
    template <int kSamples>
    void interpolate_samples(const TileRect&, TileBuffers& buffer) const {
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
        if (method_ == ShadingMethod::Gouraud && !needs_position_ && !passes_) {
            interpolate_vertex_colors(buffer);
            return;
        }
        const auto& positions = r_.positions_;
        const auto& normals = r_.normals_;
        for (size_t v = 0; v < visible_count; ++v) {
            const uint32_t at = visible[v];
            const uint32_t id = triangle[at];
            const Chunk& chunk = ws_.chunks[id >> kLocalBits];
            const ShadeTriangle& s = chunk.shade[id & ((1u << kLocalBits) - 1)];
            // The sample's screen-space barycentrics (textured_point's footprint needs them) and
            // the weights of the mesh triangle's own vertices, from the raster stage's edge values.
            float screen_b[3];
            const Vec3 lambda = vertex_weights(s, clipped_weights(chunk, s), buffer.w1[at], buffer.w2[at], screen_b);
            const uint32_t t = s.source & ShadeTriangle::kSourceMask;
            const uint32_t* tri = &r_.indices_[3 * t];
            const bool back = two_sided_ && !(s.source & ShadeTriangle::kFront);
            if (needs_position_)
                buffer.position[at] = positions[tri[0]] * lambda.x + positions[tri[1]] * lambda.y +
                                      positions[tri[2]] * lambda.z;
            if (method_ == ShadingMethod::Phong) {
                Vec3 n = normalize(normals[tri[0]] * lambda.x + normals[tri[1]] * lambda.y + normals[tri[2]] * lambda.z);
                const uint32_t material = scene_.mesh.material_ids[t];
                buffer.material[at] = material;
                if (any_textured_ && textured_[material]) {
                    const ShadingPoint& point = buffer.point[at] =
                        textured_point(chunk, id & ((1u << kLocalBits) - 1), screen_b, t, buffer.position[at]);
                    const Material& constants = scene_.materials[material];
                    if (constants.textures.perturbs_normal() && scene_.mesh.triangle_has_texcoords(t))
                        n = mapped_normal(constants, point, n, tri, lambda);
                }
                buffer.normal[at] = back ? -n : n;
            } else if (method_ == ShadingMethod::Gouraud) {
                const int side = back ? 1 : 0;
                const auto& vc = ws_.vertex_color[side];
                buffer.color[at] = vc[tri[0]] * lambda.x + vc[tri[1]] * lambda.y + vc[tri[2]] * lambda.z;
                if (passes_) {
                    const auto& vt = ws_.vertex_terms[side];
                    auto mix = [&](Color LightingTerms::*part) {
                        return vt[tri[0]].*part * lambda.x + vt[tri[1]].*part * lambda.y + vt[tri[2]].*part * lambda.z;
                    };
                    buffer.terms[at] = {mix(&LightingTerms::emission), mix(&LightingTerms::ambient),
                                        mix(&LightingTerms::diffuse), mix(&LightingTerms::specular)};
                }
            } else {
                buffer.color[at] = ws_.flat_color[t];
                if (passes_) buffer.terms[at] = ws_.flat_terms[t];
            }
        }
    }

    // Gouraud's colours alone (no fog, no passes): the loop above, with each triangle's record,
    // weights and vertex colours fetched once per run of its samples (neighbouring samples
    // mostly share a triangle) and the same arithmetic, so the same bits.
    struct GouraudTriangle {
        const ShadeTriangle* shade;
        const Vec3* clipped;  // the clipped piece's barycentric table, or null
        Color c0, c1, c2;     // the vertex colours of the mesh triangle, on the side drawn
    };
    GouraudTriangle gouraud_triangle(uint32_t id) const {
        const Chunk& chunk = ws_.chunks[id >> kLocalBits];
        const ShadeTriangle& s = chunk.shade[id & ((1u << kLocalBits) - 1)];
        const uint32_t* tri = &r_.indices_[3 * (s.source & ShadeTriangle::kSourceMask)];
        const auto& vc = ws_.vertex_color[two_sided_ && !(s.source & ShadeTriangle::kFront) ? 1 : 0];
        return {&s, clipped_weights(chunk, s), vc[tri[0]], vc[tri[1]], vc[tri[2]]};
    }
    Color gouraud_color(const GouraudTriangle& g, float w1, float w2) const {
        const Vec3 lambda = vertex_weights(*g.shade, g.clipped, w1, w2);
        return g.c0 * lambda.x + g.c1 * lambda.y + g.c2 * lambda.z;
    }
    void interpolate_vertex_colors(TileBuffers& buffer) const {
        const uint32_t* const visible = buffer.visible.data();
        const uint32_t* const triangle = buffer.triangle.data();
        uint32_t cached = kNoTriangle;
        GouraudTriangle g{};
        for (size_t v = 0; v < buffer.visible_count; ++v) {
            const uint32_t at = visible[v];
            const uint32_t id = triangle[at];
            if (id != cached) g = gouraud_triangle(cached = id);
            buffer.color[at] = gouraud_color(g, buffer.w1[at], buffer.w2[at]);
        }
    }

    // The commonest Gouraud frame (one sample per pixel, no fog, no passes, no sky) in one pass
    // over the tile: each pixel's colour, or the background, straight into the image, the same
    // values interpolate_samples and resolve_tile would write.
    void shade_gouraud_tile(const TileRect& rect, const TileBuffers& buffer) const {
        const Color background = scene_.output.background;
        const int tile_w = rect.x1 - rect.x0 + 1, tile_h = rect.y1 - rect.y0 + 1;
        const uint32_t* const triangle = buffer.triangle.data();
        uint32_t cached = kNoTriangle;
        GouraudTriangle g{};
        for (int ly = 0; ly < tile_h; ++ly) {
            Color* const out = &output_.color.at(rect.x0, rect.y0 + ly);
            if (ly < buffer.touched_y0 || ly > buffer.touched_y1) {
                std::fill_n(out, tile_w, background);
                continue;
            }
            std::fill_n(out, buffer.touched_x0, background);
            std::fill_n(out + buffer.touched_x1 + 1, tile_w - buffer.touched_x1 - 1, background);
            for (int lx = buffer.touched_x0; lx <= buffer.touched_x1; ++lx) {
                const uint32_t at = uint32_t(ly) * kTileSize + uint32_t(lx);
                const uint32_t id = triangle[at];
                if (id == kNoTriangle) {
                    out[lx] = background;
                    continue;
                }
                if (id != cached) g = gouraud_triangle(cached = id);
                out[lx] = gouraud_color(g, buffer.w1[at], buffer.w2[at]);
            }
        }
    }

    // Phong: the lighting model at kLanes samples of one material at a time (a short run is
    // padded with copies of its last sample, whose results are dropped); a textured material's
    // samples one by one, each with its own parameters.
    void light_samples(TileBuffers& buffer) const {
        const size_t count = buffer.visible_count;
        for (size_t first = 0; first < count;) {
            const uint32_t material_id = buffer.material[buffer.visible[first]];
            // A constant material's run fills the lanes; a textured one's runs to its end.
            const size_t longest = textured_[material_id] ? count : size_t(kLanes);
            size_t last = first + 1;
            while (last < count && last - first < longest && buffer.material[buffer.visible[last]] == material_id) ++last;
            const Material& material = scene_.materials[material_id];
            if (textured_[material_id]) {
                // Every sample has its own parameters: the lighting model one point at a time, with
                // one copy of the material per run whose textured parameters each sample overwrites.
                Material parameters = material;
                for (size_t v = first; v < last; ++v) {
                    const uint32_t at = buffer.visible[v];
                    material_at(material, buffer.point[at], parameters);
                    LightingTerms terms = lighting_.evaluate(buffer.position[at], buffer.normal[at], parameters);
                    buffer.color[at] = lighting_.finish(terms);
                    if (passes_) buffer.terms[at] = terms;
                }
                first = last;
                continue;
            }
            Vec3Of<FloatLanes> p, n;
            for (int i = 0; i < kLanes; ++i) {
                uint32_t at = buffer.visible[std::min(first + size_t(i), last - 1)];
                const Vec3 &pi = buffer.position[at], &ni = buffer.normal[at];
                p.x[i] = pi.x, p.y[i] = pi.y, p.z[i] = pi.z;
                n.x[i] = ni.x, n.y[i] = ni.y, n.z[i] = ni.z;
            }
            LightingTermsOf<FloatLanes> lanes = lighting_.evaluate(p, n, material);
            for (size_t i = 0; i < last - first; ++i) {
                uint32_t at = buffer.visible[first + i];
                LightingTerms terms = lane(lanes, int(i));
                buffer.color[at] = lighting_.finish(terms);
                if (passes_) buffer.terms[at] = terms;
            }
            first = last;
        }
    }

    // Fog, and each pixel the mean of its samples; outside the touched rectangle, the background.
    template <int kSamples>
    void resolve_tile(const TileRect& rect, const TileBuffers& buffer) const {
        RenderOutput& output = output_;
        const Color background = scene_.output.background;
        const float inv_samples = 1.0f / float(kSamples);
        const int tile_w = rect.x1 - rect.x0 + 1, tile_h = rect.y1 - rect.y0 + 1;
        // With an [environment], the background is the sky along each sample's camera ray.
        const EnvironmentMap* sky = scene_.environment ? r_.environment_.get() : nullptr;
        const CameraRays rays(scene_.camera, width_, height_);
        auto background_at = [&](int px, int py, int i) {
            if (!sky) return background;
            const SampleOffset& o = pattern_.offsets[size_t(i)];
            return sky->radiance(rays.direction(float(px) + float(o.x) * (1.0f / kSubpixelScale),
                                                float(py) + float(o.y) * (1.0f / kSubpixelScale)));
        };
        auto fill_background = [&](int py, int lx_begin, int lx_end) {
            if (lx_begin >= lx_end) return;
            if (sky) {
                for (int lx = lx_begin; lx < lx_end; ++lx) {
                    Color sum;
                    for (int i = 0; i < kSamples; ++i) sum += background_at(rect.x0 + lx, py, i);
                    output.color.at(rect.x0 + lx, py) = sum * inv_samples;
                }
            } else {
                std::fill_n(&output.color.at(rect.x0 + lx_begin, py), lx_end - lx_begin, background);
            }
            if (passes_)
                for (Image* pass : {&output.ambient, &output.diffuse, &output.specular, &output.emission})
                    std::fill_n(&pass->at(rect.x0 + lx_begin, py), lx_end - lx_begin, Color{});
        };
        for (int ly = 0; ly < tile_h; ++ly) {
            const int py = rect.y0 + ly;
            if (ly < buffer.touched_y0 || ly > buffer.touched_y1) {
                fill_background(py, 0, tile_w);
                continue;
            }
            fill_background(py, 0, buffer.touched_x0);
            fill_background(py, buffer.touched_x1 + 1, tile_w);
            for (int lx = buffer.touched_x0; lx <= buffer.touched_x1; ++lx) {
                const int px = rect.x0 + lx;
                const uint32_t base = (uint32_t(ly) * kTileSize + uint32_t(lx)) * uint32_t(kSamples);
                Color sum;
                for (int i = 0; i < kSamples; ++i) {
                    const uint32_t at = base + uint32_t(i);
                    if (buffer.triangle[at] == kNoTriangle) {
                        sum += background_at(px, py, i);
                        continue;
                    }
                    sum += needs_position_ ? fog_.apply(buffer.color[at], buffer.position[at]) : buffer.color[at];
                }
                output.color.at(px, py) = sum * inv_samples;
                if (!passes_) continue;
                LightingTerms terms_sum;
                for (int i = 0; i < kSamples; ++i) {
                    const uint32_t at = base + uint32_t(i);
                    if (buffer.triangle[at] == kNoTriangle) continue;
                    const LightingTerms& terms = buffer.terms[at];
                    terms_sum.emission += terms.emission;
                    terms_sum.ambient += terms.ambient;
                    terms_sum.diffuse += terms.diffuse;
                    terms_sum.specular += terms.specular;
                }
                output.ambient.at(px, py) = terms_sum.ambient * inv_samples;
                output.diffuse.at(px, py) = terms_sum.diffuse * inv_samples;
                output.specular.at(px, py) = terms_sum.specular * inv_samples;
                output.emission.at(px, py) = terms_sum.emission * inv_samples;
            }
        }
    }

    const Rasterizer& r_;
    const Scene& scene_;
    const RenderOptions& options_;
    RenderOutput& output_;
    Workspace& ws_;
    const int width_, height_;
    const SamplePattern pattern_;
    const BlockLayout block_layout_;
    const bool small_path_;
    const bool lane_setup_;
    std::atomic<bool> any_needs_clip_{false};  // some vertex of this frame needs clipping
    const int samples_;
    const ShadingSettings& shading_;
    const ShadingMethod method_;
    const bool two_sided_, perspective_correct_, needs_position_, passes_;
    const int sides_;
    const LightingModel lighting_;
    const FogModel fog_;
    const Mat4 view_projection_;
    const size_t vertex_count_, triangle_count_;
    const int tiles_x_, tile_count_;
    const size_t chunk_count_;
    const float guard_x_, guard_y_;
    SampleOffset sample_offset_min_{kSubpixelScale, kSubpixelScale}, sample_offset_max_{0, 0};
    std::vector<uint8_t> textured_;  // per material: has texture nodes
    bool any_textured_ = false;
    bool any_masked_ = false;  // some material is a cut-out (alpha_masked)
};


void Rasterizer::render(const RenderOptions& options, RenderOutput& output) const {
    if (scene_.output.width <= 0 || scene_.output.height <= 0) throw RenderError("image size must be positive");
    // Covered pixel rectangles are kept in 16 bits.
    if (scene_.output.width > INT16_MAX || scene_.output.height > INT16_MAX)
        throw RenderError("image sides must be at most " + std::to_string(INT16_MAX) + " pixels");
    FrameRenderer(*this, options, output).run();
}

}  // namespace senca
