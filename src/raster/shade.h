// Shading (llvmpipe's lp_state_fs.c): where the rasterizer evaluates the lighting model
// (shading/lighting.h) - per vertex (Gouraud, called by the vertex stage), per triangle (flat,
// called by setup) or per visible sample (Phong) - with textured materials' parameters at the
// point (shading/surface.h), and the interpolation of each visible sample's attributes.
#pragma once

#include <vector>

#include "core/image.h"
#include "raster/frame.h"

namespace senca::raster {

// Gouraud: the lighting model at vertices [v_begin, v_end) (positions: theirs on lanes, a short
// block padded), clamped there as OpenGL does, into lit.vertex_color (and terms).
void light_vertices(const Frame& frame, size_t v_begin, size_t v_end, const Vec3Of<FloatLanes>& block_positions,
                    LitColors& lit);

// Flat: the lighting model once for mesh triangle t (front: its side facing the viewer), into
// lit.flat_color[t] (and terms).
void light_flat(const Frame& frame, size_t t, bool front, LitColors& lit);

// Per visible sample of a rasterized tile: its colour (Gouraud, flat: interpolated or the
// triangle's; Phong: the lighting model there), its world position where fog or Phong needs
// it, and with passes its lighting terms; fills buffer.visible.
void shade_samples(const Frame& frame, const VertexBuffers& vertices, const std::vector<Chunk>& chunks, const LitColors& lit,
                   TileBuffers& buffer);

// The commonest Gouraud frame (one sample per pixel, no fog, no passes, no sky): the shade and
// resolve stages in one pass over the tile, each pixel's colour or the background straight
// into the image, the same values shade_samples and resolve_tile would write.
void shade_gouraud_tile(const Frame& frame, const std::vector<Chunk>& chunks, const LitColors& lit, const TileRect& rect,
                        const TileBuffers& buffer, Image& image);

}  // namespace senca::raster
