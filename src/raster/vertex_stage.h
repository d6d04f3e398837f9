// The vertex stage: clip-space positions, outcodes and screen positions of every vertex of the
// frame's mesh; with Gouraud shading the lighting model at every vertex (shade.h), a SIMD
// register's worth of vertices at a time.
#pragma once

#include "raster/frame.h"

namespace senca::raster {

// Sizes the buffers (they only grow) and fills them; Gouraud: lit.vertex_color (and terms).
void run_vertex_stage(const Frame& frame, VertexBuffers& vertices, LitColors& lit);

// Perspective division and the viewport transform (glViewport over the whole image,
// glDepthRange(0, 1)), with y flipped so row 0 is the top; x, y snapped to 1/256 pixel
// (rounded to nearest even; the guard band keeps them in range). For one clip position
// (F = float) or kLanes of them (F = FloatLanes), with the same operations: the vertex stage
// projects vertices, setup the vertices that clipping makes.
template <class F, class I>
inline void project_of(const Frame& frame, F x, F y, F z, F w, I& screen_x, I& screen_y, F& depth, F& inv_w) {
    inv_w = 1.0f / w;
    const F sx = (x * inv_w + 1.0f) * 0.5f * float(frame.width);
    const F sy = (1.0f - y * inv_w) * 0.5f * float(frame.height);
    screen_x = round_to_int(sx * float(kSubpixelScale));
    screen_y = round_to_int(sy * float(kSubpixelScale));
    depth = (z * inv_w) * 0.5f + 0.5f;
}
inline ScreenVertex project(const Frame& frame, const Vec4& c) {
    ScreenVertex v;
    project_of(frame, c.x, c.y, c.z, c.w, v.x, v.y, v.z, v.inv_w);
    return v;
}

}  // namespace senca::raster
