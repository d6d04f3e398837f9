// Textured material parameters: a scene file's texture nodes land in Material::textures and
// material_at evaluates them at a point, for both backends.
#include <gtest/gtest.h>

#include "core/error.h"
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

TEST(Surface, ThePathTracerDrawsTexturedAlbedo) {
    // A plane seen from above (orthographic) under a sun straight down, direct light only: a
    // Lambert surface's radiance is albedo / pi exactly (one delta light, no noise), so the four
    // quadrants of a 2x2 checker of albedos 0.8 and 0.2 read 0.8 / pi and 0.2 / pi, diagonally
    // alike.
    const std::string dir = test::scratch_dir();
    const std::string path = test::write_file(dir, "checker-plane.toml", R"([output]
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
