// The scan-conversion renderer: flat, Gouraud and Phong shading of a Scene.
//
// Stages (llvmpipe's shape: each a narrow interface and a file of its own, a function over
// explicit inputs; raster/frame.h holds the records they hand each other):
//   shadows  (shadow_maps.h) the depth maps of the shadow-casting lights, looked up wherever
//            the lighting model is evaluated (vertices, triangles or samples)
//   vertex   (vertex_stage.h) clip-space positions; Gouraud: the lighting model at every
//            vertex (a SIMD register's worth of vertices at a time)
//   setup    (setup.h) trivial reject, homogeneous clipping, snapping to 1/256 pixel, culling,
//            the block path's edge functions, dropping tiny triangles that cover no sample
//            (a register's worth of triangles at a time where none needs clipping);
//            flat: the lighting model once per triangle; binning into 128x128 tiles
//   raster   (tile_raster.h) per tile, in submission order: coverage by edge functions with
//            the top-left rule, depth test; the tile keeps the nearest triangle of every
//            sample. Triangles under 64 pixels across take the block path: 16 samples at a
//            time (a 4x4-pixel block at one sample per pixel) on SIMD lanes, exactly as the
//            general scan would cover them
//   shade    (shade.h) per visible sample: interpolate, Phong: the lighting model per sample
//            (textured materials: their parameters at the sample's texture coordinate and
//            footprint); where the vertex and setup stages call the lighting model too
//   resolve  (resolve.h) fog, the mean of the samples of each pixel, the background
// The mesh split by material (material_split.h) is made in the constructor and by update_mesh().
// Tiles are the unit of parallel work; the result does not depend on the thread count.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "core/image.h"
#include "render/render_options.h"
#include "raster/material_split.h"
#include "scene/scene.h"

namespace senca {

class EnvironmentMap;  // shading/environment_map.h
namespace raster {
struct FrameBuffers;
struct FrameInputs;  // raster/draw_frame.h
}

class Rasterizer {
public:
    // Prepares what depends on the scene's mesh alone (the scene must outlive the Rasterizer).
    explicit Rasterizer(const Scene& scene);
    ~Rasterizer();
    Rasterizer(const Rasterizer&) = delete;
    Rasterizer& operator=(const Rasterizer&) = delete;

    // Renders one frame.
    RenderOutput render(const RenderOptions& options) const;
    // Renders one frame into output, reusing its images when their size fits.
    //
    // Between frames everything in the scene may change but its mesh: materials (colours,
    // textures, normal and bump maps, their own environments), lights, camera, shading settings,
    // fog, shadows, [output] (size, samples, background) and the [environment]; every frame reads
    // them as they are when it starts, so it draws what a new Rasterizer of the scene would. The
    // mesh (its triangles, vertex attributes and material ids) is split by material at
    // construction, reading the mesh's own arrays where it splits no vertex (material_split.h):
    // after changing it call update_mesh(). (A frame that finds an array of the mesh moved or
    // resized splits the mesh again itself; a change in place may show in part until then.)
    // A prefiltered [environment] map is
    // made again when the environment's colour, intensity, rotation or image (its pixels'
    // address and size) differ from the last frame's; a material's own environment is kept as
    // long as the material holds it (it is immutable).
    //
    // Safe to call from several threads at once (not while the scene is being changed): each
    // frame in flight has buffers of its own (a Rasterizer keeps one set per frame that ran at
    // the same time, for reuse).
    void render(const RenderOptions& options, RenderOutput& output) const;

    // Splits the scene's mesh again (after the scene's mesh changed). Frames in flight finish
    // with the split they started with (the scene, its mesh included, must not change while
    // they run).
    void update_mesh();

private:
    struct EnvironmentKey {
        bool present = false;  // the scene has an [environment]
        Color color{};         // with none: the [output] background, which the map is then made of
        const void* pixels = nullptr;
        int width = 0, height = 0;
        float intensity = 0, rotation = 0;
        bool operator==(const EnvironmentKey&) const = default;
    };
    // What a frame reads besides the scene: taken under mutex_ at its start.
    raster::FrameInputs frame_inputs() const;

    const Scene& scene_;
    mutable std::mutex mutex_;  // guards everything below
    // Buffers of frames not in flight (raster/frame.h), reused by the next.
    mutable std::vector<std::unique_ptr<raster::FrameBuffers>> idle_buffers_;
    // The scene's mesh with vertices split where triangles of different materials meet,
    // so a vertex lit once per frame (Gouraud) has exactly one material.
    mutable std::shared_ptr<const MaterialVertexSplit> mesh_;
    // Gouraud with normal or bump maps: per vertex the mean dP/du, dP/dv of its triangles with
    // texture coordinates; made by the first frame in which a material perturbs normals.
    mutable std::shared_ptr<const VertexDerivatives> vertex_derivatives_;
    // What reflective materials mirror and, with an [environment], the background: the scene's
    // [environment], else its constant [output] background (the path tracer's sky either way).
    mutable std::shared_ptr<const EnvironmentMap> environment_;
    mutable EnvironmentKey environment_key_;
    // The environments of materials that name their own (Material::reflection_environment, MTL
    // refl), prefiltered once each (holding the environment keeps the map's image alive).
    mutable std::vector<std::pair<std::shared_ptr<const Environment>, std::shared_ptr<const EnvironmentMap>>>
        material_environments_;
};

}  // namespace senca
