// Mesh formats through assimp (scene/assimp_loader.h): assimp-testmodels' PLY, STL, Collada, FBX,
// 3DS and OFF samples load with their materials and draw; its malformed ones are refused in one
// line, the one that claims 3.5e11 vertices before anything is allocated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <memory>

#include <chrono>
#include <cmath>

#include "core/color.h"
#include "core/error.h"
#include "raster/rasterizer.h"
#include "scene/assimp_loader.h"
#include "scene/mtl_textures.h"
#include "texture/node.h"
#include "scene/scene_loader.h"
#include "test_support.h"

namespace senca {
namespace {

const std::string kModels = "/usr/share/assimp/models/";

LoadOptions small() {
    LoadOptions o;
    o.width = 64;
    o.height = 48;
    return o;
}

// The share of pixels a render covers (differs from the black background).
double coverage(const Image& image) {
    size_t covered = 0;
    for (const Color& c : image.pixels) covered += c.x + c.y + c.z > 0.01f;
    return double(covered) / double(image.pixels.size());
}

TEST(AssimpLoader, EveryFormatsSampleLoadsAndDraws) {
    struct Case {
        const char* file;
        size_t min_triangles;
    };
    for (const Case& c : {Case{"PLY/Wuson.ply", 1000}, Case{"PLY/cube_binary.ply", 12}, Case{"STL/Spider_binary.stl", 1000},
                          Case{"STL/Spider_ascii.stl", 1000}, Case{"Collada/duck.dae", 4000}, Case{"FBX/box.fbx", 12},
                          Case{"3DS/cube_with_diffuse_texture.3DS", 12}, Case{"OFF/Wuson.off", 1000}}) {
        SCOPED_TRACE(c.file);
        const Scene scene = load_scene(kModels + c.file, small());
        EXPECT_GE(scene.mesh.triangle_count(), c.min_triangles);
        EXPECT_TRUE(scene.mesh.has_normals());
        EXPECT_FALSE(scene.materials.empty());
        const Bounds b = mesh_bounds(scene.mesh);
        EXPECT_TRUE(std::isfinite(b.extent().x) && b.extent().x > 0);
        const double covered = coverage(Rasterizer(scene).render(RenderOptions{}).color);
        EXPECT_GT(covered, 0.03);
        EXPECT_LT(covered, 0.95);
    }
}

// The duck's material: its TGA texture bound as the diffuse map; the picture is yellow.
TEST(AssimpLoader, MaterialsAndTexturesAreMapped) {
    const Scene scene = load_scene(kModels + "Collada/duck.dae", small());
    bool textured = false;
    for (const Material& m : scene.materials) textured |= bool(m.textures.diffuse);
    EXPECT_TRUE(textured);
    for (const std::string& w : scene.warnings) ADD_FAILURE() << w;
    const Image image = Rasterizer(scene).render(RenderOptions{}).color;
    Color sum{0, 0, 0};
    for (const Color& c : image.pixels) sum += c;
    EXPECT_GT(sum.x, 2.0f * sum.z);  // yellow: far more red (and green) than blue
    EXPECT_GT(sum.y, 1.5f * sum.z);
}

// A texture named in another case (TEST.PNG for test.png) is taken, with a warning that says so.
TEST(AssimpLoader, TextureNamesInAnotherCase) {
    const AssimpModel model = load_assimp(kModels + "3DS/cube_with_diffuse_texture.3DS");
    ASSERT_FALSE(model.materials.empty());
    EXPECT_TRUE(model.materials[0].textures.diffuse);
    ASSERT_EQ(model.warnings.size(), 1u);
    EXPECT_NE(model.warnings[0].find("'TEST.PNG' taken as test.png"), std::string::npos) << model.warnings[0];
}

// STL's degenerate facets have (0, 0, 0) normals: the file's normals give way to computed ones.
TEST(AssimpLoader, BadFileNormalsAreComputedInstead) {
    const AssimpModel model = load_assimp(kModels + "STL/Spider_binary.stl");
    EXPECT_FALSE(model.normals_from_file);
    EXPECT_FALSE(model.warnings.empty());
}

TEST(AssimpLoader, MalformedFilesAreRefusedInOneLine) {
    for (const char* file : {"invalid/empty.ply", "invalid/empty.off", "invalid/empty.3ds", "invalid/empty.x"}) {
        SCOPED_TRACE(file);
        try {
            load_scene(kModels + file, small());
            ADD_FAILURE() << "loaded";
        } catch (const InputError& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind(kModels + file + ": cannot read mesh: ", 0), 0u) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos);
        }
    }
    const auto start = std::chrono::steady_clock::now();
    try {
        load_scene(kModels + "invalid/OutOfMemory.off", small());
        ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), kModels + "invalid/OutOfMemory.off:2: cannot read mesh: its vertex count "
                                                   "353535235358 does not fit in a file of 309 bytes");
    }
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

// As an object of a scene file, with the file's own materials or the object's.
TEST(AssimpLoader, AsASceneObject) {
    const std::string dir = test::scratch_dir();
    const std::string scene_file = test::write_file(dir, "duck.toml",
                                                    "[[object]]\nmesh = \"" + kModels + "Collada/duck.dae\"\nscale = 0.01\n"
                                                    "[[object]]\nmesh = \"" + kModels + "PLY/cube_binary.ply\"\n"
                                                    "material = \"red\"\ntranslate = [3, 0, 0]\n"
                                                    "[[material]]\nname = \"red\"\ndiffuse = [1, 0, 0]\n");
    const Scene scene = load_scene(scene_file, small());
    EXPECT_GT(scene.mesh.triangle_count(), 4000u);
    EXPECT_GE(scene.materials.size(), 2u);
    EXPECT_EQ(scene.materials[0].name, "red");
}

// An OBJ made on Windows names its maps ".\SpiderTex.jpg": found, so the spider is textured.
TEST(AssimpLoader, WindowsSeparatorsInAnObjsMaps) {
    const Scene scene = load_scene(kModels + "OBJ/spider.obj", small());
    int textured = 0;
    for (const Material& m : scene.materials) textured += bool(m.textures.diffuse);
    EXPECT_EQ(textured, 5);
    EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front();
}

// FBX holds its images: box.FBX's 512 x 512 PNG ("*0") is its diffuse map, drawn: the texture's
// corners are orange, red, green and blue around a black "1", and the visible face shows them.
TEST(AssimpLoader, EmbeddedTexturesAreRead) {
    LoadOptions larger;
    larger.width = 160, larger.height = 120;
    const Scene scene = load_scene(kModels + "FBX/embedded_ascii/box.FBX", larger);
    for (const std::string& w : scene.warnings) ADD_FAILURE() << w;
    int textured = 0;
    for (const Material& m : scene.materials) textured += bool(m.textures.diffuse);
    EXPECT_EQ(textured, 1);
    const Image image = Rasterizer(scene).render(RenderOptions{}).color;
    int red = 0, green = 0, blue = 0, dark = 0;
    for (const Color& c : image.pixels) {
        if (c.x + c.y + c.z == 0) continue;  // the background
        red += c.x > 0.3f && c.x > 2 * c.y && c.x > 2 * c.z;
        green += c.y > 0.3f && c.y > 1.5f * c.x && c.y > 1.5f * c.z;
        blue += c.z > 0.3f && c.z > 2 * c.x && c.z > 1.5f * c.y;
        dark += c.x + c.y + c.z < 0.15f;
    }
    EXPECT_GT(red, 20);
    EXPECT_GT(green, 20);
    EXPECT_GT(blue, 20);
    EXPECT_GT(dark, 20);  // the digit
    // An embedded TGA named by its file name (the file says it is TGA data): read too.
    const Scene grid = load_scene(kModels + "FBX/box_orphant_embedded_texture.fbx", small());
    for (const std::string& w : grid.warnings) ADD_FAILURE() << w;
    textured = 0;
    for (const Material& m : grid.materials) textured += bool(m.textures.diffuse);
    EXPECT_EQ(textured, 1);
}

// Uncompressed embedded texels (assimp's aiTexel arrays, here already RGBA) are 8-bit codes in
// the map's colour space: map_Kd's sRGB; a size that does not match the data is a warning.
TEST(AssimpLoader, UncompressedEmbeddedTexels) {
    auto image = std::make_shared<EmbeddedImage>();
    image->width = 2, image->height = 1;
    image->bytes = {255, 0, 0, 255, 0, 128, 255, 255};
    Material m;
    m.diffuse = {1, 1, 1};
    TextureReference ref;
    ref.path = "embedded texture *0";
    ref.source = "material 'm'";
    ref.embedded = image;
    m.maps.diffuse = ref;
    std::vector<std::string> warnings;
    bind_mtl_maps(m, warnings);
    EXPECT_TRUE(warnings.empty());
    ASSERT_TRUE(m.textures.diffuse);
    ShadingPoint left, right;
    left.lookup.uv = {0.25f, 0.5f};
    right.lookup.uv = {0.75f, 0.5f};
    EXPECT_EQ(m.textures.diffuse->evaluate(left), (Color{1, 0, 0}));
    const Color c = m.textures.diffuse->evaluate(right);
    EXPECT_EQ(c.x, 0.0f);
    EXPECT_NEAR(c.y, srgb_to_linear(128 / 255.0f), 1e-6f);
    EXPECT_EQ(c.z, 1.0f);

    auto short_image = std::make_shared<EmbeddedImage>(*image);
    short_image->bytes.resize(5);
    Material bad;
    ref.embedded = short_image;
    bad.maps.diffuse = ref;
    bind_mtl_maps(bad, warnings);
    EXPECT_FALSE(bad.textures.diffuse);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("material 'm': cannot read texture map 'embedded texture *0' (cannot read image: 2 x 1 texels in 5 bytes)"),
              std::string::npos) << warnings[0];
}

// A reference to an image the file does not hold, and an embedded image that is not one: a
// warning each naming the file and the material, and the model drawn without that map.
TEST(AssimpLoader, BadEmbeddedTexturesAreWarnings) {
    const std::string dir = test::scratch_dir();
    std::string duck = test::read_bytes(kModels + "Collada/duck.dae");
    duck.replace(duck.find("./duckCM.tga"), std::strlen("./duckCM.tga"), "*3");
    const std::string missing = test::write_file(dir, "duck.dae", duck);
    const Scene scene = load_scene(missing, small());
    ASSERT_EQ(scene.warnings.size(), 1u);
    EXPECT_EQ(scene.warnings[0], missing + ": material 'blinn3': embedded texture '*3' is not in the file (it holds 0 images); "
                                           "the map is left out");
    for (const Material& m : scene.materials) EXPECT_FALSE(m.textures.diffuse);

    std::string box = test::read_bytes(kModels + "FBX/embedded_ascii/box.FBX");
    const size_t png = box.find("\"iVBORw0KGgo");  // the PNG signature, base64
    ASSERT_NE(png, std::string::npos);
    box.replace(png + 1, 11, "AAAAAAAAAAA");
    const std::string corrupt = test::write_file(dir, "box.fbx", box);
    const test::CommandResult r = test::run_senca("render " + corrupt + " -o " + dir + "/box.png --size 64x48");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    // The file names the image by the name it had, "..\\..\\..\\Desktop\\uv_test.png".
    const std::string warning = "senca: warning: " + corrupt + ": material '03 - Default': cannot read texture map "
                                "'embedded texture ..\\..\\..\\Desktop\\uv_test.png' (cannot read image: not PNG, JPEG or "
                                "Radiance HDR data); the map is left out\n";
    EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
    size_t warnings = 0;
    for (size_t at = r.output.find("warning"); at != std::string::npos; at = r.output.find("warning", at + 1)) ++warnings;
    EXPECT_EQ(warnings, 1u) << r.output;
}

// A material with a specular colour but no shininess (PLY's and STL's defaults: specular white,
// no exponent) has no highlight: with f = 0 it would paint the whole lit side white.
TEST(AssimpLoader, NoShininessNoHighlight) {
    for (const char* file : {"PLY/Wuson.ply", "STL/Spider_binary.stl"}) {
        const AssimpModel model = load_assimp(kModels + file);
        ASSERT_FALSE(model.materials.empty()) << file;
        EXPECT_EQ(model.materials[0].specular, Color(0.0f)) << file;
        EXPECT_EQ(model.materials[0].shininess, 0.0f) << file;
    }
    // A material that gives one keeps its specular colour.
    const AssimpModel box = load_assimp(kModels + "FBX/box.fbx");
    EXPECT_GT(box.materials[0].specular.x, 0.0f);
    EXPECT_GT(box.materials[0].shininess, 1.0f);
}

TEST(AssimpLoader, CommandRendersAPly) {
    const std::string out = test::scratch_dir() + "/wuson.png";
    const test::CommandResult r = test::run_senca("render " + kModels + "PLY/Wuson.ply -o " + out + " --size 64x48 --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(test::file_exists(out));
}

}  // namespace
}  // namespace senca
