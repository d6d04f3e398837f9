// The scene's editable fields (scene/scene_fields.h) and the scene written back as TOML
// (scene/scene_writer.h): every scene of scenes/ saved and loaded again renders the same image,
// edits survive the trip, and bad values are refused with the loader's words.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "raster/rasterizer.h"
#include "scene/scene_fields.h"
#include "scene/scene_loader.h"
#include "scene/scene_writer.h"
#include "test_support.h"

namespace senca {
namespace {

namespace fs = std::filesystem;

Image small_render(const Scene& scene) {
    Rasterizer rasterizer(scene);
    return rasterizer.render(RenderOptions{}).color;
}

LoadOptions small() {
    LoadOptions o;
    o.width = 64;
    o.height = 48;
    return o;
}

// The largest difference of two images, in linear units.
float max_difference(const Image& a, const Image& b) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    float d = 0;
    for (size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i)
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs((&a.pixels[i].x)[c] - (&b.pixels[i].x)[c]));
    return d;
}

// Saved in another folder (its relative file names rewritten for it), each loads and draws what
// the original draws. (Saved next to the original, the names stay as they are: the text is
// checked, never written into scenes/, which other tests read meanwhile.)
TEST(SceneWriter, EveryProjectSceneRoundTrips) {
    const std::string elsewhere = test::scratch_dir();
    int scenes = 0;
    for (const auto& entry : fs::directory_iterator(test::source_dir() + "/scenes")) {
        if (entry.path().extension() != ".toml") continue;
        SCOPED_TRACE(entry.path().string());
        const Scene original = load_scene(entry.path().string(), small());
        const Image expected = small_render(original);
        const std::string saved = elsewhere + "/" + entry.path().stem().string() + ".toml";
        const SceneText text = write_scene_file(original, saved);
        Scene again;
        try {
            again = load_scene(saved, small());
        } catch (const InputError& e) {
            FAIL() << e.what() << "\n" << text.toml;
        }
        EXPECT_EQ(again.lights.size(), original.lights.size());
        EXPECT_EQ(again.materials.size(), original.materials.size());
        EXPECT_EQ(again.mesh.triangle_count(), original.mesh.triangle_count());
        // The same floats everywhere but a light's direction, normalised once more on load
        // (at most an ulp of each component), which moves no pixel by more than 1e-5.
        EXPECT_LE(max_difference(small_render(again), expected), 1e-5f) << text.toml;
        ++scenes;
    }
    EXPECT_GE(scenes, 20);
    // Next to the original, a relative name is written as the file wrote it.
    const Scene gallery = load_scene(test::source_dir() + "/scenes/gallery.toml", small());
    const std::string same_folder = scene_toml(gallery, test::source_dir() + "/scenes/gallery-saved.toml").toml;
    EXPECT_NE(same_folder.find("image = \"assets/sky.hdr\""), std::string::npos) << same_folder;
    EXPECT_NE(same_folder.find("file = \"../docs/images/demo.png\""), std::string::npos) << same_folder;
    const std::string moved = test::read_bytes(elsewhere + "/gallery.toml");
    EXPECT_EQ(moved.find("\"assets/sky.hdr\""), std::string::npos) << moved;
}

TEST(SceneWriter, EditsAreWrittenAndRenderAsEdited) {
    Scene scene = load_scene(test::source_dir() + "/scenes/demo.toml", small());
    set_scene_value(scene, "light[0].cutoff", "12");
    set_scene_value(scene, "material[\"red plastic\"].shininess", "5");
    set_scene_value(scene, "shading.method", "\"gouraud\"");
    set_scene_value(scene, "fog.density", "0.1");
    set_scene_value(scene, "camera.fov_y", "30");
    const std::string saved = test::scratch_dir() + "/edited.toml";
    const SceneText text = write_scene_file(scene, saved);
    EXPECT_NE(text.toml.find("cutoff = 12\n"), std::string::npos);
    EXPECT_NE(text.toml.find("shininess = 5\n"), std::string::npos);
    EXPECT_NE(text.toml.find("method = \"gouraud\"\n"), std::string::npos);
    EXPECT_TRUE(text.unwritten_materials.empty());
    const Scene again = load_scene(saved, small());
    EXPECT_EQ(again.lights[0].cutoff_degrees, 12.0f);
    EXPECT_EQ(again.materials[0].shininess, 5.0f);
    EXPECT_EQ(again.shading.method, ShadingMethod::Gouraud);
    EXPECT_EQ(again.fog.density, 0.1f);
    EXPECT_EQ(again.camera.fov_y_degrees, 30.0f);
    EXPECT_LE(max_difference(small_render(again), small_render(scene)), 1e-5f);
}

// A texture-node material keeps its node (written from the file), its constants from the Scene.
TEST(SceneWriter, TextureNodesAndObjectsComeFromTheFile) {
    const std::string path = test::source_dir() + "/scenes/textures.toml";
    const Scene scene = load_scene(path, small());
    const SceneText text = scene_toml(scene, test::source_dir() + "/scenes/x.toml");
    EXPECT_NE(text.toml.find("texture = \""), std::string::npos) << text.toml;
    EXPECT_NE(text.toml.find("[[object]]"), std::string::npos);
}

// A mesh input becomes one object naming the mesh; its file's materials are not written.
TEST(SceneWriter, MeshInputBecomesAnObject) {
    Scene scene = load_scene(test::bunny_obj(), small());
    const std::string saved = test::scratch_dir() + "/bunny-scene.toml";
    const SceneText text = write_scene_file(scene, saved);
    EXPECT_NE(text.toml.find("mesh = \""), std::string::npos);
    EXPECT_EQ(text.unwritten_materials.size(), scene.materials.size());
    const Scene again = load_scene(saved, small());
    EXPECT_EQ(again.mesh.triangle_count(), scene.mesh.triangle_count());
    EXPECT_LE(max_difference(small_render(again), small_render(scene)), 2e-3f);
}

TEST(SceneWriter, RefusesAnotherExtensionAndWritesNothing) {
    const Scene scene = load_scene(test::source_dir() + "/scenes/demo.toml", small());
    const std::string dir = test::scratch_dir();
    EXPECT_THROW(write_scene_file(scene, dir + "/scene.png"), InputError);
    EXPECT_TRUE(test::files_in(dir).empty());
}

TEST(SceneFields, SetChecksRangesKindsAndNames) {
    Scene scene = load_scene(test::source_dir() + "/scenes/demo.toml", small());
    auto error_of = [&](const std::string& path, const std::string& value) -> std::string {
        try {
            set_scene_value(scene, path, value);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_EQ(error_of("light[0].cutoff", "200"), "'cutoff' in [[light]] 0 must be in [0, 90] (got 200)");
    EXPECT_EQ(error_of("light[7].cutoff", "20"), "'light[7].cutoff': there are 3 lights (indices from 0)");
    EXPECT_EQ(error_of("light[1].cutoff", "20"), "'cutoff' does not apply to [[light]] 1 as it is");
    EXPECT_EQ(error_of("light[0].cutof", "20"), "unknown key 'cutof' in [[light]] 0; did you mean 'cutoff'?");
    EXPECT_EQ(error_of("shading.method", "\"phnog\""),
              "'method' in [shading] must be \"flat\", \"gouraud\" or \"phong\" (got \"phnog\"); did you mean \"phong\"?");
    EXPECT_EQ(error_of("output.samples", "3"), "'samples' in [output] must be 1, 4 or 16 (got 3)");
    EXPECT_EQ(error_of("material[\"chalk\"].shininess", "3"), "'material[\"chalk\"].shininess': no material is named 'chalk'");
    EXPECT_EQ(error_of("shadng.method", "\"flat\""), "'shadng.method': unknown section 'shadng'; did you mean 'shading'?");
    EXPECT_EQ(error_of("light[2].direction", "[0, 0, 0]"),
              "[[light]] 2: 'direction' must not be the zero vector");
    EXPECT_EQ(error_of("camera.near", "100"), "'far' in [camera] must be greater than 'near'");
    EXPECT_EQ(error_of("light[0].diffuse", "[1, 2]"), "'diffuse' in [[light]] 0 must be an array of 3 numbers");
    // Refused edits leave the scene as it was; good ones take.
    EXPECT_EQ(scene.lights[0].cutoff_degrees, 28.0f);
    EXPECT_EQ(scene.camera.near, 0.1f);
    EXPECT_EQ(error_of("light[2].direction", "[0, -2, 0]"), "");
    EXPECT_EQ(scene.lights[2].direction.y, -1.0f);  // normalised, as the loader does
    EXPECT_EQ(error_of("material[2].diffuse", "[0.5, 0.25, 1]"), "");
    EXPECT_EQ(scene.materials[2].diffuse.y, 0.25f);
    // A light that becomes a spot gets a cone in range.
    EXPECT_EQ(error_of("light[1].type", "\"spot\""), "");
    EXPECT_EQ(scene.lights[1].cutoff_degrees, 30.0f);
}

TEST(SceneFields, ShortestNumbersRoundTrip) {
    for (float v : {0.1f, 1.0f / 3.0f, 30.0f, 1e-7f, -2.5e9f, 0.55f}) {
        const std::string text = field_text(FieldValue(v));
        EXPECT_EQ(std::stof(text), v) << text;
    }
    EXPECT_EQ(field_text(FieldValue(Vec3{0.55f, 0.6f, 0.7f})), "[0.55, 0.6, 0.7]");
    EXPECT_EQ(field_text(FieldValue(std::string("blinn"))), "\"blinn\"");
}

}  // namespace
}  // namespace senca
