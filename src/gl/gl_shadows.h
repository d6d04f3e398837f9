// The GL backend's shadow maps: the views the rasterizer lays out (raster/shadow_maps.h,
// ShadowMaps::plan: the same frames, extents and sizes), drawn on the GPU into one 2-D array
// texture, a layer per view, each texel the nearest depth key (d, or -1/d) by MIN blending; the
// GLSL lookup (gl/glsl_library.cpp, senca_visibility) filters them by the CPU's rules.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "raster/shadow_maps.h"
#include "scene/scene.h"

namespace senca::gl {

struct GlMaterialTextures;  // gl/gl_textures.h

struct GpuShadowView {
    float origin[4];   // w: 1 perspective
    float right[4];    // w: the half extent
    float up[4];       // w: the near plane
    float forward[4];  // w: the size in texels
};

class GlShadowMaps {
public:
    ~GlShadowMaps();
    // A material's triangles in the (material-sorted) index buffer, and its cut-out program's
    // texture source when it has an alpha mask (else null).
    struct MaterialRange {
        size_t first = 0, count = 0;
        const std::string* masked_source = nullptr;
        std::string masked_key;
        const GlMaterialTextures* textures = nullptr;  // the images its mask samples
    };
    // Lays out and draws the maps of the scene's shadow-casting lights with the mesh in `vao`.
    // Leaves the framebuffer, viewport and blending changed.
    void draw(const Scene& scene, unsigned vao, const std::vector<MaterialRange>& materials);
    // Per light: its first layer (-1: it casts no shadows) and its layer count (1, or 6 for a cube).
    int first_layer(size_t light) const { return light < first_.size() ? first_[light] : -1; }
    int layers(size_t light) const { return light < count_.size() ? count_[light] : 0; }
    // Binds the views' buffer and the maps for the lighting programs.
    void bind() const;

private:
    ShadowMaps plan_;
    std::vector<int> first_, count_;
    unsigned texture_ = 0, views_ = 0, framebuffer_ = 0, program_ = 0;
    std::map<std::string, unsigned> masked_programs_;  // by the material's texture key
    int texture_size_ = 0, texture_layers_ = 0;
};

}  // namespace senca::gl
