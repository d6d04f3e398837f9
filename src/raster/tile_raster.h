// Tile rasterization (llvmpipe's lp_rast_tri.c): per tile, in submission order, the coverage of
// every triangle binned there by edge functions with the top-left rule, the alpha test of
// cut-outs, and the depth test; the tile keeps the nearest triangle of every sample and its
// edge values there. Triangles that take the block path (vertices within
// kSmallTriangleExtent) are covered 16 samples at a time on SIMD lanes (small_triangle.h),
// exactly as the general scan would cover them.
#pragma once

#include <vector>

#include "raster/frame.h"

namespace senca::raster {

// Rasterizes tile `tile` (pixels rect) into buffer (sized for a whole tile at the frame's
// sample count); sets buffer's touched rectangle.
void raster_tile(const Frame& frame, const VertexBuffers& vertices, const std::vector<Chunk>& chunks, int tile,
                 const TileRect& rect, TileBuffers& buffer);

}  // namespace senca::raster
