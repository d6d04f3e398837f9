// OpenGL's fog factors against hand values, and planar against radial distance.
#include <gtest/gtest.h>

#include "shading/fog.h"

using namespace senca;

namespace {
Camera origin_camera() {
    Camera c;
    c.position = {0, 0, 0};
    c.look_at = {0, 0, -1};
    return c;
}
}  // namespace

TEST(Fog, LinearExpAndExp2Factors) {
    Fog fog;
    fog.mode = FogMode::Linear;
    fog.start = 1;
    fog.end = 5;
    EXPECT_NEAR(FogModel(fog, origin_camera()).factor(3), 0.5f, 1e-6f);  // (5 - 3) / (5 - 1)
    EXPECT_EQ(FogModel(fog, origin_camera()).factor(0), 1.0f);           // clamped below start
    EXPECT_EQ(FogModel(fog, origin_camera()).factor(9), 0.0f);           // clamped past end
    fog.mode = FogMode::Exp;
    fog.density = 0.5f;
    EXPECT_NEAR(FogModel(fog, origin_camera()).factor(2), std::exp(-1.0f), 1e-6f);  // e^-(0.5 * 2)
    fog.mode = FogMode::Exp2;
    EXPECT_NEAR(FogModel(fog, origin_camera()).factor(4), std::exp(-4.0f), 1e-6f);  // e^-((0.5 * 4)^2)
}

TEST(Fog, PlanarAndRadialDistance) {
    Fog fog;
    fog.mode = FogMode::Linear;
    fog.distance = FogDistance::Planar;
    EXPECT_NEAR(FogModel(fog, origin_camera()).distance({3, 0, -4}), 4.0f, 1e-6f);  // |z_eye|
    fog.distance = FogDistance::Radial;
    EXPECT_NEAR(FogModel(fog, origin_camera()).distance({3, 0, -4}), 5.0f, 1e-6f);  // |p - eye|
}

TEST(Fog, BlendsTowardTheFogColour) {
    Fog fog;
    fog.mode = FogMode::Linear;
    fog.start = 0;
    fog.end = 4;
    fog.color = {1, 1, 1};
    Color c = FogModel(fog, origin_camera()).apply({0.2f, 0.4f, 0.0f}, {0, 0, -1});  // f = 3/4
    EXPECT_NEAR(c.x, 0.75f * 0.2f + 0.25f, 1e-6f);
    EXPECT_NEAR(c.y, 0.75f * 0.4f + 0.25f, 1e-6f);
    EXPECT_NEAR(c.z, 0.25f, 1e-6f);
    fog.mode = FogMode::None;
    EXPECT_EQ(FogModel(fog, origin_camera()).apply({0.2f, 0.4f, 0.0f}, {0, 0, -100}).x, 0.2f);
}
