// Procedural 2-D patterns: their values away from edges and their box-filtered averages.
#include "texture/procedural.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace senca;

namespace {
constexpr Vec2 kPoint{0.0f, 0.0f};  // no footprint: the point value
}

TEST(Checker, ValuesAwayFromEdges) {
    EXPECT_EQ(checker_pattern({0.5f, 0.5f}, kPoint), 0.0f);
    EXPECT_EQ(checker_pattern({1.5f, 0.5f}, kPoint), 1.0f);
    EXPECT_EQ(checker_pattern({0.5f, 1.5f}, kPoint), 1.0f);
    EXPECT_EQ(checker_pattern({1.5f, 1.5f}, kPoint), 0.0f);
    EXPECT_EQ(checker_pattern({-0.5f, 0.5f}, kPoint), 1.0f);
    EXPECT_EQ(checker_pattern({-0.5f, -0.5f}, kPoint), 0.0f);
    // A footprint inside one square changes nothing.
    EXPECT_EQ(checker_pattern({1.5f, 0.5f}, {0.5f, 0.5f}), 1.0f);
}

TEST(Checker, FilteredAverages) {
    // A footprint straddling the edge u = 1 by half each side, inside an even row: half covered.
    EXPECT_NEAR(checker_pattern({1.0f, 0.5f}, {0.5f, 0.1f}), 0.5f, 1e-6f);
    // A quarter of the box past the edge: 1/4 of it in the odd square.
    EXPECT_NEAR(checker_pattern({0.875f, 0.5f}, {0.5f, 0.1f}), 0.25f, 1e-6f);
    // A footprint of one whole period (2 squares) per axis averages exactly to 1/2 anywhere.
    for (float u : {0.1f, 0.77f, 3.3f})
        EXPECT_NEAR(checker_pattern({u, 0.4f}, {2.0f, 2.0f}), 0.5f, 1e-5f);
    // A huge footprint tends to the mean: the leftover part-period is < 2 / width.
    EXPECT_NEAR(checker_pattern({0.3f, 0.6f}, {1000.0f, 1000.0f}), 0.5f, 2e-3f);
    EXPECT_NEAR(checker_pattern({0.3f, 0.6f}, {1e6f, 1e6f}), 0.5f, 1e-6f);
}

TEST(PulseTrain, FilteredMeanIsTheDutyCycle) {
    EXPECT_EQ(filtered_pulse_train(0.1f, 1.0f, 0.3f, 0.0f), 1.0f);
    EXPECT_EQ(filtered_pulse_train(0.4f, 1.0f, 0.3f, 0.0f), 0.0f);
    // Whole periods average to the duty; half a period centred on the pulse's start: (0.25 in, 0.25 out) = 0.5.
    EXPECT_NEAR(filtered_pulse_train(0.37f, 1.0f, 0.3f, 3.0f), 0.3f, 1e-6f);
    EXPECT_NEAR(filtered_pulse_train(0.0f, 1.0f, 0.3f, 0.5f), 0.25f / 0.5f, 1e-6f);
    // Period scaling: the same shape at period 4.
    EXPECT_EQ(filtered_pulse_train(1.0f, 4.0f, 0.3f, 0.0f), 1.0f);
    EXPECT_EQ(filtered_pulse_train(1.3f, 4.0f, 0.3f, 0.0f), 0.0f);
}

TEST(Stripes, ValuesAndMean) {
    EXPECT_EQ(stripes_pattern(0.25f, 0.5f, 0.0f), 1.0f);
    EXPECT_EQ(stripes_pattern(0.75f, 0.5f, 0.0f), 0.0f);
    EXPECT_NEAR(stripes_pattern(0.123f, 0.2f, 50.0f), 0.2f, 1e-5f);
}

TEST(Grid, LinesCentredOnIntegers) {
    EXPECT_EQ(grid_pattern({0.0f, 0.5f}, 0.1f, kPoint), 1.0f);
    EXPECT_EQ(grid_pattern({0.96f, 0.5f}, 0.1f, kPoint), 1.0f);
    EXPECT_EQ(grid_pattern({0.5f, 0.03f}, 0.1f, kPoint), 1.0f);
    EXPECT_EQ(grid_pattern({0.5f, 0.5f}, 0.1f, kPoint), 0.0f);
    EXPECT_EQ(grid_pattern({0.06f, 0.5f}, 0.1f, kPoint), 0.0f);
    // Coverage of lines of width w in both directions: 1 - (1 - w)^2.
    EXPECT_NEAR(grid_pattern({0.3f, 0.3f}, 0.1f, {20.0f, 20.0f}), 1.0f - 0.81f, 1e-5f);
}

TEST(Bricks, MortarBricksAndRowOffset) {
    const BrickLayout layout{{1.0f, 0.5f}, 0.1f, 0.5f};
    EXPECT_EQ(bricks_pattern({0.25f, 0.25f}, layout, kPoint), 0.0f);  // in a brick
    EXPECT_EQ(bricks_pattern({0.25f, 0.02f}, layout, kPoint), 1.0f);  // bed joint at v = 0
    EXPECT_EQ(bricks_pattern({0.98f, 0.25f}, layout, kPoint), 1.0f);  // head joint at u = 1, row 0
    EXPECT_EQ(bricks_pattern({0.5f, 0.25f}, layout, kPoint), 0.0f);   // row 0: u = 0.5 is mid-brick
    EXPECT_EQ(bricks_pattern({0.5f, 0.75f}, layout, kPoint), 1.0f);   // row 1 shifted by half a brick
    EXPECT_EQ(bricks_pattern({0.0f, 0.75f}, layout, kPoint), 0.0f);
    EXPECT_EQ(bricks_pattern({0.5f, -0.25f}, layout, kPoint), 1.0f);  // row -1 is odd too
    // A footprint long in v only, at mid-brick u: the bed joints' share of the height, 0.1 / 0.5.
    EXPECT_NEAR(bricks_pattern({0.3f, 0.2f}, layout, {0.0f, 100.0f}), 0.2f, 1e-4f);
    // Far away: the mortar's area fraction, 1 - (1 - 0.1 / 0.5)(1 - 0.1 / 1) = 0.28.
    EXPECT_NEAR(bricks_pattern({0.3f, 0.2f}, layout, {100.0f, 100.0f}), 0.28f, 1e-4f);
}

TEST(Footprint, WidthIsTheLargerDerivativePerAxis) {
    const Vec2 fw = footprint_width({{0, 0}, {0.1f, -0.02f}, {-0.03f, 0.05f}});
    EXPECT_FLOAT_EQ(fw.x, 0.1f);
    EXPECT_FLOAT_EQ(fw.y, 0.05f);
}
