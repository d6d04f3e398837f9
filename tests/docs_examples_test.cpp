// The docs' examples run as written: the complete scene of docs/scene-format.md loads and
// draws, and every ```toml block of README.md and docs/*.md loads (and a scene draws) from where
// the text puts it (tests/doc_markdown.h: the markers that say where and what a block is).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>

#include "doc_markdown.h"
#include "raster/rasterizer.h"
#include "scene/scene_loader.h"
#include "test_support.h"
#include "texture/node_parser.h"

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

struct TomlCase {
    std::string name;   // README_130
    std::string where;  // README.md:130
    doc::Block block;
};

void PrintTo(const TomlCase& c, std::ostream* os) { *os << c.where; }

std::vector<TomlCase> toml_cases() {
    std::vector<TomlCase> cases;
    for (const doc::Document& d : doc::read_documents(test::source_dir()))
        for (const doc::Block& b : d.blocks) {
            if (b.language != "toml") continue;
            std::string stem = std::filesystem::path(d.file).stem().string();
            for (char& c : stem)
                if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
            cases.push_back({stem + "_" + std::to_string(b.line), d.file + ":" + std::to_string(b.line), b});
        }
    return cases;
}

const doc::Marker* marker(const doc::Block& b, const std::string& verb) {
    for (const doc::Marker& m : b.markers)
        if (m.verb == verb) return &m;
    return nullptr;
}

// The lines that are not comments or blank, each without a trailing comment's spaces.
std::vector<std::string> key_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);)
        if (const std::string t = doc::trim(l); !t.empty() && t[0] != '#') lines.push_back(t);
    return lines;
}

class DocsToml : public ::testing::TestWithParam<TomlCase> {};

TEST_P(DocsToml, Loads) {
    const TomlCase& c = GetParam();
    const doc::Block& b = c.block;
    if (const doc::Marker* skip = marker(b, "skip")) GTEST_SKIP() << c.where << ": " << skip->arguments;
    const std::string root = doc::copy_of_tree();
    if (const doc::Marker* node = marker(b, "node")) {
        const std::string path = test::write_file(root + "/" + node->arguments, "doc-block.toml", b.text);
        TextureCache cache;
        try {
            EXPECT_NE(load_texture_node_file(path, cache), nullptr);
        } catch (const std::exception& e) {
            FAIL() << c.where << ": " << e.what() << "\n" << b.text;
        }
        // "# docs/images/textures/mix.toml": the block shows that file's keys as they are.
        const std::string first = b.text.substr(0, b.text.find('\n'));
        if (first.rfind("# ", 0) == 0 && test::file_exists(test::source_dir() + "/" + first.substr(2))) {
            EXPECT_EQ(key_lines(b.text), key_lines(test::read_bytes(test::source_dir() + "/" + first.substr(2))))
                << c.where << " is not " << first.substr(2);
        }
        return;
    }
    std::string text = b.text, dir = "scenes";
    if (const doc::Marker* material = marker(b, "material")) {
        text = "[[material]]\nname = \"doc-block\"\n" + text;
        if (!material->arguments.empty()) dir = material->arguments;
    }
    if (const doc::Marker* scene = marker(b, "add-to")) {
        text = test::read_bytes(root + "/" + scene->arguments) + "\n" + text;
        dir = std::filesystem::path(scene->arguments).parent_path().string();
    }
    const doc::Marker* save = marker(b, "save");
    const std::string path = save ? root + "/" + save->arguments : test::write_file(root + "/" + dir, "doc-block.toml", text);
    LoadOptions small;
    small.width = 32;
    small.height = 24;
    try {
        const Scene scene = load_scene(path, small);
        const Image image = Rasterizer(scene).render(RenderOptions{}).color;
        EXPECT_EQ(image.width, 32);
    } catch (const std::exception& e) {
        FAIL() << c.where << ": " << e.what() << "\n" << text;
    }
}

INSTANTIATE_TEST_SUITE_P(Docs, DocsToml, ::testing::ValuesIn(toml_cases()),
                         [](const ::testing::TestParamInfo<TomlCase>& info) { return info.param.name; });

}  // namespace
}  // namespace senca
