// Perlin's improved noise and its sums: range, lattice zeros, continuity, the analytic
// gradient, and band-limiting by the footprint.
#include "texture/noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "texture/solid.h"

using namespace senca;

namespace {

std::vector<Vec3> random_points(int count, float extent, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> coord(-extent, extent);
    std::vector<Vec3> points(static_cast<size_t>(count));
    for (Vec3& p : points) p = {coord(rng), coord(rng), coord(rng)};
    return points;
}

double variance(const std::vector<float>& values) {
    double mean = 0, square = 0;
    for (float v : values) mean += v;
    mean /= double(values.size());
    for (float v : values) square += (v - mean) * (v - mean);
    return square / double(values.size());
}

}  // namespace

TEST(PerlinNoise, StaysInItsRangeAndUsesIt) {
    float lo = 0, hi = 0;
    for (const Vec3& p : random_points(400000, 40.0f, 1)) {
        const float n = perlin_noise(p);
        lo = std::min(lo, n);
        hi = std::max(hi, n);
    }
    // The documented bound of noise.h; and a working noise reaches well past half of it.
    EXPECT_LE(hi, 1.04f);
    EXPECT_GE(lo, -1.04f);
    EXPECT_GT(hi, 0.7f);
    EXPECT_LT(lo, -0.7f);
}

TEST(PerlinNoise, IsZeroAtLatticePointsAndPeriodic) {
    for (int x = -6; x <= 6; x += 3)
        for (int y = -5; y <= 7; y += 4)
            for (int z = 250; z <= 260; z += 5) EXPECT_EQ(perlin_noise(Vec3(float(x), float(y), float(z))), 0.0f);
    // Period 256 along each axis; float positions near 256 keep ~1e-5 of the fraction, so 1e-4.
    for (const Vec3& p : random_points(50, 3.0f, 2)) {
        EXPECT_NEAR(perlin_noise(p + Vec3(256, 0, 0)), perlin_noise(p), 1e-4f);
        EXPECT_NEAR(perlin_noise(p + Vec3(0, 0, -256)), perlin_noise(p), 1e-4f);
    }
}

// The lattice index of a cell is its floor mod 256 for every finite coordinate: far cells and
// negative ones repeat the cells near the origin exactly (the fractional parts here are exact in
// float), and from 2^31 on, where every float is a multiple of 256, the index is 0.
TEST(PerlinNoise, FarAndNegativeCellsRepeatTheLatticeExactly) {
    const Vec3 near{0.25f, 0.625f, 0.375f};
    for (const float shift : {256.0f * 1000.0f, -256.0f, -256.0f * 4096.0f, 256.0f * 2048.0f}) {
        EXPECT_EQ(perlin_noise({near.x + shift, near.y, near.z}), perlin_noise(near)) << shift;
        EXPECT_EQ(perlin_noise({near.x, near.y, near.z + shift}), perlin_noise(near)) << shift;
    }
    for (const float far : {2147483648.0f, 2147483904.0f, -2147483648.0f, -3.0e9f, 1.0e20f, -3.4e38f}) {
        EXPECT_EQ(perlin_noise({far, near.y, near.z}), perlin_noise({0.0f, near.y, near.z})) << far;
        EXPECT_EQ(perlin_noise({near.x, far, near.z}), perlin_noise({near.x, 0.0f, near.z})) << far;
    }
    EXPECT_NE(perlin_noise({0.0f, near.y, near.z}), 0.0f);  // so the comparisons above say something
}

TEST(PerlinNoise, IsContinuous) {
    // |grad| is at most ~3 (12 unit-ish planes, fade slopes <= 1.875), so a step of 1e-3 moves
    // the value by < 3e-3; a discontinuity (a wrong corner) would jump by ~0.1 or more.
    for (const Vec3& p : random_points(2000, 20.0f, 3))
        for (const Vec3& step : {Vec3(1e-3f, 0, 0), Vec3(0, 1e-3f, 0), Vec3(0, 0, 1e-3f)})
            EXPECT_LT(std::abs(perlin_noise(p + step) - perlin_noise(p)), 3e-3f);
    // Across a cell face: from just below to just above an integer.
    EXPECT_LT(std::abs(perlin_noise({2.9999f, 0.3f, 0.6f}) - perlin_noise({3.0001f, 0.3f, 0.6f})), 1e-3f);
}

TEST(PerlinNoise, AnalyticGradientEqualsFiniteDifferences) {
    // Central differences with h = 1e-3: truncation h^2 f''' / 6 ~ 1e-5, float rounding
    // 1e-7 / h ~ 1e-4 at |p| <= 8, so 2e-3 is a safe margin while a wrong term is off by > 0.1.
    const float h = 1e-3f;
    for (const Vec3& p : random_points(500, 8.0f, 4)) {
        const NoiseSample s = perlin_noise_gradient(p);
        EXPECT_FLOAT_EQ(s.value, perlin_noise(p));
        for (int k = 0; k < 3; ++k) {
            Vec3 e;
            e[k] = h;
            const float fd = (perlin_noise(p + e) - perlin_noise(p - e)) / (2 * h);
            EXPECT_NEAR(s.gradient[k], fd, 2e-3f) << "axis " << k;
        }
    }
}

TEST(PerlinNoise, MeanAbsoluteValueIsTheConstantTurbulenceFadesTo) {
    double sum = 0;
    const auto points = random_points(400000, 50.0f, 5);
    for (const Vec3& p : points) sum += std::abs(perlin_noise(p));
    // 4e5 samples (correlated within a cell, ~1e5 cells): the standard error is < 1e-3.
    EXPECT_NEAR(sum / double(points.size()), kMeanAbsNoise, 3e-3);
}

TEST(Fbm, AnalyticGradientEqualsFiniteDifferences) {
    const OctaveParameters octaves{4, 2.0f, 0.5f};
    const float h = 1e-3f;
    // Octave 4 has frequency 8: truncation grows by 8^2 and rounding by 8, so 2e-2.
    for (const Vec3& p : random_points(200, 4.0f, 6)) {
        const NoiseSample s = fbm_gradient(p, octaves, 0.01f);
        EXPECT_NEAR(s.value, fbm(p, octaves, 0.01f), 1e-6f);
        for (int k = 0; k < 3; ++k) {
            Vec3 e;
            e[k] = h;
            const float fd = (fbm(p + e, octaves, 0.01f) - fbm(p - e, octaves, 0.01f)) / (2 * h);
            EXPECT_NEAR(s.gradient[k], fd, 2e-2f) << "axis " << k;
        }
    }
}

TEST(Fbm, VarianceDropsAsTheFootprintGrows) {
    const OctaveParameters octaves{8, 2.0f, 0.5f};
    const auto points = random_points(20000, 30.0f, 7);
    std::vector<double> variances;
    for (float footprint : {0.0f, 0.05f, 0.2f, 0.5f, 1.0f}) {
        std::vector<float> values;
        for (const Vec3& p : points) values.push_back(fbm(p, octaves, footprint));
        variances.push_back(variance(values));
    }
    for (size_t i = 1; i < variances.size(); ++i) EXPECT_LT(variances[i], variances[i - 1]) << i;
    // A footprint of a whole noise period fades even the first octave (width 1 > 0.75): flat.
    EXPECT_EQ(variances.back(), 0.0);
    // Octave fades: 1 at Nyquist's safe side, 0 past it, halfway between.
    EXPECT_EQ(octave_fade(0.2f), 1.0f);
    EXPECT_EQ(octave_fade(0.75f), 0.0f);
    EXPECT_NEAR(octave_fade(0.475f), 0.5f, 1e-6f);
}

TEST(Turbulence, FadesToItsMeanNotToZero) {
    const OctaveParameters octaves{5, 2.0f, 0.5f};
    // Every octave faded: sum of amplitudes times the mean of |noise|, at any point.
    const float expected = octave_amplitude_sum(octaves) * kMeanAbsNoise;
    EXPECT_NEAR(turbulence({0.3f, 7.1f, -2.2f}, octaves, 10.0f), expected, 1e-6f);
    // Unfiltered, its average over space is the same number (3e-3 per octave, see above).
    double sum = 0;
    const auto points = random_points(100000, 40.0f, 8);
    for (const Vec3& p : points) sum += turbulence(p, octaves, 0.0f);
    EXPECT_NEAR(sum / double(points.size()), expected, 6e-3);
}

TEST(SolidPatterns, StayInUnitRangeAndFadeToTheirMeans) {
    const MarbleParameters marble;
    const WoodParameters wood;
    const GraniteParameters granite;
    for (const Vec3& p : random_points(5000, 5.0f, 9)) {
        for (float t : {marble_pattern(p, marble, 0.0f), wood_pattern(p, wood, 0.0f), granite_pattern(p, granite, 0.0f)}) {
            EXPECT_GE(t, 0.0f);
            EXPECT_LE(t, 1.0f);
        }
        // With a footprint wider than the veins and rings, the sine and cosine fade out: 1/2.
        EXPECT_FLOAT_EQ(marble_pattern(p, marble, 5.0f), 0.5f);
        EXPECT_FLOAT_EQ(wood_pattern(p, wood, 5.0f), 0.5f);
    }
}
