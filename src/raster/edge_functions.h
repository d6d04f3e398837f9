// Triangle coverage by edge functions (Pineda 1988) on a 1/256-pixel grid, with the top-left rule.
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/sample_pattern.h"

namespace senca {

// A triangle on screen in 1/256-pixel units, y down, with positive area:
// E_2(v_2) = (x1 - x0)(y2 - y0) - (y1 - y0)(x2 - x0) > 0.
struct EdgeFunctions {
    // Edge k runs from vertex k+1 to vertex k+2; E_k(p) = A_k p.x + B_k p.y + C_k is twice the
    // area of (edge, p), positive inside, and E_k / area is the barycentric weight of vertex k.
    int64_t A[3], B[3], C[3];
    // -1 for edges that are not top or left: a sample exactly on such an edge is outside,
    // so two triangles sharing an edge draw each sample on it exactly once.
    int64_t bias[3];
    int64_t area;

    EdgeFunctions(const int32_t x[3], const int32_t y[3]) {
        for (int k = 0; k < 3; ++k) {
            int a = (k + 1) % 3, b = (k + 2) % 3;
            int64_t dx = int64_t(x[b]) - x[a], dy = int64_t(y[b]) - y[a];
            A[k] = -dy;
            B[k] = dx;
            C[k] = -(A[k] * x[a] + B[k] * y[a]);
            // With y down and positive area, a top edge runs exactly rightward and a left edge upward.
            bool top_left = dy < 0 || (dy == 0 && dx > 0);
            bias[k] = top_left ? 0 : -1;
        }
        area = C[0] + A[0] * x[0] + B[0] * y[0];
    }

    int64_t at(int k, int64_t px, int64_t py) const { return A[k] * px + B[k] * py + C[k]; }
};

// Twice the signed area in 1/256-pixel units; negative for a triangle that is counter-clockwise
// in normalised device coordinates (y up), i.e. front-facing by OpenGL's default GL_CCW.
inline int64_t signed_area(const int32_t x[3], const int32_t y[3]) {
    return int64_t(x[1] - x[0]) * (y[2] - y[0]) - int64_t(y[1] - y[0]) * (x[2] - x[0]);
}

// Calls covered(px, py, sample, e0, e1, e2) for every sample of pixels [x0, x1] x [y0, y1]
// inside the triangle, with the unbiased edge values (the barycentric weights times area).
// kSamples is the pattern's sample count, fixed at compile time so the sample loop unrolls.
template <int kSamples, class Covered>
inline void for_each_covered_sample_of(const EdgeFunctions& edges, const SamplePattern& pattern, int x0, int x1,
                                       int y0, int y1, Covered&& covered) {
    int64_t offset[3][kSamples];  // edge value of sample i relative to its pixel's corner, bias included
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < kSamples; ++i)
            offset[k][i] = edges.A[k] * pattern.offsets[i].x + edges.B[k] * pattern.offsets[i].y + edges.bias[k];
    const int64_t step[3] = {edges.A[0] << kSubpixelBits, edges.A[1] << kSubpixelBits, edges.A[2] << kSubpixelBits};
    int64_t row[3];
    for (int k = 0; k < 3; ++k) row[k] = edges.at(k, int64_t(x0) << kSubpixelBits, int64_t(y0) << kSubpixelBits);
    for (int py = y0; py <= y1; ++py) {
        int64_t e[3] = {row[0], row[1], row[2]};
        bool entered = false;
        int px_begin = x0;
        if (kSamples == 1 && x1 - x0 >= 8) {
            // A wide row: jump to where it enters the triangle. An edge the centre is outside of
            // is entered after ceil(-e / step) pixels when e grows along x, and never otherwise.
            int64_t skip = 0;
            bool never = false;
            for (int k = 0; k < 3; ++k) {
                int64_t value = e[k] + offset[k][0];
                if (value >= 0) continue;
                if (step[k] <= 0) never = true;
                else skip = std::max(skip, (-value + step[k] - 1) / step[k]);
            }
            if (never || skip > x1 - x0) {
                for (int k = 0; k < 3; ++k) row[k] += edges.B[k] << kSubpixelBits;
                continue;
            }
            px_begin = x0 + int(skip);
            for (int k = 0; k < 3; ++k) e[k] += skip * step[k];
        }
        for (int px = px_begin; px <= x1; ++px) {
            bool any_inside = false;
            for (int i = 0; i < kSamples; ++i) {
                int64_t e0 = e[0] + offset[0][i], e1 = e[1] + offset[1][i], e2 = e[2] + offset[2][i];
                if ((e0 | e1 | e2) < 0) continue;  // outside some edge
                any_inside = true;
                covered(px, py, i, e0 - edges.bias[0], e1 - edges.bias[1], e2 - edges.bias[2]);
            }
            // One sample per pixel: a row crosses a convex triangle once, so after leaving it
            // the rest of the row is outside.
            if (kSamples == 1) {
                if (any_inside) entered = true;
                else if (entered) break;
            }
            for (int k = 0; k < 3; ++k) e[k] += step[k];
        }
        for (int k = 0; k < 3; ++k) row[k] += edges.B[k] << kSubpixelBits;
    }
}

template <class Covered>
inline void for_each_covered_sample(const EdgeFunctions& edges, const SamplePattern& pattern, int x0, int x1, int y0,
                                    int y1, Covered&& covered) {
    switch (pattern.count) {
        case 1: for_each_covered_sample_of<1>(edges, pattern, x0, x1, y0, y1, covered); break;
        case 4: for_each_covered_sample_of<4>(edges, pattern, x0, x1, y0, y1, covered); break;
        default: for_each_covered_sample_of<16>(edges, pattern, x0, x1, y0, y1, covered); break;
    }
}

}  // namespace senca
