// The Owen-scrambled Sobol' sampler: stratification (nets), low discrepancy, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "trace/pixel_sampler.h"

using namespace senca;
using namespace senca::trace;

namespace {

std::vector<Vec2> points(uint32_t n, uint32_t pair, int px, int py, uint32_t seed) {
    PixelSampler sampler(px, py, seed);
    std::vector<Vec2> out;
    for (uint32_t i = 0; i < n; ++i) {
        sampler.start(i);
        Vec2 p{};
        for (uint32_t k = 0; k <= pair; ++k) p = sampler.next_2d();
        out.push_back(p);
    }
    return out;
}

TEST(PixelSampler, UnscrambledSobolIsTheKnownSequence) {
    // Sobol' dimension 1 is van der Corput's radical inverse; dimension 2 (direction numbers
    // 1/2, 3/4, 5/8, 15/16, ...) in index (not Gray-code) order is 0, 1/2, 3/4, 1/4, 5/8, 1/8, 3/8, 7/8.
    const float van_der_corput[8] = {0, 0.5f, 0.25f, 0.75f, 0.125f, 0.625f, 0.375f, 0.875f};
    const float second[8] = {0, 0.5f, 0.75f, 0.25f, 0.625f, 0.125f, 0.375f, 0.875f};
    for (uint32_t i = 0; i < 8; ++i) {
        EXPECT_FLOAT_EQ(to_unit_float(sobol_0(i)), van_der_corput[i]) << i;
        EXPECT_FLOAT_EQ(to_unit_float(sobol_1(i)), second[i]) << i;
    }
}

// Every power-of-two prefix of a pixel's points, in every pair of dimensions, is a (0, m, 2)-net:
// for each split m = a + b, each of the 2^a x 2^b elementary boxes holds exactly one point
// (b = 0 is the 1-D statement: each of the 2^m intervals of the first dimension holds one).
TEST(PixelSampler, PowerOfTwoPrefixesAreZeroMTwoNets) {
    for (uint32_t m = 0; m <= 10; ++m) {
        const uint32_t n = 1u << m;
        for (uint32_t pair : {0u, 1u, 5u, 17u})
            for (auto [px, py] : {std::pair{0, 0}, {3, 7}, {511, 200}}) {
                const std::vector<Vec2> pts = points(n, pair, px, py, 42);
                for (uint32_t a = 0; a <= m; ++a) {
                    const uint32_t b = m - a;
                    std::set<uint64_t> boxes;
                    for (const Vec2& p : pts) {
                        ASSERT_GE(p.x, 0.0f);
                        ASSERT_LT(p.x, 1.0f);
                        ASSERT_GE(p.y, 0.0f);
                        ASSERT_LT(p.y, 1.0f);
                        const uint64_t bx = uint64_t(p.x * float(1u << a)), by = uint64_t(p.y * float(1u << b));
                        boxes.insert(bx << 32 | by);
                    }
                    EXPECT_EQ(boxes.size(), n) << "m " << m << " split " << a << "+" << b << " pair " << pair;
                }
            }
    }
}

// The exact star discrepancy of a 2-D point set: the largest gap between the fraction of points
// in an anchored box [0, x) x [0, y) and its area, over the boxes the points themselves bound.
double star_discrepancy(const std::vector<Vec2>& pts) {
    std::vector<double> xs{1.0}, ys{1.0};
    for (const Vec2& p : pts) {
        xs.push_back(p.x);
        ys.push_back(p.y);
    }
    const double n = double(pts.size());
    double worst = 0;
    for (double x : xs)
        for (double y : ys) {
            int open = 0, closed = 0;
            for (const Vec2& p : pts) {
                open += p.x < x && p.y < y;
                closed += p.x <= x && p.y <= y;
            }
            worst = std::max({worst, x * y - open / n, closed / n - x * y});
        }
    return worst;
}

TEST(PixelSampler, StarDiscrepancyIsFarBelowRandom) {
    const uint32_t n = 256;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    double random_mean = 0, sobol_worst = 0;
    for (int trial = 0; trial < 4; ++trial) {
        std::vector<Vec2> random(n);
        for (Vec2& p : random) p = {uniform(rng), uniform(rng)};
        random_mean += star_discrepancy(random) / 4;
        sobol_worst = std::max(sobol_worst, star_discrepancy(points(n, uint32_t(trial), trial, 2 * trial, 1)));
    }
    std::printf("star discrepancy, %u points: random %.4f, scrambled Sobol' (worst of 4) %.4f\n", n, random_mean,
                sobol_worst);
    // Random points: about 1/sqrt(n) (here ~0.06); a (0, m, 2)-net: O(log n / n) (~0.01).
    EXPECT_LT(sobol_worst, 0.4 * random_mean);
    EXPECT_LT(sobol_worst, 0.03);
}

TEST(PixelSampler, PixelsAndSeedsAreDecorrelatedAndDeterministic) {
    const std::vector<Vec2> a = points(16, 0, 1, 2, 0), b = points(16, 0, 1, 2, 0);
    const std::vector<Vec2> c = points(16, 0, 2, 1, 0), d = points(16, 0, 1, 2, 1), e = points(16, 1, 1, 2, 0);
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].x, b[i].x);
        EXPECT_EQ(a[i].y, b[i].y);
    }
    auto differs = [&](const std::vector<Vec2>& o) {
        for (size_t i = 0; i < a.size(); ++i)
            if (a[i].x != o[i].x || a[i].y != o[i].y) return true;
        return false;
    };
    EXPECT_TRUE(differs(c));
    EXPECT_TRUE(differs(d));
    EXPECT_TRUE(differs(e));
}

TEST(PixelSampler, NestedUniformScrambleIsABijectionOnBlocks) {
    // An Owen scramble maps each aligned block of 2^k values onto an aligned block of 2^k values.
    for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
        std::set<uint32_t> images;
        for (uint32_t i = 0; i < 64; ++i) images.insert(nested_uniform_scramble(i, seed) >> 6);
        EXPECT_EQ(images.size(), 1u);
        std::set<uint32_t> low;
        for (uint32_t i = 0; i < 64; ++i) low.insert(nested_uniform_scramble(i, seed) & 63u);
        EXPECT_EQ(low.size(), 64u);
    }
}

}  // namespace
