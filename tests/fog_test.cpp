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

TEST(Fog, HeightFogIntegratesTheDensityAlongTheRay) {
    // Eye at the origin (origin_camera); density 0.2 at height 0, falloff 0.5 per unit.
    Fog fog;
    fog.mode = FogMode::Height;
    fog.density = 0.2f;
    fog.height = 0.0f;
    fog.falloff = 0.5f;
    const FogModel model(fog, origin_camera());
    // A level ray (p_y = e_y = 0): tau = density * L, here 0.2 * 5.
    EXPECT_NEAR(model.factor_at({3, 0, -4}), std::exp(-1.0f), 1e-6f);
    // A ray climbing to y = 4 over L = 5 (p = (0, 4, -3)): tau = 0.2 * 5 * (1 - e^-2) / 2.
    const float climbing = std::exp(-0.2f * 5 * (1 - std::exp(-2.0f)) / 2);
    EXPECT_NEAR(model.factor_at({0, 4, -3}), climbing, 1e-6f);
    // The same against a midpoint-rule integral of the density along the segment.
    double tau = 0;
    const int steps = 10000;
    for (int i = 0; i < steps; ++i) {
        const double y = 4.0 * (i + 0.5) / steps;
        tau += 0.2 * std::exp(-0.5 * y) * 5.0 / steps;
    }
    EXPECT_NEAR(model.factor_at({0, 4, -3}), std::exp(-tau), 1e-6);
    // Looking down into the fog is thicker than level, level thicker than up.
    EXPECT_LT(model.factor_at({0, -4, -3}), model.factor_at({3, 0, -4}));
    EXPECT_GT(model.factor_at({0, 4, -3}), model.factor_at({3, 0, -4}));
    // A nearly level ray (x = falloff * dy tiny) is continuous with the level one.
    EXPECT_NEAR(model.factor_at({3, 1e-7f, -4}), std::exp(-1.0f), 1e-6f);
    // Falloff 0 is uniform fog: OpenGL's exp fog of the radial distance.
    fog.falloff = 0.0f;
    EXPECT_NEAR(FogModel(fog, origin_camera()).factor_at({0, 4, -3}), std::exp(-1.0f), 1e-6f);
    // The eye above the fog's reference height sees thinner fog: e^(-falloff (e_y - height)).
    fog.falloff = 0.5f;
    fog.height = -2.0f;  // the eye is 2 units above it: density 0.2 e^-1 at the eye's height
    EXPECT_NEAR(FogModel(fog, origin_camera()).factor_at({3, 0, -4}), std::exp(-1.0f * std::exp(-1.0f)), 1e-6f);
}
