// The fill rule: shared edges are drawn exactly once, with no gaps, for any triangles.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "raster/edge_functions.h"
#include "raster/small_triangle.h"

using namespace senca;

namespace {

struct Grid {
    int width, height;
    std::vector<int> count;
    Grid(int w, int h) : width(w), height(h), count(size_t(w) * h, 0) {}
    // Rasterizes the triangle as the renderer does: orient to positive area, then cover.
    void draw(int32_t x[3], int32_t y[3], const SamplePattern& pattern) {
        if (signed_area(x, y) == 0) return;
        if (signed_area(x, y) < 0) {
            std::swap(x[1], x[2]);
            std::swap(y[1], y[2]);
        }
        EdgeFunctions edges(x, y);
        for_each_covered_sample(edges, pattern, 0, width - 1, 0, height - 1,
                                [&](int px, int py, int, int64_t, int64_t, int64_t) { ++count[size_t(py) * width + px]; });
    }
};

}  // namespace

TEST(EdgeFunctions, AreaAndBarycentricWeights) {
    int32_t x[3] = {0, 10 * 256, 0}, y[3] = {0, 0, 10 * 256};
    ASSERT_GT(signed_area(x, y), 0);
    EdgeFunctions e(x, y);
    EXPECT_EQ(e.area, int64_t(2560) * 2560);
    // At each vertex its own weight is the whole area and the others are zero.
    for (int v = 0; v < 3; ++v)
        for (int k = 0; k < 3; ++k) EXPECT_EQ(e.at(k, x[v], y[v]), k == v ? e.area : 0);
}

TEST(EdgeFunctions, TopLeftRuleOnAnAxisAlignedSquare) {
    // Two triangles splitting the square [2, 6) x [2, 6) pixels, edges through pixel corners:
    // exactly the 16 pixels whose centres are inside are drawn, each once.
    Grid grid(8, 8);
    SamplePattern centre = sample_pattern(1);
    int32_t ax[3] = {2 * 256, 6 * 256, 6 * 256}, ay[3] = {2 * 256, 2 * 256, 6 * 256};
    int32_t bx[3] = {2 * 256, 6 * 256, 2 * 256}, by[3] = {2 * 256, 6 * 256, 6 * 256};
    grid.draw(ax, ay, centre);
    grid.draw(bx, by, centre);
    int drawn = 0;
    for (int py = 0; py < 8; ++py)
        for (int px = 0; px < 8; ++px) {
            int c = grid.count[py * 8 + px];
            bool inside = px >= 2 && px < 6 && py >= 2 && py < 6;
            EXPECT_EQ(c, inside ? 1 : 0) << px << "," << py;
            drawn += c;
        }
    EXPECT_EQ(drawn, 16);
}

TEST(EdgeFunctions, SamplesExactlyOnEdgesFollowTopLeft) {
    // A square whose edges pass through pixel centres (x = 2.5 .. 5.5): the left and top
    // columns and rows of centres are in, the right and bottom ones out.
    Grid grid(8, 8);
    SamplePattern centre = sample_pattern(1);
    int32_t lo = 2 * 256 + 128, hi = 5 * 256 + 128;
    int32_t ax[3] = {lo, hi, hi}, ay[3] = {lo, lo, hi};
    int32_t bx[3] = {lo, hi, lo}, by[3] = {lo, hi, hi};
    grid.draw(ax, ay, centre);
    grid.draw(bx, by, centre);
    for (int py = 0; py < 8; ++py)
        for (int px = 0; px < 8; ++px) {
            bool inside = px >= 2 && px < 5 && py >= 2 && py < 5;
            EXPECT_EQ(grid.count[py * 8 + px], inside ? 1 : 0) << px << "," << py;
        }
}

TEST(EdgeFunctions, RandomFansAreWatertight) {
    // Thousands of triangles in random fans around random centres, vertices at random
    // 1/256-pixel positions: every pixel is drawn at most once, and every pixel whose
    // centre is clearly inside the fan is drawn exactly once.
    std::mt19937 rng(12345);
    const int size = 64;
    int triangles = 0;
    for (int fan = 0; fan < 200; ++fan) {
        for (int samples : {1, 4, 16}) {
            SamplePattern pattern = sample_pattern(samples);
            Grid grid(size, size);
            std::uniform_int_distribution<int32_t> coord(16 * 256, 48 * 256);
            int32_t cx = coord(rng), cy = coord(rng);
            int spokes = 3 + int(rng() % 14);
            std::vector<double> angles(spokes);
            std::uniform_real_distribution<double> unit(0.0, 1.0);
            for (int i = 0; i < spokes; ++i) angles[i] = (i + 0.2 + 0.6 * unit(rng)) * 2 * M_PI / spokes;
            std::vector<int32_t> ox(spokes), oy(spokes);
            for (int i = 0; i < spokes; ++i) {
                double r = (4 + 12 * unit(rng)) * 256;
                ox[i] = cx + int32_t(std::lround(r * std::cos(angles[i])));
                oy[i] = cy + int32_t(std::lround(r * std::sin(angles[i])));
            }
            std::vector<int> sample_count(size_t(size) * size, 0);
            for (int i = 0; i < spokes; ++i) {
                int j = (i + 1) % spokes;
                int32_t x[3] = {cx, ox[i], ox[j]}, y[3] = {cy, oy[i], oy[j]};
                if (signed_area(x, y) < 0) {
                    std::swap(x[1], x[2]);
                    std::swap(y[1], y[2]);
                }
                if (signed_area(x, y) == 0) continue;
                ++triangles;
                EdgeFunctions edges(x, y);
                for_each_covered_sample(edges, pattern, 0, size - 1, 0, size - 1,
                                        [&](int px, int py, int s, int64_t, int64_t, int64_t) {
                                            ++sample_count[size_t(py) * size + px];
                                            (void)s;
                                        });
            }
            // Per-sample uniqueness: a pixel has at most `samples` hits in total.
            for (int v : sample_count) ASSERT_LE(v, samples);
            if (samples != 1) continue;
            // Pixel centres inside the fan's outer polygon (winding number, away from its
            // boundary) must be drawn exactly once; centres on spokes included.
            for (int py = 0; py < size; ++py)
                for (int px = 0; px < size; ++px) {
                    double qx = px + 0.5, qy = py + 0.5, winding = 0;
                    bool near_outer = false;
                    for (int i = 0; i < spokes; ++i) {
                        int j = (i + 1) % spokes;
                        double ax = ox[i] / 256.0, ay = oy[i] / 256.0, bx = ox[j] / 256.0, by = oy[j] / 256.0;
                        double d = std::atan2(by - qy, bx - qx) - std::atan2(ay - qy, ax - qx);
                        while (d > M_PI) d -= 2 * M_PI;
                        while (d < -M_PI) d += 2 * M_PI;
                        winding += d;
                        double t = std::clamp(((qx - ax) * (bx - ax) + (qy - ay) * (by - ay)) /
                                                  ((bx - ax) * (bx - ax) + (by - ay) * (by - ay)),
                                              0.0, 1.0);
                        if (std::hypot(ax + t * (bx - ax) - qx, ay + t * (by - ay) - qy) < 0.01) near_outer = true;
                    }
                    int c = sample_count[size_t(py) * size + px];
                    if (near_outer) continue;
                    int expected = std::fabs(winding) > M_PI ? 1 : 0;
                    ASSERT_EQ(c, expected) << "fan " << fan << " pixel " << px << "," << py;
                }
        }
    }
    EXPECT_GT(triangles, 2000);
}

TEST(EdgeFunctions, BlockCoverageEqualsTheGeneralScan) {
    // Random triangles from under a pixel to the block path's limit (64 pixels across), many
    // with vertices on a coarse grid so samples fall exactly on edges and the top-left rule
    // decides, covered block by block (as the rasterizer does, inside a 64x64 tile whose edge
    // shifts the last blocks back) and by the general scan over the same pixels: the same
    // samples, each once, with the same edge values E_1, E_2 (integers, so exactly equal).
    std::mt19937 rng(2024);
    int compared = 0;
    long covered_samples = 0;
    for (int samples : {1, 4, 16}) {
        const SamplePattern pattern = sample_pattern(samples);
        const BlockLayout layout(pattern);
        std::vector<int> hits(size_t(64) * 64 * samples, 0);
        std::vector<int64_t> hit_e1(hits.size()), hit_e2(hits.size());
        for (int trial = 0; trial < 4000; ++trial) {
            // Vertex spread: mostly a few pixels, sometimes up to 63; on a 1/256 or 1/8 grid.
            const int32_t spread = (trial % 5 == 0) ? kSmallTriangleExtent - 1 : int32_t(1 + rng() % (6 * 256));
            const int32_t grid = (trial % 2) ? 1 : 32;
            std::uniform_int_distribution<int32_t> coord(0, spread / grid);
            int32_t x[3], y[3];
            const int32_t base_x = int32_t(rng() % (64 * 256)), base_y = int32_t(rng() % (64 * 256));
            for (int k = 0; k < 3; ++k) x[k] = base_x + coord(rng) * grid, y[k] = base_y + coord(rng) * grid;
            if (signed_area(x, y) == 0) continue;
            if (signed_area(x, y) < 0) std::swap(x[1], x[2]), std::swap(y[1], y[2]);
            const EdgeFunctions edges(x, y);
            // The pixels whose centres' floor lies in the bounding box (a superset of the
            // covered ones), clipped to the tile [0, 64)^2 and sometimes to a random edge.
            int x0 = std::max(0, *std::min_element(x, x + 3) >> kSubpixelBits);
            int x1 = std::min(63, *std::max_element(x, x + 3) >> kSubpixelBits);
            int y0 = std::max(0, *std::min_element(y, y + 3) >> kSubpixelBits);
            int y1 = std::min(63, *std::max_element(y, y + 3) >> kSubpixelBits);
            if (rng() % 4 == 0) x0 += int(rng() % 3), y1 -= int(rng() % 3);
            if (x0 > x1 || y0 > y1) continue;
            for_each_block(x, y, layout, x0, x1, y0, y1, 64, 64, [&](const BlockCoverage& cover, int bx, int by) {
                ASSERT_TRUE(bx >= 0 && by >= 0 && bx + layout.pixels <= 64 && by + layout.pixels <= 64);
                for (int lane = 0; lane < kBlockLanes; ++lane) {
                    if (!cover.inside[lane]) continue;
                    const int pixel = lane / samples, sample = lane % samples;
                    const int px = bx + pixel % layout.pixels, py = by + pixel / layout.pixels;
                    const size_t at = (size_t(py) * 64 + px) * samples + sample;
                    ++hits[at];
                    hit_e1[at] = cover.e1[lane];
                    hit_e2[at] = cover.e2[lane];
                }
            });
            int expected_count = 0;
            for_each_covered_sample(edges, pattern, x0, x1, y0, y1, [&](int px, int py, int i, int64_t, int64_t e1, int64_t e2) {
                const size_t at = (size_t(py) * 64 + px) * samples + i;
                ASSERT_EQ(hits[at], 1) << "samples " << samples << " trial " << trial << " pixel " << px << "," << py;
                ASSERT_EQ(hit_e1[at], e1);
                ASSERT_EQ(hit_e2[at], e2);
                ++expected_count;
            });
            // Nothing covered that the general scan does not cover (blocks reach at most three
            // pixels beyond the rectangle, and one tile).
            int block_count = 0;
            for (int py = std::max(0, y0 - 3); py <= std::min(63, y1 + 3); ++py)
                for (int px = std::max(0, x0 - 3); px <= std::min(63, x1 + 3); ++px)
                    for (int i = 0; i < samples; ++i) {
                        block_count += hits[(size_t(py) * 64 + px) * samples + i];
                        hits[(size_t(py) * 64 + px) * samples + i] = 0;
                    }
            ASSERT_EQ(block_count, expected_count) << "samples " << samples << " trial " << trial;
            covered_samples += expected_count;
            ++compared;
        }
    }
    // Most trials are compared, and they cover samples (the test is not vacuous).
    EXPECT_GT(compared, 9000);
    EXPECT_GT(covered_samples, 500000);
}

TEST(EdgeFunctions, TinyTriangleTestAgreesWithTheGeneralScan) {
    // Setup drops a triangle whose covered pixels span at most 3 x 3 (2 x 2 tested too) when
    // it covers none of their sample points (one sample per pixel, at the pixel's centre):
    // random triangles of up to four pixels across, many with vertices on a coarse grid so that samples fall
    // on edges and the top-left rule decides. The test must say "covers" exactly when the
    // general scan finds a sample, and its coverage bits (which the raster stage takes as they
    // are) must name exactly the pixels the scan covers, for one triangle and on lanes.
    std::mt19937 rng(77);
    const SamplePattern pattern = sample_pattern(1);
    const int32_t sample_x = pattern.offsets[0].x, sample_y = pattern.offsets[0].y;
    int tested = 0, empty = 0, covering = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const int32_t grid = (trial % 2) ? 1 : 64;
        std::uniform_int_distribution<int32_t> coord(0, 4 * 256 / grid);
        int32_t x[3], y[3];
        const int32_t base_x = int32_t(rng() % (32 * 256)), base_y = int32_t(rng() % (32 * 256));
        for (int k = 0; k < 3; ++k) x[k] = base_x + coord(rng) * grid, y[k] = base_y + coord(rng) * grid;
        if (signed_area(x, y) == 0) continue;
        if (signed_area(x, y) < 0) std::swap(x[1], x[2]), std::swap(y[1], y[2]);
        // The pixels whose sample point lies in the bounding box, as setup bounds them.
        const int32_t min_x = *std::min_element(x, x + 3), max_x = *std::max_element(x, x + 3);
        const int32_t min_y = *std::min_element(y, y + 3), max_y = *std::max_element(y, y + 3);
        const int px0 = -((sample_x - min_x) >> kSubpixelBits), px1 = (max_x - sample_x) >> kSubpixelBits;
        const int py0 = -((sample_y - min_y) >> kSubpixelBits), py1 = (max_y - sample_y) >> kSubpixelBits;
        if (px0 > px1 || py0 > py1 || px1 - px0 > 2 || py1 - py0 > 2) continue;
        bool scan_covers = false;
        int32_t scan_bits = 0;  // bit dy * 3 + dx: the sample of pixel (px0 + dx, py0 + dy) covered
        for_each_covered_sample(EdgeFunctions(x, y), pattern, px0, px1, py0, py1,
                                [&](int px, int py, int, int64_t, int64_t, int64_t) {
                                    scan_covers = true;
                                    scan_bits |= 1 << ((py - py0) * 3 + (px - px0));
                                });
        int32_t at[3], a[3], b[3], bias[3];
        edges_at_corner<int32_t>(x, y, px0 * kSubpixelScale, py0 * kSubpixelScale, at, a, b, bias);
        int32_t coverage = -1;
        const bool covers =
            tiny_triangle_coverage<3, int32_t>(at, a, b, bias, px0, px1, py0, py1, sample_x, sample_y, coverage) != 0;
        ASSERT_EQ(covers, scan_covers) << "trial " << trial;
        ASSERT_EQ(coverage, scan_bits) << "trial " << trial;
        // Bounds beyond the span are not tested: "covers", and no coverage bits.
        const bool small_bounds = px1 - px0 <= 1 && py1 - py0 <= 1;
        int32_t coverage_2 = -1;
        const bool covers_2 =
            tiny_triangle_coverage<2, int32_t>(at, a, b, bias, px0, px1, py0, py1, sample_x, sample_y, coverage_2) != 0;
        ASSERT_EQ(covers_2, small_bounds ? scan_covers : true) << "trial " << trial;
        if (!small_bounds) {
            ASSERT_EQ(coverage_2, 0) << "trial " << trial;
        } else {
            // The same pixels, numbered by rows of two.
            int32_t bits_2 = 0;
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx)
                    if (scan_bits & (1 << (dy * 3 + dx))) bits_2 |= 1 << (dy * 2 + dx);
            ASSERT_EQ(coverage_2, bits_2) << "trial " << trial;
        }
        // The same triangle on every lane of a part.
        NativeInts lx[3], ly[3], lat[3], la[3], lb[3], lbias[3];
        for (int k = 0; k < 3; ++k) lx[k] = NativeInts{} + x[k], ly[k] = NativeInts{} + y[k];
        edges_at_corner<NativeInts>(lx, ly, NativeInts{} + px0 * kSubpixelScale, NativeInts{} + py0 * kSubpixelScale, lat, la,
                                  lb, lbias);
        NativeInts lane_coverage;
        const NativeInts lanes =
            tiny_triangle_coverage<3, NativeInts>(lat, la, lb, lbias, NativeInts{} + px0, NativeInts{} + px1,
                                                  NativeInts{} + py0, NativeInts{} + py1, sample_x, sample_y, lane_coverage);
        for (int l = 0; l < kNativeLanes; ++l) {
            ASSERT_EQ(lanes[l] != 0, scan_covers) << "trial " << trial;
            ASSERT_EQ(lane_coverage[l], scan_bits) << "trial " << trial;
        }
        ++tested;
        (scan_covers ? covering : empty) += 1;
    }
    // Both outcomes occur often (the test is not vacuous).
    EXPECT_GT(tested, 5000);
    EXPECT_GT(empty, 1000);
    EXPECT_GT(covering, 1000);
}
