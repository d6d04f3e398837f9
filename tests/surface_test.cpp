// Textured material parameters: a scene file's texture nodes land in Material::textures and
// material_at evaluates them at a point, for both backends.
#include <gtest/gtest.h>

#include "core/error.h"
#include "raster/rasterizer.h"
#include "scene/scene_loader.h"
#include "shading/surface.h"
#include "test_support.h"
#include "texture/node.h"
#include "trace/path_tracer.h"

namespace senca {
namespace {

ShadingPoint at_uv(float u, float v) {
    ShadingPoint p;
    p.lookup.uv = {u, v};
    p.object_position = {u, v, 0};
    return p;
}

TEST(Surface, SceneFileNodesGiveTheParametersAtEachPoint) {
    const std::string dir = test::scratch_dir();
    const std::string path = test::write_file(dir, "textured.toml", R"([[material]]
name = "board"
diffuse = { texture = "checker", scale = 2, a = [1, 0, 0], b = [0, 0, 1] }
roughness = { texture = "checker", scale = 2, a = 0.2, b = 0.8 }
bsdf = "plastic"
specular = [0.04, 0.04, 0.04]
)");
    Scene scene = load_scene(path);
    const Material& m = scene.materials.at(0);
    ASSERT_TRUE(m.textures.diffuse);
    ASSERT_TRUE(m.textures.roughness);
    EXPECT_FALSE(m.textures.specular);
    // A 2x2 checker over [0, 1]^2: the cell at (0.25, 0.25) is input a, (0.75, 0.25) is b
    // (point samples: zero footprint, away from the edges).
    const Material at_a = material_at(m, at_uv(0.25f, 0.25f)), at_b = material_at(m, at_uv(0.75f, 0.25f));
    EXPECT_NEAR(at_a.diffuse.x, 1.0f, 1e-6f);
    EXPECT_NEAR(at_a.diffuse.z, 0.0f, 1e-6f);
    EXPECT_NEAR(at_b.diffuse.z, 1.0f, 1e-6f);
    EXPECT_NEAR(at_a.roughness, 0.2f, 1e-6f);
    EXPECT_NEAR(at_b.roughness, 0.8f, 1e-6f);
    // Untextured parameters keep their constants.
    EXPECT_FLOAT_EQ(at_a.specular.x, 0.04f);
    EXPECT_EQ(at_a.bsdf, ScatteringModel::Plastic);
}

// A plane seen from above (orthographic, 32x32 pixels over its 2x2 units) under a sun straight
// down, a Lambert material whose albedo is a 2x2 checker of 0.8 and 0.2.
std::string checker_plane_scene() {
    return test::write_file(test::scratch_dir(), "checker-plane.toml", R"([output]
width = 32
height = 32
[camera]
projection = "orthographic"
position = [0, 5, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
height = 2
[[light]]
type = "directional"
direction = [0, -1, 0]
[[material]]
name = "board"
bsdf = "lambert"
diffuse = { texture = "checker", scale = 2, a = [0.8, 0.8, 0.8], b = [0.2, 0.2, 0.2] }
[[object]]
mesh = "plane"
)");
}

TEST(Surface, ThePathTracerDrawsTexturedAlbedo) {
    // A plane seen from above (orthographic) under a sun straight down, direct light only: a
    // Lambert surface's radiance is albedo / pi exactly (one delta light, no noise), so the four
    // quadrants of a 2x2 checker of albedos 0.8 and 0.2 read 0.8 / pi and 0.2 / pi, diagonally
    // alike.
    const std::string path = checker_plane_scene();
    Scene scene = load_scene(path);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 4;
    settings.max_depth = 0;
    trace::PathTracer tracer(scene, settings);
    const float pi = 3.14159265f;
    const float q00 = tracer.render_pixel(8, 8).x, q10 = tracer.render_pixel(24, 8).x;
    const float q01 = tracer.render_pixel(8, 24).x, q11 = tracer.render_pixel(24, 24).x;
    EXPECT_NEAR(q00, q11, 1e-6f);
    EXPECT_NEAR(q10, q01, 1e-6f);
    EXPECT_NEAR(std::max(q00, q10), 0.8f / pi, 1e-5f);
    EXPECT_NEAR(std::min(q00, q10), 0.2f / pi, 1e-5f);
}

// A flat frame: normal +z, tangent +x, dP/du = +x, dP/dv = +y (w = +1: bitangent +y).
SurfaceFrame flat_frame() {
    SurfaceFrame f;
    f.normal = {0, 0, 1};
    f.tangent = {1, 0, 0};
    f.dp_du = {1, 0, 0};
    f.dp_dv = {0, 1, 0};
    return f;
}

TEST(Surface, BothBackendsReadTheSameTexture) {
    // The checker plane of ThePathTracerDrawsTexturedAlbedo: the rasterizer's diffuse term is
    // pi f I cos(theta) = the albedo (README, "Reflectance models"), the path tracer's radiance
    // albedo / pi, so pixel by pixel raster = pi x trace; the same quadrants hold the same
    // cells (one orientation of uv in both). Tolerance 1e-5: float pi and the tracer's own sums.
    const std::string path = checker_plane_scene();
    const Scene scene = load_scene(path);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 4;
    settings.max_depth = 0;
    trace::PathTracer tracer(scene, settings);
    Rasterizer rasterizer(scene);
    RenderOptions options;
    options.passes = true;
    const Image diffuse = rasterizer.render(options).diffuse;
    const float pi = 3.14159265f;
    for (int y : {8, 24})
        for (int x : {8, 24}) {
            const float traced = tracer.render_pixel(x, y).x;
            EXPECT_NEAR(diffuse.at(x, y).x, pi * traced, 1e-5f) << x << ", " << y;
        }
    EXPECT_NEAR(diffuse.at(8, 8).x, 0.2f, 1e-6f);  // top-left: uv (1/4, 3/4), cell (0, 1), b
    EXPECT_NEAR(diffuse.at(24, 8).x, 0.8f, 1e-6f);
}

TEST(Surface, NeutralNormalAndBumpMapsChangeNothing) {
    Material m;
    m.textures.normal = std::make_shared<ConstantNode>(Color(0.5f, 0.5f, 1.0f));  // t = (0, 0, 1)
    m.textures.bump = std::make_shared<ConstantNode>(Color(0.7f));                // a constant height
    SurfaceFrame f = flat_frame();
    f.normal = normalize(Vec3{0.2f, -0.1f, 1});  // a tilted shading normal stays as it is
    f.tangent = normalize(Vec3{1, 0, -0.2f});
    const Vec3 n = perturbed_normal(m, at_uv(0.3f, 0.6f), f);
    EXPECT_NEAR(n.x, f.normal.x, 1e-6f);
    EXPECT_NEAR(n.y, f.normal.y, 1e-6f);
    EXPECT_NEAR(n.z, f.normal.z, 1e-6f);
}

TEST(Surface, NormalMapUsesTheTangentFrame) {
    Material m;
    // c = (1, 0.5, 0.5): t = (1, 0, 0), the normal turns to the tangent.
    m.textures.normal = std::make_shared<ConstantNode>(Color(1.0f, 0.5f, 0.5f));
    Vec3 n = perturbed_normal(m, at_uv(0, 0), flat_frame());
    EXPECT_NEAR(n.x, 1, 1e-6f);
    EXPECT_NEAR(n.z, 0, 1e-6f);
    // c = (0.5, 1, 0.5): the bitangent w cross(n, t), +y for w = +1 and -y for w = -1.
    m.textures.normal = std::make_shared<ConstantNode>(Color(0.5f, 1.0f, 0.5f));
    SurfaceFrame f = flat_frame();
    EXPECT_NEAR(perturbed_normal(m, at_uv(0, 0), f).y, 1, 1e-6f);
    f.handedness = -1;
    EXPECT_NEAR(perturbed_normal(m, at_uv(0, 0), f).y, -1, 1e-6f);
    // normal_scale scales x and y: c = (0.75, 0.5, 1) is t = (0.5, 0, 1); scale 2 gives (1, 0, 1).
    m.textures.normal = std::make_shared<ConstantNode>(Color(0.75f, 0.5f, 1.0f));
    m.textures.normal_scale = 2;
    n = perturbed_normal(m, at_uv(0, 0), flat_frame());
    EXPECT_NEAR(n.x, std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(n.z, std::sqrt(0.5f), 1e-6f);
}

// A height that rises along u with slope 0.25 per unit (a ramp node over u is not at hand:
// a node whose value is 0.25 u).
class RampInU final : public TextureNode {
public:
    Color evaluate(const ShadingPoint& p) const override { return Color(0.25f * p.lookup.uv.x); }
};

TEST(Surface, BumpMapTiltsTheNormalAsTheHeightFieldWould) {
    // Height z = s h(u) = 2 * 0.25 u over a flat plane: the surface z = 0.5 x has the normal
    // (-0.5, 0, 1) / |.|, which Blinn's formula gives (central differences of a linear function
    // are exact but for float cancellation: heights near 0.2 differing by 1e-4 over the minimum
    // step lose about 3 decimal digits, so the bounds are 1e-3 relative).
    Material m;
    m.textures.bump = std::make_shared<RampInU>();
    m.textures.bump_scale = 2;
    Vec3 n = perturbed_normal(m, at_uv(0.4f, 0.5f), flat_frame());
    const float len = std::sqrt(1.25f);
    EXPECT_NEAR(n.x, -0.5f / len, 1e-3f);
    EXPECT_NEAR(n.y, 0, 1e-6f);
    EXPECT_NEAR(n.z, 1 / len, 1e-3f);
    // Mirrored texture coordinates (dP/du = -x): the surface z = 0.5 u = -0.5 x tilts the other way.
    SurfaceFrame mirrored = flat_frame();
    mirrored.dp_du = {-1, 0, 0};
    n = perturbed_normal(m, at_uv(0.4f, 0.5f), mirrored);
    EXPECT_NEAR(n.x, 0.5f / len, 1e-3f);
    // Twice as many texture units per world unit (dP/du = x / 2): twice the slope in space.
    SurfaceFrame dense = flat_frame();
    dense.dp_du = {0.5f, 0, 0};
    n = perturbed_normal(m, at_uv(0.4f, 0.5f), dense);
    EXPECT_NEAR(n.x / n.z, -1.0f, 1e-3f);
}

TEST(Surface, PositionDerivativesOfATriangle) {
    // Positions (0,0,0), (2,0,0), (0,3,0) with uv (0,0), (1,0), (0,1): dP/du = (2,0,0), dP/dv = (0,3,0).
    Vec3 du, dv;
    position_derivatives({0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0}, {1, 0}, {0, 1}, du, dv);
    EXPECT_NEAR(du.x, 2, 1e-6f);
    EXPECT_NEAR(du.y, 0, 1e-6f);
    EXPECT_NEAR(dv.y, 3, 1e-6f);
    EXPECT_NEAR(dv.x, 0, 1e-6f);
    // Degenerate texture coordinates give zero vectors.
    position_derivatives({0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0}, {0, 0}, {0, 0}, du, dv);
    EXPECT_EQ(length(du), 0.0f);
}

TEST(Surface, ThePathTracerDrawsTexturedEmission) {
    // An emissive plane (no reflection) whose emission is a 2x2 checker of 2 and 0.5, seen from
    // above: camera rays see the texture's value.
    const std::string dir = test::scratch_dir();
    const std::string path = test::write_file(dir, "glow.toml", R"([output]
width = 32
height = 32
[camera]
projection = "orthographic"
position = [0, 5, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
height = 2
[[material]]
name = "glow"
bsdf = "lambert"
diffuse = [0, 0, 0]
emission = { texture = "checker", scale = 2, a = [2, 2, 2], b = [0.5, 0.5, 0.5] }
[[object]]
mesh = "plane"
material = "glow"
)");
    Scene scene = load_scene(path);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 4;
    settings.max_depth = 0;
    trace::PathTracer tracer(scene, settings);
    const float q00 = tracer.render_pixel(8, 8).x, q10 = tracer.render_pixel(24, 8).x;
    EXPECT_NEAR(std::max(q00, q10), 2.0f, 1e-5f);
    EXPECT_NEAR(std::min(q00, q10), 0.5f, 1e-5f);
    EXPECT_NEAR(tracer.render_pixel(24, 24).x, q00, 1e-5f);

    // Lit by it: a white Lambert floor under the checkered emitter (facing down, 1 above). At
    // the centre the four cells subtend equal cosine-weighted solid angles, so the irradiance
    // equals that of a uniform emitter of the mean, 1.25. Direct light only (light samples and
    // BSDF samples by MIS), 2048 samples: the two estimates agree within 3 % (measured over six
    // seeds: textured 0.684 to 0.695, uniform 0.692 to 0.695).
    auto lit_floor = [&](const std::string& emission) {
        const std::string text = R"([output]
width = 9
height = 9
[camera]
projection = "orthographic"
position = [0, 0.5, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
height = 0.2
near = 0.1
[[material]]
name = "floor"
bsdf = "lambert"
diffuse = [1, 1, 1]
[[material]]
name = "glow"
bsdf = "lambert"
diffuse = [0, 0, 0]
emission = )" + emission + R"(
[[object]]
mesh = "plane"
material = "floor"
scale = 4
[[object]]
mesh = "plane"
material = "glow"
rotate = [180, 0, 0]
translate = [0, 1, 0]
)";
        Scene lit = load_scene(test::write_file(dir, "lit.toml", text));
        trace::TraceSettings direct;
        direct.samples_per_pixel = 2048;
        direct.max_depth = 0;
        return trace::PathTracer(lit, direct).render_pixel(4, 4).x;
    };
    const float textured = lit_floor("{ texture = \"checker\", scale = 2, a = [2, 2, 2], b = [0.5, 0.5, 0.5] }");
    const float uniform = lit_floor("[1.25, 1.25, 1.25]");
    EXPECT_GT(uniform, 0.1f);
    EXPECT_NEAR(textured, uniform, 0.03f * uniform);
}

TEST(Surface, NumbersAreClampedToTheirRanges) {
    Material m;
    m.textures.roughness = std::make_shared<ConstantNode>(Color(1.7f));
    m.textures.metallic = std::make_shared<ConstantNode>(Color(-0.5f));
    m.textures.shininess = std::make_shared<ConstantNode>(Color(-3.0f));
    const Material at = material_at(m, at_uv(0, 0));
    EXPECT_FLOAT_EQ(at.roughness, 1.0f);
    EXPECT_FLOAT_EQ(at.metallic, 0.0f);
    EXPECT_FLOAT_EQ(at.shininess, 0.0f);
}

TEST(Surface, BadNodesFailAtTheirLine) {
    const std::string dir = test::scratch_dir();
    const std::string path = test::write_file(dir, "bad.toml", "[[material]]\nname = \"m\"\n\ndiffuse = { texture = \"chequer\" }\n");
    try {
        load_scene(path);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 4);
        EXPECT_NE(e.message().find("checker"), std::string::npos) << e.message();  // the suggestion
    }
}

}  // namespace
}  // namespace senca
