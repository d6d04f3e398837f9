// The public C++ API (include/senca/senca.h): the same image as the command, scenes built in
// code with the scene file's names, meshes from arrays, passes, compare, encoding, and errors
// with the command's messages.
#include "senca/senca.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "test_support.h"

#include <stb/stb_image.h>

namespace fs = std::filesystem;
namespace api = senca::api;
namespace test = senca::test;

namespace {

const std::string kSource = SENCA_SOURCE_DIR;

// A square of two triangles at z = 0 facing +z, lit head-on by a white directional light, with
// no ambient light and no specular: every pixel it covers is exactly its diffuse colour
// (Lambert: k_d I_d max(0, n.l), n.l = 1).
// The square's two triangles (and, given, its vertices' colours).
api::MeshData unit_square(std::vector<float> colors = {}) {
    api::MeshData square;
    square.positions = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    square.indices = {0, 1, 2, 0, 2, 3};
    square.colors = std::move(colors);
    return square;
}

api::Scene lit_square(const api::Table& material, std::vector<float> colors = {}) {
    api::Scene scene;
    scene.set("output", api::Table{{"width", 32}, {"height", 24}, {"background", {0, 0, 0}}});
    scene.set("camera", api::Table{{"position", {0, 0, 5}}, {"look_at", {0, 0, 0}}, {"fov_y", 30}});
    scene.set("shading.global_ambient", {0, 0, 0});
    scene.set("shadows.enabled", false);
    scene.add("light", api::Table{{"type", "directional"}, {"direction", {0, 0, -1}}, {"diffuse", {1, 1, 1}}, {"specular", {0, 0, 0}}});
    scene.add("material", material);
    scene.add_mesh("square", unit_square(std::move(colors)));
    scene.add("object", api::Table{{"mesh", "square"}, {"material", "paint"}});
    return scene;
}

const float* pixel(const api::Image& image, int x, int y) { return &image.pixels[3 * (size_t(y) * size_t(image.width) + size_t(x))]; }

}  // namespace

TEST(Library, VersionIsTheProjects) {
    EXPECT_STREQ(api::version(), SENCA_VERSION);
    EXPECT_EQ(std::string(SENCA_VERSION), std::to_string(SENCA_VERSION_MAJOR) + "." + std::to_string(SENCA_VERSION_MINOR) +
                                              "." + std::to_string(SENCA_VERSION_PATCH));
}

// The library and the command render the demo scene to the same 8-bit values, byte for byte.
TEST(Library, SameImageAsTheCommand) {
    const std::string dir = test::scratch_dir();
    const std::string scene_path = kSource + "/scenes/demo.toml";
    const std::string png = dir + "/command.png";
    const test::CommandResult command_run = test::run_senca("render '" + scene_path + "' --size 96x54 --quiet -o '" + png + "'");
    ASSERT_EQ(command_run.exit_code, 0) << command_run.output;
    int w = 0, h = 0, channels = 0;
    unsigned char* command = stbi_load(png.c_str(), &w, &h, &channels, 3);
    ASSERT_NE(command, nullptr);

    const api::Scene scene = api::Scene::load(scene_path);
    api::RenderSettings settings;
    settings.width = 96;
    settings.height = 54;
    const api::RenderResult result = api::render(scene, settings);
    ASSERT_EQ(result.color.width, 96);
    ASSERT_EQ(result.color.height, 54);
    const api::Image8 encoded = api::encode(result.color, api::output_encoding(scene));
    ASSERT_EQ(w, 96);
    ASSERT_EQ(h, 54);
    size_t differing = 0;
    for (size_t i = 0; i < encoded.pixels.size(); ++i) differing += encoded.pixels[i] != command[i];
    stbi_image_free(command);
    EXPECT_EQ(differing, 0u);

    // write_image with the scene's encoding writes that same file.
    api::write_image(dir + "/library.png", result.color, scene);
    unsigned char* written = stbi_load((dir + "/library.png").c_str(), &w, &h, &channels, 3);
    ASSERT_NE(written, nullptr);
    differing = 0;
    for (size_t i = 0; i < encoded.pixels.size(); ++i) differing += encoded.pixels[i] != written[i];
    stbi_image_free(written);
    EXPECT_EQ(differing, 0u);
}

// A scene built in code with a mesh from arrays: the covered pixels are exactly the diffuse
// colour, the others the background; the passes add up to the image.
TEST(Library, SceneBuiltInCodeIsLitByTheModel) {
    const api::Scene scene = lit_square(api::Table{{"name", "paint"}, {"ambient", {0, 0, 0}}, {"diffuse", {0.5, 0.25, 1.0}},
                                                   {"specular", {0, 0, 0}}});
    const api::Scene::Summary summary = scene.summary();
    EXPECT_EQ(summary.triangles, 2u);
    EXPECT_EQ(summary.vertices, 4u);
    EXPECT_EQ(summary.lights, 1u);
    for (const std::string backend : {"raster", "trace"}) {
        api::RenderSettings settings;
        settings.backend = backend;
        settings.spp = 4;
        settings.max_depth = 0;  // direct light only: the same Lambert term
        const api::Image image = api::render(scene, settings).color;
        ASSERT_EQ(image.width, 32);
        // The rasterizer's Lambert term is k_d I_d n.l; the path tracer's Lambertian BRDF is
        // k_d / pi, under a directional light of irradiance 1.
        const float scale = backend == "raster" ? 1.0f : float(1 / M_PI);
        const float* centre = pixel(image, 16, 12);
        EXPECT_NEAR(centre[0], 0.5f * scale, 1e-5f) << backend;
        EXPECT_NEAR(centre[1], 0.25f * scale, 1e-5f) << backend;
        EXPECT_NEAR(centre[2], 1.0f * scale, 1e-5f) << backend;
        for (int c = 0; c < 3; ++c) EXPECT_EQ(pixel(image, 0, 0)[c], 0.0f) << backend;
    }
    api::RenderSettings with_passes;
    with_passes.passes = true;
    const api::RenderResult result = api::render(scene, with_passes);
    ASSERT_EQ(result.passes.size(), 6u);
    for (size_t i = 0; i < result.color.pixels.size(); ++i) {
        float sum = 0;
        for (const auto& [name, pass] : result.passes) sum += pass.pixels[i];
        EXPECT_NEAR(sum, result.color.pixels[i], 1e-5f) << i;
    }
    EXPECT_NEAR(pixel(result.passes.at("diffuse"), 16, 12)[0], 0.5f, 1e-5f);
    EXPECT_EQ(pixel(result.passes.at("ambient"), 16, 12)[0], 0.0f);
}

// A mesh's colours multiply the object's diffuse colour (k_d c I n.l; k_d c / pi in the path
// tracer); vertex_colors = false ignores them; a count that does not match is refused.
TEST(Library, MeshColoursMultiplyTheDiffuse) {
    std::vector<float> colors;
    for (int v = 0; v < 4; ++v) colors.insert(colors.end(), {0.5f, 1.0f, 0.25f});
    api::Scene scene = lit_square(
        api::Table{{"name", "paint"}, {"ambient", {0, 0, 0}}, {"diffuse", {0.5, 0.25, 1.0}}, {"specular", {0, 0, 0}}}, colors);
    const size_t object = 0;  // lit_square's one object
    for (const std::string backend : {"raster", "trace"}) {
        api::RenderSettings settings;
        settings.backend = backend;
        settings.spp = 4;
        settings.max_depth = 0;
        const api::Image image = api::render(scene, settings).color;
        const float scale = backend == "raster" ? 1.0f : float(1 / M_PI);
        const float* centre = pixel(image, 16, 12);
        EXPECT_NEAR(centre[0], 0.25f * scale, 1e-5f) << backend;
        EXPECT_NEAR(centre[1], 0.25f * scale, 1e-5f) << backend;
        EXPECT_NEAR(centre[2], 0.25f * scale, 1e-5f) << backend;
    }
    scene.set("object[" + std::to_string(object) + "].vertex_colors", false);
    const api::Image without = api::render(scene).color;
    const float* plain = pixel(without, 16, 12);
    EXPECT_NEAR(plain[0], 0.5f, 1e-5f);
    EXPECT_NEAR(plain[1], 0.25f, 1e-5f);
    EXPECT_NEAR(plain[2], 1.0f, 1e-5f);
    api::MeshData square = unit_square(colors);
    square.colors.resize(9);
    try {
        scene.add_mesh("short", square);
        FAIL() << "not refused";
    } catch (const senca::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("3 colours for 4 vertices"), std::string::npos) << e.what();
    }
    square.colors.assign(12, 0.5f);
    square.colors[4] = -1;
    EXPECT_THROW(scene.add_mesh("negative", square), senca::InputError);
}

// set() by the scene file's names edits the document; the render sees the edit.
TEST(Library, SetEditsByKeyPath) {
    api::Scene scene = lit_square(api::Table{{"name", "paint"}, {"ambient", {0, 0, 0}}, {"diffuse", {0.5, 0.5, 0.5}}, {"specular", {0, 0, 0}}});
    scene.set("material[\"paint\"].diffuse", {0.2, 0.4, 0.6});
    scene.set("light[0].diffuse", {0.5, 0.5, 0.5});
    const api::Image image = api::render(scene).color;
    EXPECT_NEAR(pixel(image, 16, 12)[0], 0.1f, 1e-5f);
    EXPECT_NEAR(pixel(image, 16, 12)[2], 0.3f, 1e-5f);
    // A texture node as data: a checker of two colours covers the square with both.
    scene.set("material[0].diffuse", api::Table{{"texture", "checker"}, {"a", {1, 0, 0}}, {"b", {0, 0, 1}}, {"scale", 4.0}});
    scene.set("object[0].texcoords", "planar");
    scene.set("object[0].uv_axis", "z");
    const api::Image checker = api::render(scene).color;
    int red = 0, blue = 0;
    for (int y = 6; y < 18; ++y)
        for (int x = 10; x < 22; ++x) {
            const float* p = pixel(checker, x, y);
            red += p[0] > 0.4f && p[2] < 0.01f;
            blue += p[2] > 0.4f && p[0] < 0.01f;
        }
    EXPECT_GT(red, 20);
    EXPECT_GT(blue, 20);
    // The document's text: the node as an inline table, the mesh given in memory by its name.
    const std::string text = scene.toml();
    EXPECT_NE(text.find("texture = 'checker'"), std::string::npos) << text;
    EXPECT_NE(text.find("mesh = 'square'"), std::string::npos) << text;
}

// A scene built in code and the scene file of its text render the same image.
TEST(Library, DocumentTextLoadsBackToTheSameScene) {
    api::Scene scene;
    scene.set("output", api::Table{{"width", 40}, {"height", 30}});
    scene.add("light", api::Table{{"type", "point"}, {"position", {2, 3, 4}}});
    scene.add("material", api::Table{{"name", "gold"}, {"diffuse", {0.8, 0.6, 0.2}}, {"shininess", 40}});
    scene.add("object", api::Table{{"mesh", "teapot"}, {"material", "gold"}, {"rotate", {0, 30, 0}}});
    const api::Scene again = api::Scene::parse(scene.toml());
    EXPECT_EQ(api::render(scene).color.pixels, api::render(again).color.pixels);
    EXPECT_GT(again.summary().triangles, 1000u);
}

TEST(Library, ErrorsCarryTheCommandsMessages) {
    try {
        api::Scene::load("no/such/scene.toml");
        ADD_FAILURE() << "no error";
    } catch (const senca::InputError& e) {
        EXPECT_EQ(e.file(), "no/such/scene.toml");
        EXPECT_NE(std::string(e.what()).find("no/such/scene.toml"), std::string::npos) << e.what();
    }
    // A bad value is the loader's message, at render time as at load time.
    api::Scene scene = lit_square(api::Table{{"name", "paint"}});
    scene.set("light[0].cutoff", 20);
    try {
        scene.summary();
        ADD_FAILURE() << "no error";
    } catch (const senca::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cutoff"), std::string::npos) << e.what();
    }
    api::Scene good = lit_square(api::Table{{"name", "paint"}});
    EXPECT_THROW(good.set("light[3].diffuse", {1, 1, 1}), senca::InputError);
    try {
        good.set("light[3].diffuse", {1, 1, 1});
    } catch (const senca::InputError& e) {
        EXPECT_EQ(std::string(e.what()), "set: 'light[3].diffuse': the scene has 1 [[light]] entry (a key path such as "
                                         "camera.fov_y, light[0].diffuse or material[\"red\"].shininess)");
    }
    api::RenderSettings settings;
    settings.backend = "opengl";
    EXPECT_THROW(api::render(good, settings), senca::InputError);
    settings.backend = "trace";
    settings.passes = true;
    try {
        api::render(good, settings);
        ADD_FAILURE() << "no error";
    } catch (const senca::InputError& e) {
        EXPECT_EQ(std::string(e.what()), "--passes: the lighting-term images come from --backend raster or gl");
    }
    api::MeshData broken;
    broken.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    broken.indices = {0, 1, 3};
    try {
        good.add_mesh("broken", broken);
        ADD_FAILURE() << "no error";
    } catch (const senca::InputError& e) {
        EXPECT_EQ(std::string(e.what()), "add_mesh \"broken\": index 2 is 3, past its 3 vertices");
    }
    try {
        api::Scene::parse("[camera\nfov_y = 3", ".", "typed.toml");
        ADD_FAILURE() << "no error";
    } catch (const senca::InputError& e) {
        EXPECT_EQ(e.line(), 1);
        EXPECT_NE(std::string(e.what()).find("typed.toml:1: TOML syntax error"), std::string::npos) << e.what();
    }
    // add() appends to a list of tables, never over a value of that name.
    api::Scene valued;
    valued.set("light", api::Table{{"type", "point"}});
    try {
        valued.add("light", api::Table{{"type", "point"}});
        ADD_FAILURE() << "no error";
    } catch (const senca::InputError& e) {
        EXPECT_EQ(std::string(e.what()), "add: 'light' is set to a value in this scene, not a list of [[light]] tables");
    }
    // Both kinds are senca::Error.
    EXPECT_THROW(api::encode(api::Image{2, 2, {0, 0, 0}}), senca::Error);
}

// A mesh file loaded as a model takes edits of its sections, as the viewer's panels make them.
TEST(Library, ModelSceneTakesEdits) {
    const std::string bunny = std::string(SENCA_BINARY_DIR) + "/assets/bunny.obj";
    api::Scene scene = api::Scene::load(bunny);
    EXPECT_EQ(scene.summary().lights, 3u);  // the key, fill and back lights of a bare mesh
    api::RenderSettings small;
    small.width = 40;
    small.height = 30;
    const api::Image lit = api::render(scene, small).color;
    for (int i = 0; i < 3; ++i) scene.set("light[" + std::to_string(i) + "].diffuse", {0, 0, 0});
    for (int i = 0; i < 3; ++i) scene.set("light[" + std::to_string(i) + "].specular", {0, 0, 0});
    const api::Image dark = api::render(scene, small).color;
    double lit_sum = 0, dark_sum = 0;
    for (size_t i = 0; i < lit.pixels.size(); ++i) {
        lit_sum += lit.pixels[i];
        dark_sum += dark.pixels[i];
    }
    EXPECT_GT(lit_sum, 2 * dark_sum);
    EXPECT_THROW(scene.add("light", api::Table{{"type", "point"}}), senca::InputError);
}

// compare: three labelled panels of the methods, tone mapped; the same from the command.
TEST(Library, CompareGivesThePanelsSideBySide) {
    const api::Scene scene = api::Scene::load(kSource + "/scenes/demo.toml");
    api::RenderSettings settings;
    settings.width = 60;
    settings.height = 40;
    const api::Image sheet = api::compare(scene, {}, settings);
    EXPECT_EQ(sheet.width, 180);
    EXPECT_EQ(sheet.height, 40);
    const api::Image two = api::compare(scene, {"raster", "trace"}, [] {
        api::RenderSettings s;
        s.width = 30;
        s.height = 20;
        s.spp = 2;
        return s;
    }());
    EXPECT_EQ(two.width, 60);
    EXPECT_THROW(api::compare(scene, {"raster", "raster"}, settings), senca::InputError);
}

TEST(Library, EncodeAndImageFiles) {
    const api::Image image{2, 1, {0.0f, 0.5f, 1.0f, 2.0f, 0.2140f, 0.0f}};
    const api::Image8 srgb = api::encode(image);
    EXPECT_EQ(srgb.pixels[0], 0);
    EXPECT_EQ(srgb.pixels[1], 188);  // sRGB of 0.5: 0.7354 * 255 = 187.5
    EXPECT_EQ(srgb.pixels[2], 255);
    EXPECT_EQ(srgb.pixels[3], 255);  // clamped
    const api::Image8 linear = api::encode(image, {"linear", 0, "clamp"});
    EXPECT_EQ(linear.pixels[1], 128);
    const api::Image8 darker = api::encode(image, {"linear", -1, "clamp"});
    EXPECT_EQ(darker.pixels[2], 128);  // 1 x 2^-1
    const std::string dir = test::scratch_dir();
    api::write_image(dir + "/pixels.exr", image);
    const api::Image back = api::read_image(dir + "/pixels.exr");
    EXPECT_EQ(back.pixels, image.pixels);  // EXR keeps the floats
    EXPECT_THROW(api::write_image(dir + "/pixels.gif", image), senca::InputError);
    EXPECT_THROW(api::encode(image, {"gamma", 0, "clamp"}), senca::InputError);
}
