// The BRDF models of shading/reflectance.h in both backends: the rasterizer's lighting model must
// draw pi f(wo, wi) I cos(theta_i) with the path tracer's own f, and each model meets its
// paper's formula at hand-computed angles.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shading/lighting.h"
#include "shading/reflectance.h"
#include "trace/bsdf.h"
#include "trace/path_tracer.h"

namespace senca {
namespace {

constexpr float kPiF = 3.14159265358979f;

// A camera far up the +z axis and a viewer at infinity, so v = +z... is replaced per case by a
// local viewer placed along the wanted direction (the lighting model takes v from the eye).
ShadingSettings bare_settings() {
    ShadingSettings s;
    s.global_ambient = {0, 0, 0};
    s.local_viewer = true;
    s.clamp = false;
    return s;
}

Vec3 direction(float theta_degrees, float phi_degrees) {
    const float t = theta_degrees * kPiF / 180, p = phi_degrees * kPiF / 180;
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

// The raster terms (diffuse + specular) at the origin with normal +z, a directional light of
// unit intensity arriving from wi and the eye in direction wo.
Color raster_reflection(const Material& m, const Vec3& wi, const Vec3& wo) {
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = -wi;
    sun.ambient = {0, 0, 0};
    sun.diffuse = {1, 1, 1};
    sun.specular = {1, 1, 1};
    Camera eye;
    eye.position = wo * 10.0f;
    eye.look_at = {0, 0, 0};
    eye.up = std::abs(wo.z) > 0.9f ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
    LightingModel model({sun}, bare_settings(), eye);
    LightingTerms t = model.evaluate({0, 0, 0}, {0, 0, 1}, m);
    return t.diffuse + t.specular;
}

Material material_of(ScatteringModel model) {
    Material m;
    m.bsdf = model;
    m.ambient = {0, 0, 0};
    m.diffuse = {0.7f, 0.45f, 0.2f};
    m.specular = {0.9f, 0.6f, 0.3f};
    m.shininess = 24;
    m.roughness = 0.35f;
    m.metallic = 0.4f;
    return m;
}

TEST(Reflectance, RasterDrawsPiTimesTheTracersBrdf) {
    // pi f cos(theta_i) against the lighting model's terms for every BRDF model, at random
    // direction pairs in the upper hemisphere. Bound: relative 2e-5 (float rounding in two
    // differently ordered evaluations of the same formulas; the view vector also goes through
    // a normalisation of 10 wo).
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> theta(2.0f, 85.0f), phi(0.0f, 360.0f);
    for (ScatteringModel model : {ScatteringModel::Lambert, ScatteringModel::Phong, ScatteringModel::OrenNayar,
                                  ScatteringModel::Conductor, ScatteringModel::Plastic,
                                  ScatteringModel::MetallicRoughness}) {
        const Material m = material_of(model);
        const trace::Bsdf bsdf = trace::bsdf_for(m);
        for (int k = 0; k < 200; ++k) {
            const Vec3 wi = direction(theta(rng), phi(rng)), wo = direction(theta(rng), phi(rng));
            const Color expected = bsdf.f(wo, wi) * (kPiF * wi.z);
            const Color got = raster_reflection(m, wi, wo);
            for (int c = 0; c < 3; ++c) {
                const float e = (&expected.x)[c], g = (&got.x)[c];
                ASSERT_NEAR(g, e, 2e-5f * std::max(1.0f, std::abs(e)))
                    << "model " << int(model) << " case " << k << " channel " << c;
            }
        }
    }
}

TEST(Reflectance, OrenNayarAgainstThePaper) {
    // sigma = 0 is Lambert.
    OrenNayarCoefficients lambert = oren_nayar_coefficients(0.0f);
    EXPECT_FLOAT_EQ(lambert.a, 1.0f);
    EXPECT_FLOAT_EQ(lambert.b, 0.0f);
    // sigma = 0.5 rad: A = 1 - 0.5 * 0.25 / 0.58, B = 0.45 * 0.25 / 0.34.
    OrenNayarCoefficients c = oren_nayar_coefficients(0.5f);
    EXPECT_NEAR(c.a, 1.0f - 0.125f / 0.58f, 1e-6f);
    EXPECT_NEAR(c.b, 0.1125f / 0.34f, 1e-6f);
    // theta_i = 60, theta_o = 30 degrees in the same plane (phi_i = phi_o): the paper's
    // A + B cos(0) sin(60) tan(30) = A + B * 0.5, from cosines alone.
    const Vec3 wi = direction(60, 0), wo = direction(30, 0);
    EXPECT_NEAR(oren_nayar_factor_of(wi.z, wo.z, dot(wi, wo), c), c.a + c.b * 0.5f, 1e-6f);
    // Opposite azimuths: cos(phi_i - phi_o) = -1, the max(0, .) leaves A.
    const Vec3 wo_back = direction(30, 180);
    EXPECT_NEAR(oren_nayar_factor_of(wi.z, wo_back.z, dot(wi, wo_back), c), c.a, 1e-6f);
    // Azimuths 90 degrees apart: cos = 0.
    const Vec3 wo_side = direction(30, 90);
    EXPECT_NEAR(oren_nayar_factor_of(wi.z, wo_side.z, dot(wi, wo_side), c), c.a, 1e-6f);
    // Retro-reflection brightens a rough surface: seen from the light's direction it is brighter
    // than Lambert (A + B sin tan > 1 at 60 degrees for sigma = 0.5: 0.78 + 0.33 * 1.5 = 1.28).
    EXPECT_GT(oren_nayar_factor_of(wi.z, wi.z, 1.0f, c), 1.2f);
}

TEST(Reflectance, MetallicRoughnessEnds) {
    Material m = material_of(ScatteringModel::MetallicRoughness);
    m.metallic = 1.0f;
    MicrofacetParameters metal = microfacet_parameters(m);
    EXPECT_EQ(metal.coat_f0, m.diffuse);  // a metal reflects its base colour...
    EXPECT_EQ(metal.base, Color(0.0f));   // ...and has no diffuse base
    m.metallic = 0.0f;
    MicrofacetParameters dielectric = microfacet_parameters(m);
    EXPECT_EQ(dielectric.coat_f0, Color(kDielectricF0));
    EXPECT_EQ(dielectric.base, m.diffuse);
    EXPECT_FLOAT_EQ(metal.alpha, 0.35f * 0.35f);  // glTF: alpha = roughness^2
    // At normal incidence the raster's metal highlight is pi F0 D(1) G2 / 4 with D(1) = 1 / (pi alpha^2).
    m.metallic = 1.0f;
    const Vec3 up{0, 0, 1};
    const Color got = raster_reflection(m, up, up);
    const float alpha = metal.alpha;
    const float g2 = ggx_g2_of(1.0f, 1.0f, alpha);  // 1: no masking straight on
    EXPECT_FLOAT_EQ(g2, 1.0f);
    const float expected = kPiF * (1.0f / (kPiF * alpha * alpha)) * g2 / 4.0f;
    EXPECT_NEAR(got.x, m.diffuse.x * expected, 1e-4f * expected);
    EXPECT_NEAR(got.z, m.diffuse.z * expected, 1e-4f * expected);
}

TEST(Reflectance, NormalisedPhongLobeHasUnitAlbedoAtNormalIncidence) {
    // Integral over the hemisphere of (n + 2) / (2 pi) cos^n(alpha) cos(theta) with the mirror
    // direction along the normal: exactly 1 (Lafortune and Willems 1994). Midpoint rule over
    // theta (the azimuth integral is 2 pi): error well under 1e-3 at 4000 steps for n <= 100.
    for (float n : {1.0f, 10.0f, 100.0f}) {
        double sum = 0;
        const int steps = 4000;
        for (int i = 0; i < steps; ++i) {
            const double t = (i + 0.5) * (kPiF / 2) / steps;
            sum += phong_lobe_of(float(std::cos(t)), n) * std::cos(t) * std::sin(t) * (kPiF / 2) / steps * 2 * kPiF;
        }
        EXPECT_NEAR(sum, 1.0, 1e-3) << n;
    }
}

}  // namespace
}  // namespace senca
