// Coverage of a small triangle in one step: the 16 sample points of a block (4x4 pixels at one
// sample per pixel, 2x2 at four, one pixel at sixteen) tested against the three edge functions
// at once on SIMD lanes (GCC/Clang vector extensions), with the same top-left rule as
// for_each_covered_sample and so exactly the same samples covered.
//
// Most triangles of a dense mesh cover a pixel or two; for them the per-row and per-pixel
// loop of the general path costs more than the test itself (llvmpipe has the same special
// case for triangles within a 4x4 or 16x16 block).
#pragma once

#include <immintrin.h>

#include <algorithm>
#include <cstdint>

#include "raster/edge_functions.h"
#include "raster/sample_pattern.h"
#include "shading/lanes.h"

namespace senca {

constexpr int kBlockLanes = 16;  // sample points per block, for every pattern
// The block is held in parts of the target's native vector width (shading/lanes.h's NativeInts):
// GCC lowers a vector comparison wider than the hardware's to scalar code.
constexpr int kBlockParts = kBlockLanes / kNativeLanes;

// kBlockLanes values, lane l in part l / kNativeLanes.
template <class Part>
struct BlockOf {
    Part part[kBlockParts];
    auto operator[](int lane) const { return part[lane / kNativeLanes][lane % kNativeLanes]; }
    void set(int lane, decltype(Part{}[0]) value) { part[lane / kNativeLanes][lane % kNativeLanes] = value; }
};
using BlockInts = BlockOf<NativeInts>;
using BlockFloats = BlockOf<NativeFloats>;

// Vertices spread over less than this many 1/256-pixel units (64 pixels) in x and in y keep
// every edge value at a block's sample points within int32: |A|, |B| < 2^14 and the points
// lie within 2^14 + 5 * 256 units of every vertex, so |E| < 2 * 2^14 * 1.08 * 2^14 < 2^30.
constexpr int32_t kSmallTriangleExtent = 64 << kSubpixelBits;

// Setup drops triangles covering no sample when their bounds span at most this many pixels
// (tiny_triangle_coverage below): 3 measured faster than 2 and 4 on the million-triangle sphere.
constexpr int kTinySpan = 3;

// The block geometry of a sample pattern: kBlockPixels x kBlockPixels pixels, each with its
// samples on consecutive lanes, so a block row is kBlockLanes / kBlockPixels consecutive
// entries of a row-major, sample-interleaved buffer.
constexpr int block_pixels(int samples) { return samples == 1 ? 4 : samples == 4 ? 2 : 1; }

// Where each lane's sample point lies relative to the block's top-left corner (1/256 pixel),
// and which pixel of the block it belongs to.
struct BlockLayout {
    BlockInts offset_x, offset_y;  // sample position from the block corner
    // rect[lo][hi]: -1 on lanes whose pixel column (or row) within the block is in [lo, hi]
    BlockInts columns[4][4], rows[4][4];
    // The first and the last part holding lanes of pixel row r of the block.
    int first_part_of_row[4], last_part_of_row[4];
    // One sample per pixel: a tiny triangle's coverage bit (tiny_triangle_coverage's bit
    // row * kTinySpan + column) of each lane's pixel; 0 outside the kTinySpan x kTinySpan corner.
    BlockInts tiny_bit;
    int samples;
    int pixels;  // the block is pixels x pixels

    explicit BlockLayout(const SamplePattern& pattern) : samples(pattern.count), pixels(block_pixels(pattern.count)) {
        for (int lane = 0; lane < kBlockLanes; ++lane) {
            const int sample = lane % samples, pixel = lane / samples;
            const int column = pixel % pixels, row = pixel / pixels;
            offset_x.set(lane, column * kSubpixelScale + pattern.offsets[sample].x);
            offset_y.set(lane, row * kSubpixelScale + pattern.offsets[sample].y);
            tiny_bit.set(lane, samples == 1 && column < kTinySpan && row < kTinySpan
                                   ? int32_t(1u << (row * kTinySpan + column)) : 0);
            for (int lo = 0; lo < 4; ++lo)
                for (int hi = 0; hi < 4; ++hi) {
                    columns[lo][hi].set(lane, column >= lo && column <= hi ? -1 : 0);
                    rows[lo][hi].set(lane, row >= lo && row <= hi ? -1 : 0);
                }
        }
        const int row_lanes = kBlockLanes / pixels;  // a row's samples are consecutive lanes
        for (int row = 0; row < 4; ++row) {
            const int first_lane = std::min(row, pixels - 1) * row_lanes;
            first_part_of_row[row] = first_lane / kNativeLanes;
            last_part_of_row[row] = (first_lane + row_lanes - 1) / kNativeLanes;
        }
    }
};

// -1 where a condition holds, 0 elsewhere: a comparison's result on lanes already is one.
inline int32_t as_mask(bool condition) { return -int32_t(condition); }
inline NativeInts as_mask(const NativeInts& condition) { return condition; }

// Edge k of a triangle (vertices x, y in 1/256 pixel, positive area, spread less than
// kSmallTriangleExtent) relative to a corner (1/256 pixel) no farther from the vertices than
// the bounding box widened by a block: A_k, B_k and E_k at the corner, exact in int32, and
// the top-left rule's bias (EdgeFunctions'). For one triangle (I = int32_t) or a register's
// worth (I = NativeInts, as setup computes them), with the same integer operations.
template <class I>
inline void edges_at_corner(const I x[3], const I y[3], I corner_x, I corner_y, I at_corner[3], I a[3], I b[3],
                            I bias[3]) {
    for (int k = 0; k < 3; ++k) {
        // Vertices relative to the corner: every product then fits int32, and
        // E_k = A_k (p.x - v.x) + B_k (p.y - v.y) is exactly EdgeFunctions' int64 value.
        const int from = (k + 1) % 3, to = (k + 2) % 3;
        const I dx = x[to] - x[from], dy = y[to] - y[from];
        a[k] = -dy;
        b[k] = dx;
        at_corner[k] = -(a[k] * (x[from] - corner_x) + b[k] * (y[from] - corner_y));
        // With y down and positive area, a top edge runs exactly rightward and a left edge
        // upward. Bitwise, not ||: the compiler then does not branch on the edge's direction,
        // which is as good as random from one small triangle to the next.
        const I top_left = as_mask(dy < 0) | (as_mask(dy == 0) & as_mask(dx > 0));
        bias[k] = ~top_left;
    }
}

// Whether a triangle whose covered pixels [px0, px1] x [py0, py1] span at most kSpan x kSpan
// covers the one sample point (sample_x, sample_y from a pixel's corner, 1/256 pixel) of any
// of them, by edges_at_corner's values at the corner of pixel (px0, py0): the block path's
// test (the same integers, the same top-left rule), made in setup. -1 (true) for larger
// bounds, which it does not test. A third of a dense mesh's triangles cover no sample at all;
// so found before they are stored and binned, they cost the raster stage nothing. coverage
// gets bit dy * kSpan + dx set where the sample of pixel (px0 + dx, py0 + dy) is covered, and
// 0 for larger bounds: the raster stage then tests nothing more.
template <int kSpan, class I>
inline I tiny_triangle_coverage(const I at_corner[3], const I a[3], const I b[3], const I bias[3], I px0, I px1,
                                I py0, I py1, int32_t sample_x, int32_t sample_y, I& coverage) {
    static_assert(kSpan * kSpan <= 31);
    const I tiny = as_mask(px1 - px0 < kSpan) & as_mask(py1 - py0 < kSpan);
    // E_k + bias_k at the first pixel's sample, then a pixel to the right adds 256 A_k and one
    // down 256 B_k: the same integers as A_k x + B_k y at each point.
    I row_start[3];
    for (int k = 0; k < 3; ++k) row_start[k] = at_corner[k] + a[k] * sample_x + b[k] * sample_y + bias[k];
    I bits = I{};
    for (int dy = 0; dy < kSpan; ++dy) {
        I e[3] = {row_start[0], row_start[1], row_start[2]};
        for (int dx = 0; dx < kSpan; ++dx) {
            const I in_bounds = as_mask(px0 + dx <= px1) & as_mask(py0 + dy <= py1);
            bits |= in_bounds & as_mask((e[0] | e[1] | e[2]) >= 0) & int32_t(1u << (dy * kSpan + dx));
            for (int k = 0; k < 3; ++k) e[k] += a[k] * kSubpixelScale;
        }
        for (int k = 0; k < 3; ++k) row_start[k] += b[k] * kSubpixelScale;
    }
    coverage = bits & tiny;
    return as_mask(bits != 0) | ~tiny;
}

// A triangle's edge functions relative to a pixel origin, in int32. The triangle (x, y in
// 1/256 pixel, positive area) must spread less than kSmallTriangleExtent in x and y, and the
// origin and every block evaluated must lie within its bounding box widened by a block.
struct BlockEdges {
    int32_t at_origin[3];  // E_k at the origin pixel's top-left corner
    int32_t a[3], b[3];    // A_k, B_k (EdgeFunctions' coefficients)
    int32_t bias[3];       // the top-left rule, as EdgeFunctions::bias

    __attribute__((always_inline)) BlockEdges(const int32_t x[3], const int32_t y[3], int origin_x, int origin_y) {
        edges_at_corner<int32_t>(x, y, origin_x * kSubpixelScale, origin_y * kSubpixelScale, at_origin, a, b, bias);
    }
    BlockEdges() = default;  // filled in by the caller
};

// The samples of one block inside a triangle: inside is -1 on lanes whose sample lies in the
// triangle (top-left rule) and whose pixel column within the block is in [column_lo,
// column_hi] and row in [row_lo, row_hi], 0 elsewhere; e1, e2 are the unbiased edge values
// E_1, E_2 there (the barycentric weights of vertices 1 and 2 times the area), equal to those
// of EdgeFunctions and for_each_covered_sample. The block's top-left pixel is (dx, dy)
// pixels from the edges' origin.
struct BlockCoverage {
    BlockInts inside, e1, e2;
    // Parts outside [part_lo, part_hi] lie outside the rows asked for: inside, e1 and e2 are 0
    // there. (Most small triangles' rows fit one part: the other's edges are not evaluated.)
    int part_lo, part_hi;
};

inline BlockCoverage cover_block_at(const BlockEdges& edges, const int32_t at_corner[3], const BlockLayout& layout,
                                    int column_lo, int column_hi, int row_lo, int row_hi);

inline BlockCoverage cover_block(const BlockEdges& edges, const BlockLayout& layout, int dx, int dy, int column_lo,
                                 int column_hi, int row_lo, int row_hi) {
    int32_t at_corner[3];
    for (int k = 0; k < 3; ++k)
        at_corner[k] = edges.at_origin[k] + edges.a[k] * (dx * kSubpixelScale) + edges.b[k] * (dy * kSubpixelScale);
    return cover_block_at(edges, at_corner, layout, column_lo, column_hi, row_lo, row_hi);
}

// Part p of a block's coverage from the edge values at its corner and each lane's A_k x + B_k y
// (its sample's offset in the block): E_k = at_corner_k + offset_k, exact integers.
inline void cover_part(const BlockEdges& edges, const int32_t at_corner[3], const NativeInts offset[3],
                       const BlockInts& columns, const BlockInts& rows, int p, BlockCoverage& cover) {
    const NativeInts e1 = at_corner[1] + offset[1];
    const NativeInts e2 = at_corner[2] + offset[2];
    const NativeInts biased_or = (at_corner[0] + edges.bias[0] + offset[0]) | (e1 + edges.bias[1]) | (e2 + edges.bias[2]);
    cover.inside.part[p] = (biased_or >= 0) & columns.part[p] & rows.part[p];
    cover.e1.part[p] = e1;
    cover.e2.part[p] = e2;
}

// The same with the edge values at the block's corner given.
inline BlockCoverage cover_block_at(const BlockEdges& edges, const int32_t at_corner[3], const BlockLayout& layout,
                                    int column_lo, int column_hi, int row_lo, int row_hi) {
    const BlockInts& columns = layout.columns[column_lo][column_hi];
    const BlockInts& rows = layout.rows[row_lo][row_hi];
    BlockCoverage cover;
    cover.part_lo = layout.first_part_of_row[row_lo];
    cover.part_hi = layout.last_part_of_row[row_hi];
    for (int p = 0; p < kBlockParts; ++p) {
        if (p < cover.part_lo || p > cover.part_hi) {
            cover.inside.part[p] = cover.e1.part[p] = cover.e2.part[p] = NativeInts{};
            continue;
        }
        const NativeInts ox = layout.offset_x.part[p], oy = layout.offset_y.part[p];
        NativeInts offset[3];
        for (int k = 0; k < 3; ++k) offset[k] = edges.a[k] * ox + edges.b[k] * oy;
        cover_part(edges, at_corner, offset, columns, rows, p, cover);
    }
    return cover;
}

// Covers pixels [x0, x1] x [y0, y1] of a triangle block by block: calls
// block(cover, block_x, block_y) for each block, whose top-left pixel (block_x, block_y)
// keeps the block's pixels below end_x and end_y (a block at the buffer's edge is shifted
// back, its lanes already covered by the previous block masked off); edges are the
// triangle's at the corner of pixel (origin_x, origin_y). Conditions as for BlockEdges, with
// x1 < end_x, y1 < end_y and end_x - x0, end_y - y0 at least a block.
template <class Block>
inline void for_each_block(const BlockEdges& edges, int origin_x, int origin_y, const BlockLayout& layout, int x0,
                           int x1, int y0, int y1, int end_x, int end_y, Block&& block) {
    const int size = layout.pixels;
    if (x1 - x0 < size && y1 - y0 < size) {
        // Most triangles: one block.
        const int block_x = std::min(x0, end_x - size), block_y = std::min(y0, end_y - size);
        block(cover_block(edges, layout, block_x - origin_x, block_y - origin_y, x0 - block_x, x1 - block_x,
                          y0 - block_y, y1 - block_y),
              block_x, block_y);
        return;
    }
    // Several blocks: each lane's A_k x + B_k y (its sample's offset in the block) is the same
    // in every block, so made once; a block adds its corner's E_k (cover_block_at's integers,
    // summed in another order, so exactly the same values).
    BlockInts lane_offset[3];
    for (int k = 0; k < 3; ++k)
        for (int p = 0; p < kBlockParts; ++p)
            lane_offset[k].part[p] = edges.a[k] * layout.offset_x.part[p] + edges.b[k] * layout.offset_y.part[p];
    // A block to the right adds A_k times its width to the corner's E_k (the last one of a row
    // may be shifted back: its corner is made afresh).
    int32_t column_step[3];
    for (int k = 0; k < 3; ++k) column_step[k] = edges.a[k] * (size * kSubpixelScale);
    for (int by = y0; by <= y1; by += size) {
        const int block_y = std::min(by, end_y - size);
        const int row_lo = by - block_y, row_hi = std::min(y1, by + size - 1) - block_y;
        int32_t row_corner[3], step_corner[3];
        for (int k = 0; k < 3; ++k) {
            row_corner[k] = edges.at_origin[k] + edges.b[k] * ((block_y - origin_y) * kSubpixelScale);
            step_corner[k] = row_corner[k] + edges.a[k] * ((x0 - origin_x) * kSubpixelScale);
        }
        for (int bx = x0; bx <= x1; bx += size) {
            const int block_x = std::min(bx, end_x - size);
            const int column_lo = bx - block_x, column_hi = std::min(x1, bx + size - 1) - block_x;
            int32_t at_corner[3];
            for (int k = 0; k < 3; ++k) {
                at_corner[k] = block_x == bx ? step_corner[k]
                                             : row_corner[k] + edges.a[k] * ((block_x - origin_x) * kSubpixelScale);
                step_corner[k] += column_step[k];
            }
            const BlockInts& columns = layout.columns[column_lo][column_hi];
            const BlockInts& rows = layout.rows[row_lo][row_hi];
            BlockCoverage cover;  // every part: a block of the loop mostly has all its rows
            cover.part_lo = 0;
            cover.part_hi = kBlockParts - 1;
            for (int p = 0; p < kBlockParts; ++p) {
                const NativeInts offset[3] = {lane_offset[0].part[p], lane_offset[1].part[p], lane_offset[2].part[p]};
                cover_part(edges, at_corner, offset, columns, rows, p, cover);
            }
            block(cover, block_x, block_y);
        }
    }
}

// The same from the triangle's vertices.
template <class Block>
inline void for_each_block(const int32_t x[3], const int32_t y[3], const BlockLayout& layout, int x0, int x1, int y0,
                           int y1, int end_x, int end_y, Block&& block) {
    const BlockEdges edges(x, y, x0, y0);
    for_each_block(edges, x0, y0, layout, x0, x1, y0, y1, end_x, end_y, block);
}

}  // namespace senca
