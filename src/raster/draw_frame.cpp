#include "raster/draw_frame.h"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <atomic>
#include <chrono>

#include "core/parallel.h"
#include "raster/frame.h"
#include "raster/resolve.h"
#include "raster/setup.h"
#include "raster/shade.h"
#include "raster/tile_raster.h"
#include "raster/vertex_stage.h"
#include "shading/environment_map.h"

#if !defined(SENCA_SIMD_NAMESPACE)
#error "SENCA_SIMD_NAMESPACE names the SIMD path this copy is compiled for (CMakeLists.txt sets it)"
#endif

namespace senca {

namespace raster {

Frame::Frame(const Scene& scene, const MaterialVertexSplit& mesh_, const VertexDerivatives& vertex_derivatives_,
             const EnvironmentMap* environment_, const MaterialEnvironments& material_environments,
             const LightVisibility* shadows, bool block_path_, bool lane_setup_, bool passes_)
    : scene(scene),
      mesh(mesh_),
      view{mesh.positions.data(), mesh.normals.data(), mesh.texcoords.data(),
           mesh.tangents.empty() ? nullptr : mesh.tangents.data()},
      vertex_derivatives(vertex_derivatives_),
      environment(environment_),
      width(scene.output.width),
      height(scene.output.height),
      pattern(sample_pattern(scene.output.samples)),
      block_layout(pattern),
      block_path(block_path_),
      lane_setup(lane_setup_),
      samples(pattern.count),
      shading(scene.shading),
      method(shading.method),
      two_sided(shading.two_sided),
      perspective_correct(shading.interpolation == Interpolation::Perspective),
      needs_position(scene.fog.mode != FogMode::None),
      passes(passes_),
      sides(two_sided ? 2 : 1),
      lighting(scene, shadows, environment, material_environments),
      fog(scene.fog, scene.camera),
      view_projection(scene.camera.projection_matrix(float(width) / float(height)) * scene.camera.view()),
      vertex_count(mesh.vertex_count()),
      triangle_count(mesh.triangle_count()),
      tiles_x((width + kTileSize - 1) / kTileSize),
      tile_count(tiles_x * ((height + kTileSize - 1) / kTileSize)),
      chunk_count((triangle_count + kChunkTriangles - 1) / kChunkTriangles),
      guard_x(1.0f + 2.0f * kGuardBandPixels / float(width)),
      guard_y(1.0f + 2.0f * kGuardBandPixels / float(height)) {
    // The extent of the sample points within a pixel, for tight bounding boxes.
    for (int i = 0; i < samples; ++i) {
        const SampleOffset& o = pattern.offsets[i];
        sample_offset_min = {std::min(sample_offset_min.x, o.x), std::min(sample_offset_min.y, o.y)};
        sample_offset_max = {std::max(sample_offset_max.x, o.x), std::max(sample_offset_max.y, o.y)};
    }
    // Which materials have textures: only their samples leave the constant-material lanes.
    textured.resize(scene.materials.size());
    for (size_t m = 0; m < scene.materials.size(); ++m) {
        textured[m] = !scene.materials[m].textures.empty();
        any_textured = any_textured || textured[m];
        any_masked = any_masked || alpha_masked(scene.materials[m]);
    }
}

namespace {

// Sizes a tile's buffers for the frame (they keep their memory between frames).
void prepare(const Frame& frame, TileBuffers& buffer) {
    const size_t tile_samples = size_t(kTileSize) * kTileSize * frame.samples;
    if (buffer.depth.size() != tile_samples) {
        buffer.touched_x0 = buffer.touched_y0 = 0;
        buffer.touched_x1 = buffer.touched_y1 = kTileSize - 1;
    }
    buffer.depth.resize(tile_samples);
    buffer.triangle.resize(tile_samples);
    buffer.e1.resize(tile_samples);
    buffer.e2.resize(tile_samples);
    buffer.visible.resize(tile_samples);
    buffer.color.resize(tile_samples);
    if (frame.needs_position) buffer.position.resize(tile_samples);
    if (frame.method == ShadingMethod::Phong) buffer.material.resize(tile_samples);
    if (frame.passes) buffer.terms.resize(tile_samples);
}

// One tile through the raster, shade and resolve stages.
void render_tile(const Frame& frame, FrameBuffers& buffers, int tile, TileBuffers& buffer, RenderOutput& output) {
    TileRect rect;
    rect.x0 = (tile % frame.tiles_x) * kTileSize;
    rect.y0 = (tile / frame.tiles_x) * kTileSize;
    rect.x1 = std::min(frame.width, rect.x0 + kTileSize) - 1;
    rect.y1 = std::min(frame.height, rect.y0 + kTileSize) - 1;
    raster_tile(frame, buffers.vertices, buffers.chunks, tile, rect, buffer);
    if (frame.samples == 1 && frame.method == ShadingMethod::Gouraud && !frame.needs_position && !frame.passes &&
        !frame.scene.environment) {
        shade_gouraud_tile(frame, buffers.chunks, buffers.lit, rect, buffer, output.color);
        return;
    }
    shade_samples(frame, buffers.vertices, buffers.chunks, buffers.lit, buffer);
    resolve_tile(frame, rect, buffer, output);
}

}  // namespace

}  // namespace raster

namespace simd::SENCA_SIMD_NAMESPACE {

using raster::FrameBuffers;

std::unique_ptr<FrameBuffers> make_frame_buffers() { return std::make_unique<FrameBuffers>(); }

void draw_frame(const Scene& scene, const raster::FrameInputs& in, FrameBuffers& buffers, const RenderOptions& options,
                RenderOutput& output) {
    const MaterialVertexSplit& mesh = *in.mesh;
    const raster::Frame frame(scene, mesh, *in.vertex_derivatives, in.environment.get(), in.material_environments,
                              scene.shadows.enabled ? &buffers.shadows : nullptr, options.block_path,
                              options.lane_setup, options.passes);
    for (Image* image : {&output.color, &output.ambient, &output.diffuse, &output.specular, &output.emission,
                          &output.reflection, &output.background}) {
        if (image != &output.color && !frame.passes) continue;
        if (image->width != frame.width || image->height != frame.height) *image = Image(frame.width, frame.height);
    }
    if (!buffers.arena || buffers.arena_threads != options.threads) {
        int concurrency = options.threads > 0 ? options.threads : int(tbb::task_arena::automatic);
        buffers.arena = std::make_unique<tbb::task_arena>(concurrency);
        buffers.arena_threads = options.threads;
    }
    using Clock = std::chrono::steady_clock;
    auto ms_since = [](Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); };
    RenderStats& stats = output.stats;
    stats = {};
#define SENCA_PATH_NAME_OF(path) #path
#define SENCA_PATH_NAME(path) SENCA_PATH_NAME_OF(path)
    stats.simd_path = SENCA_PATH_NAME(SENCA_SIMD_NAMESPACE);  // this copy's path
    parallel::execute(*buffers.arena, [&] {
        auto start = Clock::now();
        if (scene.shadows.enabled)
            buffers.shadows.build(scene, mesh.positions, mesh.indices, mesh.texcoords, scene.mesh.material_ids);
        stats.shadow_ms = ms_since(start);

        start = Clock::now();
        raster::run_vertex_stage(frame, buffers.vertices, buffers.lit);
        stats.vertex_ms = ms_since(start);

        start = Clock::now();
        raster::run_setup_stage(frame, buffers.vertices, buffers.chunks, buffers.lit);
        stats.setup_ms = ms_since(start);
        for (const raster::Chunk& chunk : buffers.chunks) stats.screen_triangles += chunk.count;

        start = Clock::now();
        std::atomic<int> tiles_done{0};
        parallel::parallel_for(tbb::blocked_range<int>(0, frame.tile_count, 1), [&](const tbb::blocked_range<int>& r) {
            raster::TileBuffers& buffer = buffers.tile_buffers.local();
            raster::prepare(frame, buffer);
            for (int tile = r.begin(); tile != r.end(); ++tile) {
                raster::render_tile(frame, buffers, tile, buffer, output);
                int done = ++tiles_done;
                if (options.progress) options.progress(float(done) / float(frame.tile_count));
            }
        });
        stats.tiles_ms = ms_since(start);
    });
}

}  // namespace simd::SENCA_SIMD_NAMESPACE

}  // namespace senca
