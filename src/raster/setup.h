// Setup and binning (llvmpipe's lp_setup_tri.c): per triangle trivial reject, homogeneous
// clipping, snapping to 1/256 pixel, culling, the block path's edge functions, dropping tiny
// triangles that cover no sample (a register's worth of triangles at a time where none needs
// clipping); flat shading: the lighting model once per triangle (shade.h); binning into tiles.
#pragma once

#include <vector>

#include "raster/frame.h"

namespace senca::raster {

// Sets up every chunk of the frame's triangles (chunks sized to the frame, reusing their
// arrays); flat: lit.flat_color (and terms).
void run_setup_stage(const Frame& frame, const VertexBuffers& vertices, std::vector<Chunk>& chunks, LitColors& lit);

}  // namespace senca::raster
