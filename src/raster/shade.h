// Shading (llvmpipe's lp_state_fs.c): where the rasterizer evaluates the lighting model
// (shading/lighting.h) - per vertex (Gouraud, called by the vertex stage), per triangle (flat,
// called by setup) or per visible sample (Phong) - with textured materials' parameters at the
// point (shading/surface.h), and the interpolation of each visible sample's attributes.
#pragma once

#include <vector>

#include "core/image.h"
#include "raster/frame.h"

namespace senca::raster {

// A point to shade, as each method makes it: Gouraud at a vertex, flat at a triangle's centroid
// or provoking vertex, Phong at a visible sample.
struct SurfacePoint {
    Vec3 position;        // world space
    Vec3 normal;          // unit (or zero), the surface's outward one: before a map tilts it
    bool back = false;    // two-sided lighting of a back face: the (tilted) normal is reversed
    ShadingPoint texture;  // where a textured material's textures are looked up
    // The frame a normal or bump map tilts the normal in (frame.normal = normal, its dP/du, dP/dv
    // and handedness), with the tangent still to be made orthogonal to the normal; has_frame
    // false where there is none (no texture coordinates), and the maps then leave the normal.
    bool has_frame = false;
    SurfaceFrame frame;
    Vec3 tangent;
};

// What shading a point gives: the colour the vertex, triangle or sample gets (the lighting
// model's sum, clamped in the classic mode) and the terms it is the sum of (the passes).
struct Shaded {
    Color color;
    LightingTerms terms;
};

// The one shading step of every method (they differ only in where they call it): a textured
// material's parameters at the point (material_at), its normal and bump maps tilting the normal
// in the point's frame, the side drawn, the lighting model, its colour. parameters, if given, is
// a copy of material that the textured parameters are written into (so a run of samples of one
// material copies it once); null makes a copy per call.
Shaded shade(const Frame& frame, const SurfacePoint& point, const Material& material, Material* parameters = nullptr);
// The same at kLanes points of one untextured material (unit normals, or zero, already on the
// side drawn): the colours, and the terms into *terms where given (only the passes need them,
// and a copy of them is 480 bytes).
Vec3Of<FloatLanes> shade(const Frame& frame, const Vec3Of<FloatLanes>& position, const Vec3Of<FloatLanes>& normal,
                         const Material& material, LightingTermsOf<FloatLanes>* terms);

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
