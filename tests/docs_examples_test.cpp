// The docs' examples run as written: the complete scene of docs/scene-format.md loads and draws.
#include <gtest/gtest.h>

#include <regex>

#include "raster/rasterizer.h"
#include "scene/scene_loader.h"
#include "test_support.h"

namespace senca {
namespace {

// The first ```toml block after a heading of the document.
std::string toml_block_after(const std::string& document, const std::string& heading) {
    const size_t at = document.find(heading);
    if (at == std::string::npos) return "";
    const size_t open = document.find("```toml\n", at);
    const size_t close = document.find("```", open + 8);
    if (open == std::string::npos || close == std::string::npos) return "";
    return document.substr(open + 8, close - open - 8);
}

TEST(DocsExamples, CompleteSceneExampleRenders) {
    std::string text = toml_block_after(test::read_bytes(test::source_dir() + "/docs/scene-format.md"), "## A complete example");
    ASSERT_FALSE(text.empty());
    // Saved in scenes/ it names the bunny the build makes; here it is saved elsewhere.
    const std::string named = "\"../build/assets/bunny.obj\"";
    ASSERT_NE(text.find(named), std::string::npos);
    text.replace(text.find(named), named.size(), "\"" + test::bunny_obj() + "\"");
    LoadOptions small;
    small.width = 80;
    small.height = 60;
    const Scene scene = load_scene(test::write_file(test::scratch_dir(), "example.toml", text), small);
    EXPECT_EQ(scene.lights.size(), 2u);
    ASSERT_EQ(scene.materials.size(), 4u);  // the three of the file and the bunny's own
    EXPECT_EQ(scene.materials[3].name, "default");
    const Bounds b = mesh_bounds(scene.mesh);
    EXPECT_LT(b.hi.y, 3.0f);  // and a sensible size: nothing above the sphere's top but the teapot's knob
    const Image image = Rasterizer(scene).render(RenderOptions{}).color;
    size_t lit = 0;
    for (const Color& c : image.pixels) lit += c.x + c.y + c.z > 0.3f;
    EXPECT_GT(lit, image.pixels.size() / 3);
}

}  // namespace
}  // namespace senca
