#include "raster/rasterizer.h"

#include <atomic>
#include <chrono>
#include <unordered_map>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "raster/clip.h"
#include "raster/edge_functions.h"
#include "raster/sample_pattern.h"
#include "shading/fog.h"
#include "shading/lighting.h"

namespace senca {

namespace {

constexpr int kTileBits = 6;
constexpr int kTileSize = 1 << kTileBits;  // 64x64-pixel tiles
constexpr uint32_t kNoTriangle = 0xffffffffu;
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
enum : uint8_t { kLeft = 1, kRight = 2, kBottom = 4, kTop = 8, kNear = 16, kFar = 32 };

// A vertex projected to the screen: valid only when its clip position needed no clipping.
struct ScreenVertex {
    int32_t x, y;  // position in 1/256 pixel, y down
    float z;       // window depth in [0, 1]
    float inv_w;   // 1 / w_clip, for perspective-correct interpolation
};

// Everything the raster and shade stages need of one triangle on screen.
struct TriangleSetup {
    int32_t x[3], y[3];
    float z[3];
    float inv_w[3];
    float inv_area;  // 1 / (twice the signed area), area in (1/256 pixel)^2
    uint32_t source;  // the mesh triangle it came from
    int32_t clipped;  // index into the chunk's barycentric table, or -1 when not clipped
    bool swapped;     // vertices 1 and 2 were exchanged to make the area positive
    bool front;       // counter-clockwise in normalised device coordinates (OpenGL's GL_CCW)
    int32_t px0, py0, px1, py1;  // covered pixels, inclusive, inside the viewport
    int32_t tile;                // the one tile it lies in, or -1 when it spans several
};

// The triangles that one chunk of the mesh produced, sorted by tile.
struct Chunk {
    std::vector<TriangleSetup> setups;
    std::vector<std::array<Vec3, 3>> clipped_bary;  // source barycentrics of clipped vertices
    std::vector<uint32_t> tile_offsets;             // tile t's setups are tile_items[off[t]..off[t+1])
    std::vector<uint32_t> tile_items;
};

// A tile's visibility buffer: per sample the nearest triangle so far, its depth, and its
// screen-space barycentric weights there (of vertices 1 and 2), kept for the shade stage.
struct TileBuffers {
    std::vector<float> depth;
    std::vector<uint32_t> triangle;
    std::vector<float> b1, b2;
    // The shade stage's per-sample values, and the list of visible samples in tile order.
    std::vector<uint32_t> visible;
    std::vector<Vec3> position, normal;
    std::vector<uint32_t> material;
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
    std::vector<uint8_t> outcode;
    std::vector<uint8_t> needs_clip;  // outside near, far or the guard band
    // Gouraud: the lit (and in classic mode clamped) colour of each vertex, front and back.
    std::vector<Color> vertex_color[2];
    std::vector<LightingTerms> vertex_terms[2];
    // Flat: one colour per mesh triangle.
    std::vector<Color> flat_color;
    std::vector<LightingTerms> flat_terms;
    std::vector<Chunk> chunks;
    tbb::enumerable_thread_specific<TileBuffers> tile_buffers;
    // One arena for all frames: a fresh arena per frame makes TBB juggle workers between
    // the dying and the new one.
    std::unique_ptr<tbb::task_arena> arena;
    int arena_threads = -1;
};

namespace {

}  // namespace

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
    positions_ = mesh.positions;
    normals_ = mesh.normals;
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
                vertex_material_.push_back(material);
            }
            v = it->second;
        }
    }
}

Rasterizer::~Rasterizer() = default;

RenderOutput Rasterizer::render(const RenderOptions& options) const {
    RenderOutput output;
    render(options, output);
    return output;
}

void Rasterizer::render(const RenderOptions& options, RenderOutput& output) const {
    const Scene& scene = scene_;
    const int width = scene.output.width, height = scene.output.height;
    if (width <= 0 || height <= 0) throw RenderError("image size must be positive");
    const SamplePattern pattern = sample_pattern(scene.output.samples);
    const int samples = pattern.count;
    const ShadingSettings& shading = scene.shading;
    const ShadingMethod method = shading.method;
    const bool two_sided = shading.two_sided;
    const bool perspective_correct = shading.interpolation == Interpolation::Perspective;
    // The extent of the sample points within a pixel, for tight bounding boxes.
    SampleOffset sample_offset_min{kSubpixelScale, kSubpixelScale}, sample_offset_max{0, 0};
    for (int i = 0; i < samples; ++i) {
        sample_offset_min = {std::min(sample_offset_min.x, pattern.offsets[i].x), std::min(sample_offset_min.y, pattern.offsets[i].y)};
        sample_offset_max = {std::max(sample_offset_max.x, pattern.offsets[i].x), std::max(sample_offset_max.y, pattern.offsets[i].y)};
    }
    const bool needs_position = method == ShadingMethod::Phong || scene.fog.mode != FogMode::None;
    const bool passes = options.passes;

    const LightingModel lighting(scene);
    const FogModel fog(scene.fog, scene.camera);
    const Mat4 view_projection =
        scene.camera.projection_matrix(float(width) / float(height)) * scene.camera.view();

    const size_t vertex_count = positions_.size();
    const size_t triangle_count = indices_.size() / 3;
    const int tiles_x = (width + kTileSize - 1) / kTileSize;
    const int tiles_y = (height + kTileSize - 1) / kTileSize;
    const int tile_count = tiles_x * tiles_y;
    const size_t chunk_count = (triangle_count + kChunkTriangles - 1) / kChunkTriangles;

    // Guard-band planes: x/w within +-guard_x keeps screen x within the band.
    const float guard_x = 1.0f + 2.0f * kGuardBandPixels / float(width);
    const float guard_y = 1.0f + 2.0f * kGuardBandPixels / float(height);
    const ClipPlane near_plane{0, 0, 1, 1}, far_plane{0, 0, -1, 1};
    const ClipPlane guard_planes[4] = {{1, 0, 0, guard_x}, {-1, 0, 0, guard_x}, {0, 1, 0, guard_y}, {0, -1, 0, guard_y}};

    Workspace& ws = *workspace_;
    ws.clip.resize(vertex_count);
    ws.screen.resize(vertex_count);
    ws.outcode.resize(vertex_count);
    ws.needs_clip.resize(vertex_count);
    auto& clip = ws.clip;
    auto& screen = ws.screen;
    auto& outcode = ws.outcode;
    auto& needs_clip = ws.needs_clip;
    auto& vertex_color = ws.vertex_color;
    auto& vertex_terms = ws.vertex_terms;
    auto& flat_color = ws.flat_color;
    auto& flat_terms = ws.flat_terms;
    const int sides = two_sided ? 2 : 1;
    if (method == ShadingMethod::Gouraud)
        for (int side = 0; side < sides; ++side) {
            vertex_color[side].resize(vertex_count);
            if (passes) vertex_terms[side].resize(vertex_count);
        }
    if (method == ShadingMethod::Flat) {
        flat_color.resize(triangle_count);
        if (passes) flat_terms.resize(triangle_count);
    }
    ws.chunks.resize(chunk_count);
    auto& chunks = ws.chunks;

    auto fit = [&](Image& image) {
        if (image.width != width || image.height != height) image = Image(width, height);
    };
    fit(output.color);
    if (passes) {
        fit(output.ambient);
        fit(output.diffuse);
        fit(output.specular);
        fit(output.emission);
    }

    // Perspective division and the viewport transform (glViewport over the whole image,
    // glDepthRange(0, 1)), with y flipped so row 0 is the top; x, y snapped to 1/256 pixel.
    auto project = [&](const Vec4& c) {
        float inv_w = 1.0f / c.w;
        float sx = (c.x * inv_w + 1.0f) * 0.5f * float(width);
        float sy = (1.0f - c.y * inv_w) * 0.5f * float(height);
        // lrint (round to nearest even) compiles to one instruction; the guard band keeps it in range.
        return ScreenVertex{int32_t(std::lrint(sx * kSubpixelScale)), int32_t(std::lrint(sy * kSubpixelScale)),
                            (c.z * inv_w) * 0.5f + 0.5f, inv_w};
    };

    if (!ws.arena || ws.arena_threads != options.threads) {
        int concurrency = options.threads > 0 ? options.threads : int(tbb::task_arena::automatic);
        ws.arena = std::make_unique<tbb::task_arena>(concurrency);
        ws.arena_threads = options.threads;
    }
    using Clock = std::chrono::steady_clock;
    auto ms_since = [](Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); };
    RenderStats& stats = output.stats;
    stats = {};
    ws.arena->execute([&] {
        // ---- Vertex stage ----
        auto stage_start = Clock::now();
        // Vertices go in blocks of kLanes at fixed offsets, so whether a vertex is lit in a
        // block or alone does not depend on how the work was split (the results are equal anyway).
        const size_t vertex_blocks = (vertex_count + kLanes - 1) / kLanes;
        tbb::parallel_for(tbb::blocked_range<size_t>(0, vertex_blocks, 256), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t block = r.begin(); block != r.end(); ++block) {
                const size_t v_begin = block * kLanes, v_end = std::min(vertex_count, v_begin + kLanes);
                for (size_t v = v_begin; v < v_end; ++v) {
                    Vec4 c = view_projection * Vec4(positions_[v], 1.0f);
                    clip[v] = c;
                    uint8_t code = 0;
                    if (c.x < -c.w) code |= kLeft;
                    if (c.x > c.w) code |= kRight;
                    if (c.y < -c.w) code |= kBottom;
                    if (c.y > c.w) code |= kTop;
                    if (c.z < -c.w) code |= kNear;
                    if (c.z > c.w) code |= kFar;
                    outcode[v] = code;
                    bool outside_band = std::fabs(c.x) > guard_x * c.w || std::fabs(c.y) > guard_y * c.w;
                    needs_clip[v] = (code & (kNear | kFar)) || outside_band || !(c.w > 0.0f);
                    if (!needs_clip[v]) screen[v] = project(c);
                }
                if (method != ShadingMethod::Gouraud) continue;
                // Gouraud: the lighting model at each vertex, clamped there as OpenGL does.
                bool one_material = v_end - v_begin == size_t(kLanes);
                for (size_t v = v_begin + 1; v < v_end && one_material; ++v)
                    one_material = vertex_material_[v] == vertex_material_[v_begin];
                if (one_material) {
                    Vec3Of<FloatLanes> p, n;
                    for (int i = 0; i < kLanes; ++i) {
                        const Vec3 &pi = positions_[v_begin + i], &ni = normals_[v_begin + i];
                        p.x[i] = pi.x, p.y[i] = pi.y, p.z[i] = pi.z;
                        n.x[i] = ni.x, n.y[i] = ni.y, n.z[i] = ni.z;
                    }
                    const Material& material = scene.materials[vertex_material_[v_begin]];
                    for (int side = 0; side < sides; ++side) {
                        LightingTermsOf<FloatLanes> lanes = lighting.evaluate(p, side == 0 ? n : -n, material);
                        for (int i = 0; i < kLanes; ++i) {
                            LightingTerms terms = lane(lanes, i);
                            vertex_color[side][v_begin + i] = lighting.finish(terms);
                            if (passes) vertex_terms[side][v_begin + i] = terms;
                        }
                    }
                } else {
                    for (size_t v = v_begin; v < v_end; ++v) {
                        const Material& material = scene.materials[vertex_material_[v]];
                        for (int side = 0; side < sides; ++side) {
                            LightingTerms terms = lighting.evaluate(positions_[v], side == 0 ? normals_[v] : -normals_[v], material);
                            vertex_color[side][v] = lighting.finish(terms);
                            if (passes) vertex_terms[side][v] = terms;
                        }
                    }
                }
            }
        });

        stats.vertex_ms = ms_since(stage_start);
        stage_start = Clock::now();

        // ---- Setup and binning stage ----
        tbb::parallel_for(tbb::blocked_range<size_t>(0, chunk_count, 1), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t c = r.begin(); c != r.end(); ++c) {
                Chunk& chunk = chunks[c];
                chunk.setups.clear();
                chunk.setups.reserve(kChunkTriangles);  // most triangles make one setup; no regrowth
                chunk.clipped_bary.clear();
                size_t t_begin = c * kChunkTriangles, t_end = std::min(triangle_count, t_begin + kChunkTriangles);
                std::vector<uint32_t> tile_counts(tile_count + 1, 0);

                auto flat_shade = [&](size_t t, bool front) {
                    const Material& material = scene.materials[scene.mesh.material_ids[t]];
                    const uint32_t* tri = &indices_[3 * t];
                    Vec3 p, n;
                    if (shading.flat == FlatSource::ProvokingVertex) {
                        p = positions_[tri[2]];  // OpenGL's provoking vertex: the last one
                        n = normals_[tri[2]];
                    } else {
                        const Vec3 &a = positions_[tri[0]], &b = positions_[tri[1]], &d = positions_[tri[2]];
                        p = (a + b + d) * (1.0f / 3.0f);
                        n = normalize(cross(b - a, d - a));
                    }
                    if (two_sided && !front) n = -n;
                    LightingTerms terms = lighting.evaluate(p, n, material);
                    flat_color[t] = lighting.finish(terms);
                    if (passes) flat_terms[t] = terms;
                };

                // Emits one screen triangle; bary is null for an unclipped triangle.
                // Inlined: it runs once per triangle, and most calls have no clipped weights.
                auto emit = [&](size_t t, const ScreenVertex& a, ScreenVertex b, ScreenVertex d, const Vec3* bary,
                                bool& flat_done) __attribute__((always_inline)) {
                    const int32_t xs[3] = {a.x, b.x, d.x}, ys[3] = {a.y, b.y, d.y};
                    int64_t area = signed_area(xs, ys);
                    if (area == 0) return;  // degenerate on screen: covers no sample
                    bool front = area < 0;  // counter-clockwise with y up is clockwise with y down
                    if (shading.cull == Culling::Back && !front) return;
                    if (shading.cull == Culling::Front && front) return;
                    bool swapped = false;
                    if (area < 0) {
                        std::swap(b, d);
                        area = -area;
                        swapped = true;
                    }
                    TriangleSetup& s = chunk.setups.emplace_back();  // built in place; dropped if it covers nothing
                    const ScreenVertex* v[3] = {&a, &b, &d};
                    int32_t min_x = INT32_MAX, min_y = INT32_MAX, max_x = INT32_MIN, max_y = INT32_MIN;
                    for (int k = 0; k < 3; ++k) {
                        s.x[k] = v[k]->x;
                        s.y[k] = v[k]->y;
                        s.z[k] = v[k]->z;
                        s.inv_w[k] = v[k]->inv_w;
                        min_x = std::min(min_x, s.x[k]);
                        max_x = std::max(max_x, s.x[k]);
                        min_y = std::min(min_y, s.y[k]);
                        max_y = std::max(max_y, s.y[k]);
                    }
                    // Pixels with a sample point inside the bounding box: px*256 + offset in
                    // [min_x, max_x] (arithmetic shift = floor). A sliver between sample points
                    // covers none and stops here.
                    s.px0 = std::max(0, -((sample_offset_max.x - min_x) >> kSubpixelBits));
                    s.py0 = std::max(0, -((sample_offset_max.y - min_y) >> kSubpixelBits));
                    s.px1 = std::min(width - 1, (max_x - sample_offset_min.x) >> kSubpixelBits);
                    s.py1 = std::min(height - 1, (max_y - sample_offset_min.y) >> kSubpixelBits);
                    if (s.px0 > s.px1 || s.py0 > s.py1) {
                        chunk.setups.pop_back();
                        return;
                    }
                    s.inv_area = 1.0f / float(area);
                    s.source = uint32_t(t);
                    s.swapped = swapped;
                    s.front = front;
                    s.clipped = -1;
                    if (bary) {
                        s.clipped = int32_t(chunk.clipped_bary.size());
                        if (swapped) chunk.clipped_bary.push_back({bary[0], bary[2], bary[1]});
                        else chunk.clipped_bary.push_back({bary[0], bary[1], bary[2]});
                    }
                    if (method == ShadingMethod::Flat && !flat_done) {
                        flat_shade(t, front);
                        flat_done = true;
                    }
                    const int tx0 = s.px0 >> kTileBits, tx1 = s.px1 >> kTileBits;
                    const int ty0 = s.py0 >> kTileBits, ty1 = s.py1 >> kTileBits;
                    s.tile = (tx0 == tx1 && ty0 == ty1) ? ty0 * tiles_x + tx0 : -1;
                    if (s.tile >= 0) {
                        ++tile_counts[s.tile];
                    } else {
                        for (int ty = ty0; ty <= ty1; ++ty)
                            for (int tx = tx0; tx <= tx1; ++tx) ++tile_counts[ty * tiles_x + tx];
                    }
                };

                for (size_t t = t_begin; t < t_end; ++t) {
                    const uint32_t* tri = &indices_[3 * t];
                    if (outcode[tri[0]] & outcode[tri[1]] & outcode[tri[2]]) continue;  // all outside one plane
                    bool flat_done = false;
                    if (!(needs_clip[tri[0]] | needs_clip[tri[1]] | needs_clip[tri[2]])) {
                        emit(t, screen[tri[0]], screen[tri[1]], screen[tri[2]], nullptr, flat_done);
                        continue;
                    }
                    ClipPlane planes[kMaxClipPlanes] = {near_plane, far_plane, guard_planes[0], guard_planes[1],
                                                        guard_planes[2], guard_planes[3]};
                    ClipVertex polygon[kMaxClipVertices];
                    int n = clip_triangle(clip[tri[0]], clip[tri[1]], clip[tri[2]], planes, kMaxClipPlanes, polygon);
                    if (n < 3) continue;
                    ScreenVertex projected[kMaxClipVertices];
                    for (int k = 0; k < n; ++k) projected[k] = project(polygon[k].position);
                    if (!perspective_correct) screen_linear_weights(clip[tri[0]], clip[tri[1]], clip[tri[2]], polygon, n);
                    for (int k = 1; k + 1 < n; ++k) {
                        Vec3 bary[3] = {polygon[0].source_bary, polygon[k].source_bary, polygon[k + 1].source_bary};
                        emit(t, projected[0], projected[k], projected[k + 1], bary, flat_done);
                    }
                }

                // Counting sort of the setups by tile, keeping submission order within a tile.
                chunk.tile_offsets.assign(tile_count + 1, 0);
                for (int i = 0; i < tile_count; ++i) chunk.tile_offsets[i + 1] = chunk.tile_offsets[i] + tile_counts[i];
                chunk.tile_items.resize(chunk.tile_offsets[tile_count]);
                std::vector<uint32_t> cursor(chunk.tile_offsets.begin(), chunk.tile_offsets.end() - 1);
                for (uint32_t i = 0; i < chunk.setups.size(); ++i) {
                    const TriangleSetup& s = chunk.setups[i];
                    if (s.tile >= 0) {
                        chunk.tile_items[cursor[s.tile]++] = i;
                        continue;
                    }
                    for (int ty = s.py0 >> kTileBits; ty <= s.py1 >> kTileBits; ++ty)
                        for (int tx = s.px0 >> kTileBits; tx <= s.px1 >> kTileBits; ++tx)
                            chunk.tile_items[cursor[ty * tiles_x + tx]++] = i;
                }
            }
        });

        stats.setup_ms = ms_since(stage_start);
        stage_start = Clock::now();
        for (const Chunk& chunk : chunks) stats.screen_triangles += chunk.setups.size();

        // ---- Raster, shade and resolve stages, one tile at a time ----
        auto& buffers = ws.tile_buffers;
        std::atomic<int> tiles_done{0};
        const Color background = scene.output.background;

        tbb::parallel_for(tbb::blocked_range<int>(0, tile_count, 1), [&](const tbb::blocked_range<int>& r) {
            TileBuffers& buffer = buffers.local();
            const size_t tile_samples = size_t(kTileSize) * kTileSize * samples;
            if (buffer.depth.size() != tile_samples) {
                buffer.touched_x0 = buffer.touched_y0 = 0;
                buffer.touched_x1 = buffer.touched_y1 = kTileSize - 1;
            }
            buffer.depth.resize(tile_samples);
            buffer.triangle.resize(tile_samples);
            buffer.b1.resize(tile_samples);
            buffer.b2.resize(tile_samples);
            buffer.visible.reserve(tile_samples);
            buffer.color.resize(tile_samples);
            if (needs_position) buffer.position.resize(tile_samples);
            if (method == ShadingMethod::Phong) {
                buffer.normal.resize(tile_samples);
                buffer.material.resize(tile_samples);
            }
            if (passes) buffer.terms.resize(tile_samples);
            for (int tile = r.begin(); tile != r.end(); ++tile) {
                const int tile_x0 = (tile % tiles_x) * kTileSize, tile_y0 = (tile / tiles_x) * kTileSize;
                const int tile_x1 = std::min(width, tile_x0 + kTileSize) - 1;
                const int tile_y1 = std::min(height, tile_y0 + kTileSize) - 1;
                // Clear what the previous tile touched: glClearDepth(1) (with GL_LESS), no triangle.
                for (int ly = buffer.touched_y0; ly <= buffer.touched_y1; ++ly) {
                    const size_t from = (size_t(ly) * kTileSize + size_t(buffer.touched_x0)) * samples;
                    const size_t count = size_t(buffer.touched_x1 - buffer.touched_x0 + 1) * samples;
                    std::fill_n(buffer.depth.begin() + from, count, 1.0f);
                    std::fill_n(buffer.triangle.begin() + from, count, kNoTriangle);
                }
                int touched_x0 = kTileSize, touched_y0 = kTileSize, touched_x1 = -1, touched_y1 = -1;

                // Raster: coverage and depth of every triangle binned here, in submission order.
                for (size_t c = 0; c < chunk_count; ++c) {
                    const Chunk& chunk = chunks[c];
                    for (uint32_t item = chunk.tile_offsets[tile]; item < chunk.tile_offsets[tile + 1]; ++item) {
                        uint32_t local = chunk.tile_items[item];
                        const TriangleSetup& s = chunk.setups[local];
                        const uint32_t id = uint32_t(c << kLocalBits) | local;
                        const EdgeFunctions edges(s.x, s.y);
                        const float dz1 = (s.z[1] - s.z[0]) * s.inv_area, dz2 = (s.z[2] - s.z[0]) * s.inv_area;
                        const int x0 = std::max(s.px0, tile_x0), x1 = std::min(s.px1, tile_x1);
                        const int y0 = std::max(s.py0, tile_y0), y1 = std::min(s.py1, tile_y1);
                        touched_x0 = std::min(touched_x0, x0 - tile_x0);
                        touched_x1 = std::max(touched_x1, x1 - tile_x0);
                        touched_y0 = std::min(touched_y0, y0 - tile_y0);
                        touched_y1 = std::max(touched_y1, y1 - tile_y0);
                        for_each_covered_sample(edges, pattern, x0, x1, y0, y1,
                                                [&](int px, int py, int i, int64_t, int64_t e1, int64_t e2) {
                                                    size_t at = (size_t(py - tile_y0) * kTileSize + size_t(px - tile_x0)) * samples + i;
                                                    float w1 = float(e1), w2 = float(e2);
                                                    float z = s.z[0] + w1 * dz1 + w2 * dz2;
                                                    if (z < buffer.depth[at]) {
                                                        buffer.depth[at] = z;
                                                        buffer.triangle[at] = id;
                                                        buffer.b1[at] = w1 * s.inv_area;
                                                        buffer.b2[at] = w2 * s.inv_area;
                                                    }
                                                });
                    }
                }

                // Interpolate at every visible sample: the Gouraud or flat colour, or for Phong the
                // point and normal to light in the next phase; the point also for fog.
                const int tile_w = tile_x1 - tile_x0 + 1, tile_h = tile_y1 - tile_y0 + 1;
                buffer.touched_x0 = touched_x0, buffer.touched_x1 = touched_x1;
                buffer.touched_y0 = touched_y0, buffer.touched_y1 = touched_y1;
                buffer.visible.clear();
                for (int ly = touched_y0; ly <= touched_y1; ++ly)
                    for (int lx = touched_x0; lx <= touched_x1; ++lx) {
                        const uint32_t base = (uint32_t(ly) * kTileSize + uint32_t(lx)) * uint32_t(samples);
                        for (int i = 0; i < samples; ++i)
                            if (buffer.triangle[base + i] != kNoTriangle) buffer.visible.push_back(base + uint32_t(i));
                    }
                for (uint32_t at : buffer.visible) {
                    const uint32_t id = buffer.triangle[at];
                    const Chunk& chunk = chunks[id >> kLocalBits];
                    const TriangleSetup& s = chunk.setups[id & ((1u << kLocalBits) - 1)];
                    // Screen-space barycentrics of the sample, from the raster stage.
                    float b[3] = {0, buffer.b1[at], buffer.b2[at]};
                    b[0] = 1.0f - b[1] - b[2];
                    // Perspective-correct: interpolate b/w and renormalise (attributes are
                    // linear in clip space, not on screen); screen: the notes' linear I_a, I_b, I_p.
                    if (perspective_correct) {
                        float q0 = b[0] * s.inv_w[0], q1 = b[1] * s.inv_w[1], q2 = b[2] * s.inv_w[2];
                        float inv = 1.0f / (q0 + q1 + q2);
                        b[0] = q0 * inv;
                        b[1] = q1 * inv;
                        b[2] = q2 * inv;
                    }
                    // Weights of the mesh triangle's own vertices.
                    Vec3 lambda;
                    if (s.clipped >= 0) {
                        const auto& cb = chunk.clipped_bary[s.clipped];
                        lambda = cb[0] * b[0] + cb[1] * b[1] + cb[2] * b[2];
                    } else if (s.swapped) {
                        lambda = {b[0], b[2], b[1]};
                    } else {
                        lambda = {b[0], b[1], b[2]};
                    }
                    const uint32_t t = s.source;
                    const uint32_t* tri = &indices_[3 * t];
                    const bool back = two_sided && !s.front;
                    if (needs_position)
                        buffer.position[at] = positions_[tri[0]] * lambda.x + positions_[tri[1]] * lambda.y +
                                              positions_[tri[2]] * lambda.z;
                    if (method == ShadingMethod::Phong) {
                        Vec3 n = normalize(normals_[tri[0]] * lambda.x + normals_[tri[1]] * lambda.y +
                                           normals_[tri[2]] * lambda.z);
                        buffer.normal[at] = back ? -n : n;
                        buffer.material[at] = scene.mesh.material_ids[t];
                    } else if (method == ShadingMethod::Gouraud) {
                        int side = back ? 1 : 0;
                        const auto& vc = vertex_color[side];
                        buffer.color[at] = vc[tri[0]] * lambda.x + vc[tri[1]] * lambda.y + vc[tri[2]] * lambda.z;
                        if (passes) {
                            const auto& vt = vertex_terms[side];
                            auto mix = [&](Color LightingTerms::*part) {
                                return vt[tri[0]].*part * lambda.x + vt[tri[1]].*part * lambda.y +
                                       vt[tri[2]].*part * lambda.z;
                            };
                            buffer.terms[at] = {mix(&LightingTerms::emission), mix(&LightingTerms::ambient),
                                                mix(&LightingTerms::diffuse), mix(&LightingTerms::specular)};
                        }
                    } else {
                        buffer.color[at] = flat_color[t];
                        if (passes) buffer.terms[at] = flat_terms[t];
                    }
                }

                // Phong: the lighting model at kLanes samples of one material at a time (a short
                // run is padded with copies of its last sample, whose results are dropped).
                if (method == ShadingMethod::Phong) {
                    const size_t count = buffer.visible.size();
                    for (size_t first = 0; first < count;) {
                        const uint32_t material_id = buffer.material[buffer.visible[first]];
                        size_t last = first + 1;
                        while (last < count && last - first < size_t(kLanes) &&
                               buffer.material[buffer.visible[last]] == material_id)
                            ++last;
                        Vec3Of<FloatLanes> p, n;
                        for (int i = 0; i < kLanes; ++i) {
                            uint32_t at = buffer.visible[std::min(first + size_t(i), last - 1)];
                            const Vec3 &pi = buffer.position[at], &ni = buffer.normal[at];
                            p.x[i] = pi.x, p.y[i] = pi.y, p.z[i] = pi.z;
                            n.x[i] = ni.x, n.y[i] = ni.y, n.z[i] = ni.z;
                        }
                        LightingTermsOf<FloatLanes> lanes = lighting.evaluate(p, n, scene.materials[material_id]);
                        for (size_t i = 0; i < last - first; ++i) {
                            uint32_t at = buffer.visible[first + i];
                            LightingTerms terms = lane(lanes, int(i));
                            buffer.color[at] = lighting.finish(terms);
                            if (passes) buffer.terms[at] = terms;
                        }
                        first = last;
                    }
                }

                // Fog, and each pixel the mean of its samples; outside the touched rectangle, the background.
                const float inv_samples = 1.0f / float(samples);
                auto fill_background = [&](int py, int lx_begin, int lx_end) {
                    if (lx_begin >= lx_end) return;
                    std::fill_n(&output.color.at(tile_x0 + lx_begin, py), lx_end - lx_begin, background);
                    if (passes)
                        for (Image* pass : {&output.ambient, &output.diffuse, &output.specular, &output.emission})
                            std::fill_n(&pass->at(tile_x0 + lx_begin, py), lx_end - lx_begin, Color{});
                };
                for (int ly = 0; ly < tile_h; ++ly) {
                    const int py = tile_y0 + ly;
                    if (ly < touched_y0 || ly > touched_y1) {
                        fill_background(py, 0, tile_w);
                        continue;
                    }
                    fill_background(py, 0, touched_x0);
                    fill_background(py, touched_x1 + 1, tile_w);
                    for (int lx = touched_x0; lx <= touched_x1; ++lx) {
                        const int px = tile_x0 + lx;
                        const uint32_t base = (uint32_t(ly) * kTileSize + uint32_t(lx)) * uint32_t(samples);
                        Color sum;
                        for (int i = 0; i < samples; ++i) {
                            const uint32_t at = base + uint32_t(i);
                            if (buffer.triangle[at] == kNoTriangle) {
                                sum += background;
                                continue;
                            }
                            sum += needs_position ? fog.apply(buffer.color[at], buffer.position[at]) : buffer.color[at];
                        }
                        output.color.at(px, py) = sum * inv_samples;
                        if (passes) {
                            LightingTerms terms_sum;
                            for (int i = 0; i < samples; ++i) {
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
                int done = ++tiles_done;
                if (options.progress) options.progress(float(done) / float(tile_count));
            }
        });
        stats.tiles_ms = ms_since(stage_start);
    });
}

}  // namespace senca
