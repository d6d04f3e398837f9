// The scan-conversion renderer: flat, Gouraud and Phong shading of a Scene.
//
// Stages (llvmpipe's shape, each a narrow interface):
//   shadows  the depth maps of the shadow-casting lights (raster/shadow_maps.h), looked up
//            wherever the lighting model is evaluated (vertices, triangles or samples)
//   vertex   clip-space positions; Gouraud: the lighting model at every vertex (a SIMD
//            register's worth of vertices at a time)
//   setup    trivial reject, homogeneous clipping, snapping to 1/256 pixel, culling, the
//            small triangles' edge functions, dropping tiny triangles that cover no sample
//            (a register's worth of triangles at a time where none needs clipping);
//            flat: the lighting model once per triangle; binning into 128x128 tiles
//   raster   per tile, in submission order: coverage by edge functions with the top-left
//            rule, depth test; the tile keeps the nearest triangle of every sample.
//            Triangles under 64 pixels across are covered 16 samples at a time (a 4x4-pixel
//            block at one sample per pixel) on SIMD lanes, exactly as the general scan would
//   shade    per visible sample: interpolate, Phong: the lighting model per sample (textured
//            materials: their parameters at the sample's texture coordinate and footprint); fog
//   resolve  average the samples of each pixel
// Tiles are the unit of parallel work; the result does not depend on the thread count.
#pragma once

#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "core/image.h"
#include "render/render_options.h"
#include "scene/scene.h"

namespace senca {

class EnvironmentMap;  // shading/environment_map.h

class Rasterizer {
public:
    // Prepares what depends only on the scene (it must outlive the Rasterizer).
    explicit Rasterizer(const Scene& scene);
    ~Rasterizer();
    Rasterizer(const Rasterizer&) = delete;
    Rasterizer& operator=(const Rasterizer&) = delete;

    // Renders one frame.
    RenderOutput render(const RenderOptions& options) const;
    // Renders one frame into output, reusing its images when their size fits. Not re-entrant:
    // one Rasterizer renders one frame at a time (it keeps its buffers between frames).
    void render(const RenderOptions& options, RenderOutput& output) const;

private:
    struct Workspace;
    class FrameRenderer;
    const Scene& scene_;
    std::unique_ptr<Workspace> workspace_;
    // The scene's mesh with vertices split where triangles of different materials meet,
    // so a vertex lit once per frame (Gouraud) has exactly one material.
    std::vector<Vec3> positions_;
    std::vector<Vec3> normals_;
    std::vector<Vec2> texcoords_;  // per vertex; (0, 0) where the mesh has none
    std::vector<Vec4> tangents_;   // per vertex, or empty when the mesh has none
    // Gouraud with normal or bump maps: per vertex the mean dP/du, dP/dv of its triangles with
    // texture coordinates (zero where none has them); empty when no material perturbs normals.
    std::vector<Vec3> vertex_dp_du_, vertex_dp_dv_;
    std::vector<uint32_t> vertex_material_;
    std::vector<uint32_t> indices_;
    // What reflective materials mirror and, with an [environment], the background: the scene's
    // [environment], else its constant [output] background (the path tracer's sky either way).
    std::unique_ptr<EnvironmentMap> environment_;
    // The environments of materials that name their own (Material::reflection_environment, MTL
    // refl), prefiltered once each, and the table the lighting model looks them up in.
    std::vector<std::unique_ptr<EnvironmentMap>> material_environments_;
    std::vector<std::pair<const Environment*, const EnvironmentMap*>> material_environment_table_;
};

}  // namespace senca
