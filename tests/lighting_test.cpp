// The lighting equation against values computed by hand, one term and light type at a time.
#include <gtest/gtest.h>

#include "shading/lighting.h"
#include "shading/lighting_lanes.h"

using namespace senca;

namespace {

constexpr float kEps = 1e-5f;

// A camera at (0, 0, 5) looking at the origin: the viewer at infinity is along +z.
Camera test_camera() {
    Camera c;
    c.position = {0, 0, 5};
    c.look_at = {0, 0, 0};
    return c;
}

ShadingSettings no_global_ambient(SpecularModel specular = SpecularModel::Blinn, bool local_viewer = false) {
    ShadingSettings s;
    s.global_ambient = {0, 0, 0};
    s.specular = specular;
    s.local_viewer = local_viewer;
    return s;
}

Material black_material() {
    Material m;
    m.ambient = m.diffuse = m.specular = m.emission = {0, 0, 0};
    return m;
}

Light directional(const Vec3& travel) {
    Light l;
    l.type = LightType::Directional;
    l.direction = normalize(travel);
    return l;
}

void expect_color(const Color& c, float r, float g, float b, float eps = kEps) {
    EXPECT_NEAR(c.x, r, eps);
    EXPECT_NEAR(c.y, g, eps);
    EXPECT_NEAR(c.z, b, eps);
}

}  // namespace

TEST(Lighting, GlobalAmbientAndEmissionNeedNoLight) {
    ShadingSettings s;
    s.global_ambient = {0.5f, 0.5f, 0.5f};
    Material m = black_material();
    m.ambient = {0.2f, 0.4f, 0.6f};
    m.emission = {0.1f, 0.0f, 0.0f};
    LightingModel model({}, s, test_camera());
    LightingTerms t = model.evaluate({0, 0, 0}, {0, 0, 1}, m);
    expect_color(t.ambient, 0.1f, 0.2f, 0.3f);  // p_a G_a
    expect_color(t.emission, 0.1f, 0, 0);       // p_e
    expect_color(model.shade({0, 0, 0}, {0, 0, 1}, m), 0.2f, 0.2f, 0.3f);
    // Normals do not matter for ambient light.
    expect_color(model.shade({0, 0, 0}, {1, 0, 0}, m), 0.2f, 0.2f, 0.3f);
}

TEST(Lighting, LambertIsCosineOfIncidence) {
    Light light = directional({0, 0, -1});  // travels toward -z: l = +z
    light.diffuse = {1.0f, 0.5f, 0.25f};
    Material m = black_material();
    m.diffuse = {0.8f, 0.8f, 0.8f};
    LightingModel model({light}, no_global_ambient(), test_camera());
    expect_color(model.evaluate({0, 0, 0}, {0, 0, 1}, m).diffuse, 0.8f, 0.4f, 0.2f);
    // 60 degrees from the light: cos = 1/2.
    Vec3 tilted{std::sin(radians(60)), 0, std::cos(radians(60))};
    expect_color(model.evaluate({0, 0, 0}, tilted, m).diffuse, 0.4f, 0.2f, 0.1f);
    // Facing away: max(0, .) gives nothing.
    expect_color(model.evaluate({0, 0, 0}, {0, 0, -1}, m).diffuse, 0, 0, 0);
}

TEST(Lighting, BlinnHalfVectorAtFortyFiveDegrees) {
    // l at 45 degrees, v = +z: h is 22.5 degrees from n, so spec = cos(22.5)^f.
    Light light = directional({-1, 0, -1});
    Material m = black_material();
    m.specular = {1, 1, 1};
    m.shininess = 10;
    LightingModel model({light}, no_global_ambient(SpecularModel::Blinn), test_camera());
    float expected = std::pow(std::cos(kPi / 8), 10.0f);
    expect_color(model.evaluate({0, 0, 0}, {0, 0, 1}, m).specular, expected, expected, expected);
}

TEST(Lighting, PhongMirrorDirectionAtFortyFiveDegrees) {
    // r = 2 (n.l) n - l = (-1, 0, 1)/sqrt 2, r.v = 1/sqrt 2, (1/sqrt 2)^10 = 1/32.
    Light light = directional({-1, 0, -1});
    Material m = black_material();
    m.specular = {1, 0.5f, 0.25f};
    m.shininess = 10;
    LightingModel model({light}, no_global_ambient(SpecularModel::Phong), test_camera());
    expect_color(model.evaluate({0, 0, 0}, {0, 0, 1}, m).specular, 1 / 32.0f, 0.5f / 32, 0.25f / 32);
}

TEST(Lighting, NoHighlightFromALightBehindTheSurface) {
    Light light = directional({0, 0, 1});  // comes from behind
    light.ambient = {0.5f, 0.5f, 0.5f};
    Material m = black_material();
    m.ambient = {1, 1, 1};
    m.specular = {1, 1, 1};
    m.shininess = 0;  // pow(x, 0) would be 1 everywhere: only the n.l test stops it
    LightingModel model({light}, no_global_ambient(), test_camera());
    LightingTerms t = model.evaluate({0, 0, 0}, {0, 0, 1}, m);
    expect_color(t.specular, 0, 0, 0);
    expect_color(t.ambient, 0.5f, 0.5f, 0.5f);  // the light's ambient part still counts
}

TEST(Lighting, LocalViewerUsesTheDirectionToTheEye) {
    // Point at (5, 0, 0), eye at (0, 0, 5): v = (-1, 0, 1)/sqrt 2. Light straight down the normal.
    Light light = directional({0, 0, -1});
    Material m = black_material();
    m.specular = {1, 1, 1};
    m.shininess = 2;
    LightingModel local({light}, no_global_ambient(SpecularModel::Phong, true), test_camera());
    LightingModel infinite({light}, no_global_ambient(SpecularModel::Phong, false), test_camera());
    // r = n = +z; local: r.v = 1/sqrt 2 -> 1/2; infinite: r.v = 1 -> 1.
    expect_color(local.evaluate({5, 0, 0}, {0, 0, 1}, m).specular, 0.5f, 0.5f, 0.5f);
    expect_color(infinite.evaluate({5, 0, 0}, {0, 0, 1}, m).specular, 1, 1, 1);
}

TEST(Lighting, PointLightAttenuation) {
    Light light;
    light.type = LightType::Point;
    light.position = {0, 0, 2};
    light.constant_attenuation = 1;
    light.linear_attenuation = 0.5f;
    light.quadratic_attenuation = 0.25f;
    light.ambient = {0.3f, 0.3f, 0.3f};
    Material m = black_material();
    m.diffuse = {0.9f, 0.6f, 0.3f};
    m.ambient = {1, 1, 1};
    LightingModel model({light}, no_global_ambient(), test_camera());
    // d = 2: 1 / (1 + 0.5 * 2 + 0.25 * 4) = 1/3, on the diffuse and on the light's ambient part.
    LightingTerms t = model.evaluate({0, 0, 0}, {0, 0, 1}, m);
    expect_color(t.diffuse, 0.3f, 0.2f, 0.1f);
    expect_color(t.ambient, 0.1f, 0.1f, 0.1f);
    EXPECT_NEAR(attenuation(light, 2.0f), 1.0f / 3.0f, kEps);

    // The physical inverse square: [0, 0, 1] at d = 4 gives 1/16.
    light.constant_attenuation = 0;
    light.linear_attenuation = 0;
    light.quadratic_attenuation = 1;
    EXPECT_NEAR(attenuation(light, 4.0f), 1.0f / 16.0f, kEps);
    // Directional lights are never attenuated.
    Light sun = directional({0, -1, 0});
    sun.quadratic_attenuation = 1;
    EXPECT_EQ(attenuation(sun, 100.0f), 1.0f);
}

TEST(Lighting, SpotConeAndExponent) {
    Light spot;
    spot.type = LightType::Spot;
    spot.position = {0, 0, 2};
    spot.direction = {0, 0, -1};
    spot.cutoff_degrees = 30;
    spot.exponent = 2;
    spot.ambient = {1, 1, 1};
    Material m = black_material();
    m.diffuse = {1, 1, 1};
    m.ambient = {1, 1, 1};
    LightingModel model({spot}, no_global_ambient(), test_camera());

    // On the axis: spot factor 1, n.l = 1.
    expect_color(model.evaluate({0, 0, 0}, {0, 0, 1}, m).diffuse, 1, 1, 1);
    // At (1, 0, 0): cos = 2/sqrt 5 (26.6 degrees, inside), factor 4/5; n.l = 2/sqrt 5.
    float inside = 0.8f, n_dot_l = 2.0f / std::sqrt(5.0f);
    LightingTerms t = model.evaluate({1, 0, 0}, {0, 0, 1}, m);
    expect_color(t.diffuse, inside * n_dot_l, inside * n_dot_l, inside * n_dot_l);
    expect_color(t.ambient, inside, inside, inside);  // the ambient part is scaled by the spot too
    // At (2, 0, 0): 45 degrees, outside the 30-degree cone: nothing at all, ambient included.
    t = model.evaluate({2, 0, 0}, {0, 0, 1}, m);
    expect_color(t.diffuse, 0, 0, 0);
    expect_color(t.ambient, 0, 0, 0);
    // cutoff 180 is not a spot: factor 1 in every direction.
    Light all_round = spot;
    all_round.cutoff_degrees = 180;
    EXPECT_EQ(spot_factor(all_round, std::cos(kPi), {0, 0, -1}), 1.0f);
}

TEST(Lighting, SpotPenumbraIsGltfSmoothCone) {
    // Outer cone 45 degrees, inner 30: full light inside 30, t^2 with t linear in the cosine between.
    Light spot;
    spot.type = LightType::Spot;
    spot.position = {0, 0, 1};
    spot.direction = {0, 0, -1};
    spot.cutoff_degrees = 45;
    spot.inner_cutoff_degrees = 30;
    Material m = black_material();
    m.diffuse = {1, 1, 1};
    LightingModel model({spot}, no_global_ambient(), test_camera());
    const float cos_outer = std::cos(kPi / 4), cos_inner = std::cos(kPi / 6);
    // Lit straight down at the points (tan a, 0, 0), a = 20, 37.5, 50 degrees; n = l so n.l = 1.
    auto diffuse_at = [&](float degrees) {
        const float a = degrees * kPi / 180;
        const Vec3 p{std::tan(a), 0, 0};
        return model.evaluate(p, normalize(spot.position - p), m).diffuse.x;
    };
    EXPECT_NEAR(diffuse_at(20), 1.0f, 1e-6f);  // inside the inner cone
    const float c = std::cos(37.5f * kPi / 180), t = (c - cos_outer) / (cos_inner - cos_outer);
    EXPECT_NEAR(diffuse_at(37.5f), t * t, 1e-6f);  // in the penumbra: about 0.27
    EXPECT_GT(t * t, 0.2f);
    EXPECT_LT(t * t, 0.35f);
    EXPECT_EQ(diffuse_at(50), 0.0f);  // outside the outer cone
    // The scalar entry point (the path tracer's) agrees, and the exponent multiplies in.
    spot.exponent = 3;
    const Vec3 l = normalize(Vec3{0, 0, 1} - Vec3{std::tan(37.5f * kPi / 180), 0, 0});
    EXPECT_NEAR(spot_factor(spot, cos_outer, l), t * t * c * c * c, 1e-6f);
    // Continuous at both edges: just inside the outer cone the factor is ~0, just inside the inner ~1.
    EXPECT_LT(diffuse_at(44.9f), 1e-4f);
    EXPECT_GT(diffuse_at(30.01f), 0.99f);
}

TEST(Lighting, LightsAddUp) {
    // Two identical lights give twice one light; there is no cap on the count.
    Light light = directional({0, 0, -1});
    Material m = black_material();
    m.diffuse = {0.1f, 0.1f, 0.1f};
    std::vector<Light> many(20, light);
    LightingModel one({light}, no_global_ambient(), test_camera());
    LightingModel twenty(many, no_global_ambient(), test_camera());
    LightingTerms a = one.evaluate({0, 0, 0}, {0, 0, 1}, m), b = twenty.evaluate({0, 0, 0}, {0, 0, 1}, m);
    EXPECT_NEAR(b.diffuse.x, 20 * a.diffuse.x, kEps);
}

TEST(Lighting, ClassicModeClampsTheSum) {
    Light light = directional({0, 0, -1});
    light.diffuse = {3, 3, 3};
    Material m = black_material();
    m.diffuse = {1, 0.2f, 0.1f};
    ShadingSettings s = no_global_ambient();
    LightingModel classic({light}, s, test_camera());
    expect_color(classic.shade({0, 0, 0}, {0, 0, 1}, m), 1.0f, 0.6f, 0.3f);
    s.clamp = false;
    LightingModel unclamped({light}, s, test_camera());
    expect_color(unclamped.shade({0, 0, 0}, {0, 0, 1}, m), 3.0f, 0.6f, 0.3f);
}

TEST(Lighting, ZeroNormalLightsOnlyAmbientAndEmission) {
    Light light = directional({0, 0, -1});
    ShadingSettings s;
    s.global_ambient = {1, 1, 1};
    Material m;
    m.specular = {1, 1, 1};
    m.shininess = 0;
    LightingModel model({light}, s, test_camera());
    LightingTerms t = model.evaluate({0, 0, 0}, {0, 0, 0}, m);
    expect_color(t.diffuse, 0, 0, 0);
    expect_color(t.specular, 0, 0, 0);
    expect_color(t.ambient, 0.2f, 0.2f, 0.2f);
}

TEST(Lighting, PowerMatchesStdPow) {
    // Whole exponents up to 128 by repeated squaring, within about e ulps of std::pow.
    for (float e : {0.0f, 1.0f, 2.0f, 7.0f, 10.0f, 40.0f, 128.0f, 1000.0f, 0.5f, 12.7f})
        for (float x : {0.0f, 0.1f, 0.5f, 0.9f, 0.999f, 1.0f}) {
            float expected = std::pow(x, e);
            EXPECT_NEAR(power(x, e), expected, 1e-7f + 1.2e-7f * std::max(1.0f, e) * expected) << x << "^" << e;
        }
    EXPECT_EQ(power(0.0f, 0.0f), 1.0f);
}

TEST(Lighting, LanesEqualTheScalarModelBitForBit) {
    // Eight points at once must give exactly what one point at a time gives (Gouraud lights
    // vertices in blocks, and the image must not depend on how they were grouped).
    std::vector<Light> lights(3);
    lights[0].type = LightType::Directional;
    lights[0].direction = normalize(Vec3{-1, -2, -0.5f});
    lights[1].type = LightType::Point;
    lights[1].position = {1, 2, 3};
    lights[1].linear_attenuation = 0.3f;
    lights[1].ambient = {0.1f, 0.2f, 0.3f};
    lights[2].type = LightType::Spot;
    lights[2].position = {0, 4, 0};
    lights[2].direction = {0, -1, 0};
    lights[2].cutoff_degrees = 40;
    lights[2].exponent = 7.5f;  // not whole: the pow path
    lights[2].inner_cutoff_degrees = 25;  // and a penumbra
    Material m;
    m.specular = {0.7f, 0.6f, 0.5f};
    m.shininess = 37;
    m.roughness = 0.4f;
    m.metallic = 0.3f;
    for (ScatteringModel model_kind : {ScatteringModel::Auto, ScatteringModel::Lambert, ScatteringModel::Phong,
                                       ScatteringModel::OrenNayar, ScatteringModel::Conductor, ScatteringModel::Plastic,
                                       ScatteringModel::MetallicRoughness})
    for (SpecularModel specular : {SpecularModel::Phong, SpecularModel::Blinn})
        for (bool local : {false, true}) {
            m.bsdf = model_kind;
            ShadingSettings s;
            s.specular = specular;
            s.local_viewer = local;
            LightingModel model(lights, s, test_camera());
            Vec3Of<FloatLanes> p, n;
            Vec3 ps[kLanes], ns[kLanes];
            for (int i = 0; i < kLanes; ++i) {
                ps[i] = {0.3f * i - 1, 0.1f * i, -0.2f * i};
                ns[i] = normalize(Vec3{std::sin(1.3f * i), std::cos(0.7f * i), 0.5f - 0.1f * i});
                if (i == 5) ns[i] = {0, 0, 0};
                p.x[i] = ps[i].x, p.y[i] = ps[i].y, p.z[i] = ps[i].z;
                n.x[i] = ns[i].x, n.y[i] = ns[i].y, n.z[i] = ns[i].z;
            }
            LightingTermsOf<FloatLanes> batch = LightingLanes::evaluate(model, p, n, m);
            for (int i = 0; i < kLanes; ++i) {
                LightingTerms one = model.evaluate(ps[i], ns[i], m), from_batch = lane(batch, i);
                EXPECT_EQ(one.ambient, from_batch.ambient) << i;
                EXPECT_EQ(one.diffuse, from_batch.diffuse) << i;
                EXPECT_EQ(one.specular, from_batch.specular) << i << " model " << int(model_kind);
                EXPECT_EQ(one.emission, from_batch.emission) << i;
            }
        }
}
