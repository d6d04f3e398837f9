// The `senca` command end to end: render, compare and info, their outputs, their numbers and
// their error messages and exit statuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/image.h"
#include "core/image_file.h"
#include "test_support.h"

using namespace senca;
namespace fs = std::filesystem;

namespace {

using test::files_in;
using test::read_bytes;

std::string quote(const std::string& s) { return "'" + s + "'"; }

std::string scene_path(const std::string& name) { return test::source_dir() + "/scenes/" + name; }

// The 8-bit code value a PNG/PPM channel holds, from an image read back with Linear decoding.
int code(float v) { return int(std::lround(v * 255.0f)); }

struct Rgb8 {
    int r, g, b;
    bool operator==(const Rgb8&) const = default;
};
Rgb8 code_at(const Image& image, int x, int y) {
    const Color& c = image.at(x, y);
    return {code(c.x), code(c.y), code(c.z)};
}
std::ostream& operator<<(std::ostream& os, const Rgb8& c) {
    return os << "(" << c.r << ", " << c.g << ", " << c.b << ")";
}

// An 8-bit image file read back as its code values (linear decoding: value = code / 255).
Image read_codes(const std::string& path) { return read_image(path, OutputEncoding::Linear); }

// Number of pixels where any channel differs by more than tolerance.
int differing_pixels(const Image& a, const Image& b, float tolerance = 0.0f) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    if (a.width != b.width || a.height != b.height) return -1;
    int n = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        const Color &p = a.pixels[i], &q = b.pixels[i];
        if (std::fabs(p.x - q.x) > tolerance || std::fabs(p.y - q.y) > tolerance || std::fabs(p.z - q.z) > tolerance)
            ++n;
    }
    return n;
}

// A sub-rectangle of an image.
Image crop(const Image& image, int x0, int y0, int w, int h) {
    Image out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) out.at(x, y) = image.at(x0 + x, y0 + y);
    return out;
}

int distinct_colours(const Image& image) {
    std::vector<Rgb8> seen;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            Rgb8 c = code_at(image, x, y);
            if (std::find(seen.begin(), seen.end(), c) == seen.end()) seen.push_back(c);
            if (seen.size() > 64) return int(seen.size());
        }
    return int(seen.size());
}

// A camera looking straight down at a large plane that only emits light, so every pixel is
// the emission (no lights, no ambient light, no fog, one sample per pixel).
std::string glow_scene(const std::string& encoding, int width = 32, int height = 16) {
    return "[output]\n"
           "width = " + std::to_string(width) + "\n"
           "height = " + std::to_string(height) + "\n"
           "background = [1, 0, 1]\n"
           "encoding = \"" + encoding + "\"\n"
           "samples = 1\n"
           "[camera]\n"
           "projection = \"orthographic\"\n"
           "position = [0, 5, 0]\n"
           "look_at = [0, 0, 0]\n"
           "up = [0, 0, -1]\n"
           "height = 2\n"
           "[shading]\n"
           "global_ambient = [0, 0, 0]\n"
           "[[material]]\n"
           "name = \"glow\"\n"
           "ambient = [0, 0, 0]\n"
           "diffuse = [0, 0, 0]\n"
           "specular = [0, 0, 0]\n"
           "emission = [0.25, 0.5, 0.75]\n"
           "[[object]]\n"
           "mesh = \"plane\"\n"
           "scale = 10\n"
           "material = \"glow\"\n";
}

// The same plane lit by the global ambient light too: ambient = p_a G_a = (0.25, 0.125, 0.5),
// emission (0.25, 0.5, 0.75), no diffuse or specular (no lights); the sum (0.5, 0.625, 1.25)
// clamps to (0.5, 0.625, 1).
std::string ambient_glow_scene() {
    return "[output]\n"
           "width = 24\n"
           "height = 12\n"
           "encoding = \"linear\"\n"
           "[camera]\n"
           "projection = \"orthographic\"\n"
           "position = [0, 5, 0]\n"
           "look_at = [0, 0, 0]\n"
           "up = [0, 0, -1]\n"
           "height = 2\n"
           "[shading]\n"
           "global_ambient = [0.5, 0.5, 0.5]\n"
           "[[material]]\n"
           "name = \"glow\"\n"
           "ambient = [0.5, 0.25, 1]\n"
           "diffuse = [0.7, 0.7, 0.7]\n"
           "specular = [1, 1, 1]\n"
           "shininess = 10\n"
           "emission = [0.25, 0.5, 0.75]\n"
           "[[object]]\n"
           "mesh = \"plane\"\n"
           "scale = 10\n"
           "material = \"glow\"\n";
}

// A single diffuse sphere on black: smooth inside, hard silhouette.
std::string sphere_scene(int size) {
    return "[output]\n"
           "width = " + std::to_string(size) + "\n"
           "height = " + std::to_string(size) + "\n"
           "samples = 1\n"
           "[camera]\n"
           "position = [0, 0, 4]\n"
           "fov_y = 40\n"
           "[shading]\n"
           "method = \"phong\"\n"
           "[[light]]\n"
           "type = \"directional\"\n"
           "direction = [-0.3, -0.4, -1]\n"
           "[[material]]\n"
           "name = \"matte\"\n"
           "ambient = [0.2, 0.2, 0.2]\n"
           "diffuse = [0.8, 0.6, 0.4]\n"
           "[[object]]\n"
           "mesh = \"sphere\"\n"
           "subdivisions = 5\n"
           "material = \"matte\"\n";
}

// Runs `senca ARGS`, which must fail with exit status `status` and exactly one line of output,
// `expected_start` followed by text containing `part`; the output folder must stay empty.
void expect_failure(const std::string& args, int status, const std::string& out_dir, const std::string& expected_start,
                    const std::string& part) {
    SCOPED_TRACE("senca " + args);
    test::CommandResult r = test::run_senca(args);
    EXPECT_EQ(r.exit_code, status) << r.output;
    ASSERT_FALSE(r.output.empty());
    EXPECT_EQ(r.output.back(), '\n') << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "not a single line:\n" << r.output;
    EXPECT_EQ(r.output.rfind(expected_start, 0), 0u) << "expected to start with \"" << expected_start << "\":\n"
                                                     << r.output;
    EXPECT_NE(r.output.find(part), std::string::npos) << "expected \"" << part << "\" in:\n" << r.output;
    EXPECT_EQ(files_in(out_dir), std::vector<std::string>{}) << "left behind in the output folder";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// render: formats, sizes, exact pixel values

TEST(CliRender, DemoWritesA960x540PngThatIsNotUniform) {
    std::string dir = test::scratch_dir();
    std::string out = dir + "/demo.png";
    test::CommandResult r = test::run_senca("render " + quote(scene_path("demo.toml")) + " -o " + quote(out) + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output, "");
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"demo.png"});
    Image image = read_codes(out);
    EXPECT_EQ(image.width, 960);
    EXPECT_EQ(image.height, 540);
    EXPECT_GT(distinct_colours(image), 64);
    // The background (fog colour) shows at the top; the floor and objects below are other colours.
    Image top = crop(image, 0, 0, 960, 1), bottom = crop(image, 0, 539, 960, 1);
    EXPECT_GT(differing_pixels(top, bottom, 2.0f / 255), 900);
}

TEST(CliRender, SizeOverridesTheScene) {
    std::string dir = test::scratch_dir();
    std::string out = dir + "/small.png";
    test::CommandResult r =
        test::run_senca("render " + quote(scene_path("demo.toml")) + " -o " + quote(out) + " --size 200x100 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    Image image = read_codes(out);
    EXPECT_EQ(image.width, 200);
    EXPECT_EQ(image.height, 100);
    EXPECT_GT(distinct_colours(image), 64);
}

TEST(CliRender, PpmOutputHasTheP6HeaderAndTheSamePixelsAsPng) {
    std::string dir = test::scratch_dir();
    std::string args = "render " + quote(scene_path("demo.toml")) + " --size 160x90 --quiet -o ";
    ASSERT_EQ(test::run_senca(args + quote(dir + "/a.ppm")).exit_code, 0);
    ASSERT_EQ(test::run_senca(args + quote(dir + "/a.png")).exit_code, 0);
    std::string bytes = read_bytes(dir + "/a.ppm");
    const std::string header = "P6\n160 90\n255\n";
    ASSERT_EQ(bytes.size(), header.size() + 160 * 90 * 3);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    Image ppm = read_codes(dir + "/a.ppm"), png = read_codes(dir + "/a.png");
    EXPECT_EQ(ppm.width, 160);
    EXPECT_EQ(ppm.height, 90);
    EXPECT_EQ(differing_pixels(ppm, png), 0);
    EXPECT_EQ(files_in(dir), (std::vector<std::string>{"a.png", "a.ppm"}));
}

TEST(CliRender, ExrHoldsTheExactLinearEmission) {
    std::string dir = test::scratch_dir();
    std::string scene = test::write_file(dir, "in/glow.toml", glow_scene("srgb"));
    std::string out = dir + "/out/glow.exr";
    fs::create_directories(dir + "/out");
    test::CommandResult r = test::run_senca("render " + quote(scene) + " -o " + quote(out) + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(files_in(dir + "/out"), std::vector<std::string>{"glow.exr"});
    Image image = read_image(out, OutputEncoding::Linear);
    ASSERT_EQ(image.width, 32);
    ASSERT_EQ(image.height, 16);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            ASSERT_EQ(image.at(x, y).x, 0.25f) << x << "," << y;
            ASSERT_EQ(image.at(x, y).y, 0.5f) << x << "," << y;
            ASSERT_EQ(image.at(x, y).z, 0.75f) << x << "," << y;
        }
}

TEST(CliRender, LinearPngHoldsRound255TimesTheValue) {
    std::string dir = test::scratch_dir();
    std::string scene = test::write_file(dir, "glow.toml", glow_scene("linear"));
    std::string out = dir + "/glow.png";
    test::CommandResult r = test::run_senca("render " + quote(scene) + " -o " + quote(out) + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    Image image = read_codes(out);
    ASSERT_EQ(image.width, 32);
    ASSERT_EQ(image.height, 16);
    // round(255 * 0.25) = round(63.75), round(255 * 0.5) = round(127.5), round(255 * 0.75) = round(191.25)
    const Rgb8 expected{64, 128, 191};
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) ASSERT_EQ(code_at(image, x, y), expected) << x << "," << y;
}

TEST(CliRender, SrgbPngHoldsRound255TimesTheEncodedValue) {
    std::string dir = test::scratch_dir();
    std::string scene = test::write_file(dir, "glow.toml", glow_scene("srgb"));
    std::string out = dir + "/glow.png";
    test::CommandResult r = test::run_senca("render " + quote(scene) + " -o " + quote(out) + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto srgb = [](double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055; };
    const Rgb8 expected{int(std::lround(255 * srgb(0.25))), int(std::lround(255 * srgb(0.5))),
                        int(std::lround(255 * srgb(0.75)))};
    EXPECT_EQ(expected, (Rgb8{137, 188, 225}));  // the values, worked out by hand
    Image image = read_codes(out);
    ASSERT_EQ(image.width, 32);
    ASSERT_EQ(image.height, 16);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) ASSERT_EQ(code_at(image, x, y), expected) << x << "," << y;
}

TEST(CliRender, OutputExtensionIsCaseInsensitive) {
    std::string dir = test::scratch_dir();
    std::string scene = test::write_file(dir, "in/glow.toml", glow_scene("linear", 8, 4));
    fs::create_directories(dir + "/out");
    test::CommandResult r = test::run_senca("render " + quote(scene) + " -o " + quote(dir + "/out/G.PNG") + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(files_in(dir + "/out"), std::vector<std::string>{"G.PNG"});
    Image image = read_codes(dir + "/out/G.PNG");
    EXPECT_EQ(code_at(image, 3, 2), (Rgb8{64, 128, 191}));
}

TEST(CliRender, OverwritesAnExistingOutput) {
    std::string dir = test::scratch_dir();
    std::string scene = test::write_file(dir, "in/glow.toml", glow_scene("linear", 8, 4));
    std::string out = test::write_file(dir, "out/glow.png", "not a png");
    test::CommandResult r = test::run_senca("render " + quote(scene) + " -o " + quote(out) + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(files_in(dir + "/out"), std::vector<std::string>{"glow.png"});
    Image image = read_codes(out);
    EXPECT_EQ(image.width, 8);
    EXPECT_EQ(image.height, 4);
}

// ---------------------------------------------------------------------------------------------
// errors: exit status 2 for bad input, 1 for a failed render; one line; nothing left behind

TEST(CliErrors, TomlSyntaxErrorNamesFileAndLine) {
    std::string in = test::scratch_dir(), out = test::scratch_dir();
    std::string scene = test::write_file(in, "broken.toml", "[output]\nwidth = 64\nheight = = 3\n");
    expect_failure("render " + quote(scene) + " -o " + quote(out + "/x.png"), 2, out, "senca: " + scene + ":3: ",
                   "TOML syntax error");
}

TEST(CliErrors, UnknownKeySuggestsTheNearestOne) {
    std::string in = test::scratch_dir(), out = test::scratch_dir();
    std::string scene = test::write_file(in, "typo.toml",
                                         "[[material]]\n"
                                         "name = \"m\"\n"
                                         "difuse = [1, 1, 1]\n");
    expect_failure("render " + quote(scene) + " -o " + quote(out + "/x.png"), 2, out, "senca: " + scene + ":3: ",
                   "unknown key 'difuse' in [[material]]; did you mean 'diffuse'?");
}

TEST(CliErrors, BadEnumValueSuggestsTheNearestOne) {
    std::string in = test::scratch_dir(), out = test::scratch_dir();
    std::string scene = test::write_file(in, "enum.toml", "[output]\nwidth = 8\n\n[shading]\nmethod = \"phog\"\n");
    expect_failure("render " + quote(scene) + " -o " + quote(out + "/x.png"), 2, out, "senca: " + scene + ":5: ",
                   "did you mean \"phong\"?");
}

TEST(CliErrors, BadSceneInCompareAndInfo) {
    std::string in = test::scratch_dir(), out = test::scratch_dir();
    std::string scene = test::write_file(in, "typo.toml", "[output]\nwidht = 8\n");
    expect_failure("compare " + quote(scene) + " -o " + quote(out + "/x.png"), 2, out, "senca: " + scene + ":2: ",
                   "unknown key 'widht' in [output]; did you mean 'width'?");
    expect_failure("info " + quote(scene), 2, out, "senca: " + scene + ":2: ", "did you mean 'width'?");
}

TEST(CliErrors, MissingInputFile) {
    std::string in = test::scratch_dir(), out = test::scratch_dir();
    std::string missing = in + "/nothing-here.toml";
    expect_failure("render " + quote(missing) + " -o " + quote(out + "/x.png"), 2, out, "senca: " + missing + ": ",
                   "cannot open file");
    std::string missing_obj = in + "/nothing-here.obj";
    expect_failure("render " + quote(missing_obj) + " -o " + quote(out + "/x.png"), 2, out,
                   "senca: " + missing_obj + ": ", "cannot open");
    expect_failure("info " + quote(missing), 2, out, "senca: " + missing + ": ", "cannot open file");
}

TEST(CliErrors, BadSize) {
    std::string in = test::scratch_dir(), out = test::scratch_dir();
    std::string scene = test::write_file(in, "glow.toml", glow_scene("linear", 8, 4));
    std::string args = "render " + quote(scene) + " -o " + quote(out + "/x.png") + " --size ";
    expect_failure(args + "0x5", 2, out, "senca: --size: ", "0x5 is out of range");
    expect_failure(args + "5x0", 2, out, "senca: --size: ", "5x0 is out of range");
    expect_failure(args + "abcx", 2, out, "senca: --size: ", "expected WIDTHxHEIGHT, e.g. 800x600, got 'abcx'");
    expect_failure(args + "20000x20000", 2, out, "senca: --size: ", "20000x20000 is out of range");
    expect_failure(args + "16385x1", 2, out, "senca: --size: ", "out of range");
    expect_failure(args + "-3x4", 2, out, "senca: ", "--size");
    // Three panels of 6000 pixels are wider than 16384.
    expect_failure("compare " + quote(scene) + " -o " + quote(out + "/x.png") + " --size 6000x10", 2, out,
                   "senca: --size: ", "too wide");
}

TEST(CliErrors, UnknownOutputExtension) {
    std::string out = test::scratch_dir();
    std::string jpg = out + "/x.jpg";
    expect_failure("render " + quote(scene_path("demo.toml")) + " -o " + quote(jpg), 2, out, "senca: " + jpg + ": ",
                   "unknown output format '.jpg' (use .png, .ppm, .exr or .hdr)");
    expect_failure("compare " + quote(scene_path("compare.toml")) + " -o " + quote(jpg), 2, out, "senca: " + jpg + ": ",
                   "unknown output format '.jpg'");
    std::string bare = out + "/noextension";
    expect_failure("render " + quote(scene_path("demo.toml")) + " -o " + quote(bare), 2, out, "senca: " + bare + ": ",
                   "unknown output format");
}

TEST(CliErrors, UnknownFlagAndBadOptionValues) {
    std::string out = test::scratch_dir();
    std::string args = "render " + quote(scene_path("demo.toml")) + " -o " + quote(out + "/x.png") + " --size 16x9 ";
    expect_failure(args + "--bogus", 2, out, "senca: ", "--bogus");
    expect_failure(args + "--samples 3", 2, out, "senca: --samples: ", "must be 1, 4 or 16, not '3'");
    expect_failure(args + "--samples many", 2, out, "senca: ", "must be 1, 4 or 16, not 'many'");
    expect_failure(args + "--shading smooth", 2, out, "senca: --shading: ", "smooth");
    expect_failure(args + "--specular cook", 2, out, "senca: --specular: ", "cook");
    expect_failure(args + "--threads -1", 2, out, "senca: ", "--threads");
    expect_failure(args + "--repeat 0", 2, out, "senca: ", "--repeat");
    // compare has no --shading (it renders all three) and no --passes.
    std::string compare = "compare " + quote(scene_path("compare.toml")) + " -o " + quote(out + "/x.png") + " ";
    expect_failure(compare + "--shading flat", 2, out, "senca: ", "--shading");
    expect_failure(compare + "--passes", 2, out, "senca: ", "--passes");
}

TEST(CliErrors, MissingArgumentsAndSubcommand) {
    std::string out = test::scratch_dir();
    expect_failure("render " + quote(scene_path("demo.toml")), 2, out, "senca: ", "--output");
    expect_failure("frobnicate", 2, out, "senca: ", "unknown command 'frobnicate'");
    expect_failure("rendr " + quote(scene_path("demo.toml")), 2, out, "senca: unknown command 'rendr'; did you mean render?",
                   "render");
}

// ---------------------------------------------------------------------------------------------
// The command line itself: usage, misspelt options, options the backend ignores, exit statuses

TEST(CliUsage, NoArgumentsPrintsTheCommandsAndExitsWithStatus2) {
    const test::CommandResult r = test::run_senca("");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(r.output.rfind("usage: senca COMMAND INPUT [OPTIONS]\n\ncommands:\n", 0), 0u) << r.output;
    for (const char* command : {"render", "compare", "info", "merge", "texture", "view", "submit"})
        EXPECT_NE(r.output.find("\n  " + std::string(command) + " "), std::string::npos) << command << " in\n" << r.output;
    EXPECT_NE(r.output.find("  render    render a scene or a mesh to an image\n"), std::string::npos) << r.output;
    const std::string last = "\nsenca COMMAND --help lists a command's options; senca --version prints the version.\n";
    ASSERT_GE(r.output.size(), last.size());
    EXPECT_EQ(r.output.substr(r.output.size() - last.size()), last) << r.output;
    // --help itself is no error.
    EXPECT_EQ(test::run_senca("--help").exit_code, 0);
    EXPECT_EQ(test::run_senca("render --help").exit_code, 0);
}

TEST(CliUsage, AMisspeltOptionGetsTheNearestOneSuggested) {
    const std::string out = test::scratch_dir();
    const std::string demo = quote(scene_path("demo.toml")), png = quote(out + "/x.png");
    const auto expect_line = [&](const std::string& args, const std::string& line) {
        SCOPED_TRACE("senca " + args);
        const test::CommandResult r = test::run_senca(args);
        EXPECT_EQ(r.exit_code, 2);
        EXPECT_EQ(r.output, line);
        EXPECT_EQ(files_in(out), std::vector<std::string>{});
    };
    expect_line("render " + demo + " -o " + png + " --sampels 4", "senca: unknown option --sampels; did you mean --samples?\n");
    // Without -o too: the misspelling, not the missing --output, is what to fix first.
    expect_line("render " + demo + " --sampels 4", "senca: unknown option --sampels; did you mean --samples?\n");
    expect_line("render " + demo + " -o " + png + " --backend trace --ssp=4", "senca: unknown option --ssp; did you mean --spp?\n");
    expect_line("render " + demo + " -o " + png + " --exposure -1 --tonemap aces",
                "senca: unknown option --tonemap; did you mean --tone-map?\n");
    expect_line("compare " + demo + " -o " + png + " --backend trace", "senca: unknown option --backend; did you mean --backends?\n");
    expect_line("texture " + quote(test::source_dir() + "/docs/images/textures/checker.toml") + " -o " + png + " --sise 64",
                "senca: unknown option --sise; did you mean --size?\n");
    expect_line("merge a.exr -o " + quote(out + "/m.exr") + " --compelte", "senca: unknown option --compelte; did you mean --complete?\n");
    expect_line("--verison", "senca: unknown option --verison; did you mean --version?\n");
    expect_line("render " + demo + " -o " + png + " --bogus", "senca: unknown option --bogus (see senca render --help)\n");
    // A negative value is a value: --exposure -1 renders.
    const test::CommandResult r = test::run_senca("render " + demo + " -o " + png + " --exposure -1 --size 16x9 --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(CliUsage, OptionsTheBackendIgnoresAreRefused) {
    const std::string out = test::scratch_dir();
    const std::string demo = quote(scene_path("demo.toml")), png = quote(out + "/x.png");
    const auto expect_line = [&](const std::string& args, const std::string& line) {
        SCOPED_TRACE("senca " + args);
        const test::CommandResult r = test::run_senca(args + " --size 16x9 --quiet");
        EXPECT_EQ(r.exit_code, 2);
        EXPECT_EQ(r.output, line);
        EXPECT_EQ(files_in(out), std::vector<std::string>{});
    };
    const std::string render = "render " + demo + " -o " + png + " ";
    expect_line(render + "--spp 4",
                "senca: --spp: sets the samples per pixel of --backend trace only (this render is --backend raster)\n");
    expect_line(render + "--backend gl --seed 3",
                "senca: --seed: seeds the random numbers of --backend trace only (this render is --backend gl)\n");
    expect_line(render + "--max-depth 2", "senca: --max-depth: sets the most bounces of --backend trace only (this render is --backend raster)\n");
    expect_line(render + "--filter gaussian",
                "senca: --filter: picks the pixel filter of --backend trace only (this render is --backend raster)\n");
    expect_line(render + "--backend trace --gpu 0",
                "senca: --gpu: chooses the device of --backend gl only (this render is --backend trace)\n");
    expect_line(render + "--backend trace --samples 4",
                "senca: --samples: sets the supersamples of --backend raster and gl only; --backend trace takes --spp (this "
                "render is --backend trace)\n");
    expect_line(render + "--backend trace --shading flat",
                "senca: --shading: picks the surface method of --backend raster and gl only (this render is --backend trace)\n");
    expect_line(render + "--backend trace --specular blinn",
                "senca: --specular: picks the specular term of --backend raster and gl only (this render is --backend trace)\n");
    const std::string compare = "compare " + demo + " -o " + png + " ";
    expect_line(compare + "--spp 4",
                "senca: --spp: sets the samples per pixel of --backend trace only (compare without --backends draws the "
                "rasterizer's three methods)\n");
    expect_line(compare + "--backends raster,gl --seed 1",
                "senca: --seed: seeds the random numbers of --backend trace only (this comparison is --backends raster,gl)\n");
    expect_line(compare + "--backends trace --samples 4",
                "senca: --samples: sets the supersamples of --backend raster and gl only; --backend trace takes --spp (this "
                "comparison is --backends trace)\n");
    const test::CommandResult submit =
        test::run_senca("submit " + demo + " -o " + quote(out + "/f-%04d.png") + " --frames 0:1 --dry-run --spp 8");
    EXPECT_EQ(submit.exit_code, 2);
    EXPECT_EQ(submit.output,
              "senca: --spp: sets the samples per pixel of --backend trace only (this submission is --backend raster)\n");
    const test::CommandResult info = test::run_senca("info " + demo + " --gpu 0");
    EXPECT_EQ(info.exit_code, 2);
    EXPECT_EQ(info.output, "senca: --gpu: chooses the device of senca info --gl only\n");
    // --time on raster keeps its own line.
    expect_line(render + "--time 1", "senca: --time: renders passes of samples of --backend trace only\n");
    // What each backend does use is taken.
    EXPECT_EQ(test::run_senca(render + "--backend trace --spp 1 --seed 2 --max-depth 1 --filter gaussian --size 8x8 --quiet").exit_code, 0);
    EXPECT_EQ(test::run_senca(render + "--shading flat --samples 4 --specular blinn --size 8x8 --quiet").exit_code, 0);
}

TEST(CliUsage, AFileInPlaceOfTheCommandSaysHowToRenderIt) {
    const std::string demo = scene_path("demo.toml");
    const test::CommandResult r = test::run_senca(quote(demo));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.output, "senca: unknown command '" + demo + "' (to render it: senca render " + demo + " -o OUT.png)\n");
}

TEST(CliErrors, UnsupportedInputType) {
    std::string in = test::scratch_dir(), out = test::scratch_dir();
    std::string txt = test::write_file(in, "scene.txt", "[output]\nwidth = 8\n");
    expect_failure("render " + quote(txt) + " -o " + quote(out + "/x.png"), 2, out, "senca: " + txt + ": ",
                   "unsupported input type '.txt' (expected a .toml scene, a mesh (.obj, .ply, .stl, .dae, .fbx, .3ds, "
                   ".off and the other formats assimp reads) or a .gltf/.glb model)");
    expect_failure("info " + quote(txt), 2, out, "senca: " + txt + ": ", "unsupported input type '.txt'");
}

// Exit status 2: an output senca cannot name is bad input, found before the render (README, "Exit status").
TEST(CliErrors, OutputIntoAMissingFolderFailsWithStatus2) {
    std::string dir = test::scratch_dir();
    std::string scene = test::write_file(dir, "glow.toml", glow_scene("linear", 8, 4));
    for (const char* ext : {".png", ".ppm", ".exr"}) {
        std::string out = dir + "/missing/out" + ext;
        SCOPED_TRACE(out);
        test::CommandResult r = test::run_senca("render " + quote(scene) + " -o " + quote(out) + " --quiet");
        EXPECT_EQ(r.exit_code, 2) << r.output;
        EXPECT_EQ(r.output, "senca: " + out + ": cannot write file: folder " + dir + "/missing does not exist\n");
        EXPECT_FALSE(fs::exists(dir + "/missing"));
        EXPECT_EQ(files_in(dir), std::vector<std::string>{"glow.toml"});
    }
    std::string out = dir + "/missing/sheet.png";
    test::CommandResult r =
        test::run_senca("compare " + quote(scene) + " -o " + quote(out) + " --quiet --size 8x4");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    r = test::run_senca("merge " + quote(dir + "/a.exr") + " -o " + quote(dir + "/missing/m.exr"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(r.output, "senca: " + dir + "/missing/m.exr: cannot write file: folder " + dir + "/missing does not exist\n");
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"glow.toml"});
}

// Exit status 1: the render was made but could not be written (here the output's name is a
// folder); the message names the output, not the temporary file it was written to.
TEST(CliErrors, FailedWriteNamesTheOutputNotItsTemporaryFileWithStatus1) {
    std::string dir = test::scratch_dir();
    std::string scene = test::write_file(dir, "glow.toml", glow_scene("linear", 8, 4));
    for (const char* ext : {".png", ".ppm", ".exr"}) {
        std::string out = dir + "/out" + ext;
        fs::create_directory(out);
        test::CommandResult r = test::run_senca("render " + quote(scene) + " -o " + quote(out) + " --quiet");
        EXPECT_EQ(r.exit_code, 1) << r.output;
        EXPECT_EQ(r.output.rfind("senca: " + out + ": cannot write", 0), 0u) << r.output;
        EXPECT_EQ(r.output.find(".tmp-"), std::string::npos) << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    }
    const std::vector<std::string> left = files_in(dir);
    EXPECT_EQ(left, (std::vector<std::string>{"glow.toml", "out.exr", "out.png", "out.ppm"})) << "a temporary file left behind";
}

// ---------------------------------------------------------------------------------------------
// --passes

TEST(CliPasses, WritesSixPassImagesBesideTheOutput) {
    std::string dir = test::scratch_dir();
    std::string out = dir + "/frame.png";
    test::CommandResult r = test::run_senca("render " + quote(scene_path("demo.toml")) + " -o " + quote(out) +
                                            " --size 160x90 --passes --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(files_in(dir), (std::vector<std::string>{"frame-ambient.png", "frame-background.png", "frame-diffuse.png",
                                                       "frame-emission.png", "frame-reflection.png", "frame-specular.png",
                                                       "frame.png"}));
    Image color = read_codes(out);
    std::vector<Image> passes;
    for (const char* pass : {"ambient", "diffuse", "specular", "emission"}) {
        Image image = read_codes(dir + "/frame-" + pass + ".png");
        EXPECT_EQ(image.width, 160) << pass;
        EXPECT_EQ(image.height, 90) << pass;
        EXPECT_GT(differing_pixels(image, color), 100) << pass << " is the colour image";
        passes.push_back(image);
    }
    // The lamp is the only emissive material: the emission pass is black except for a few pixels.
    int emissive = 0;
    for (const Color& c : passes[3].pixels) emissive += (c.x + c.y + c.z) > 0;
    EXPECT_GT(emissive, 0);
    EXPECT_LT(emissive, 160 * 90 / 20);
    // Without --passes only the one file is written.
    std::string dir2 = test::scratch_dir();
    ASSERT_EQ(test::run_senca("render " + quote(scene_path("demo.toml")) + " -o " + quote(dir2 + "/frame.png") +
                              " --size 16x9 --quiet")
                  .exit_code,
              0);
    EXPECT_EQ(files_in(dir2), std::vector<std::string>{"frame.png"});
}

TEST(CliPasses, PassPixelsOfAmbientAndEmissionOnly) {
    std::string dir = test::scratch_dir();
    std::string scene = test::write_file(dir, "in/plane.toml", ambient_glow_scene());
    fs::create_directories(dir + "/out");
    test::CommandResult r =
        test::run_senca("render " + quote(scene) + " -o " + quote(dir + "/out/p.png") + " --passes --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(files_in(dir + "/out"),
              (std::vector<std::string>{"p-ambient.png", "p-background.png", "p-diffuse.png", "p-emission.png",
                                        "p-reflection.png", "p-specular.png", "p.png"}));
    struct Expected {
        const char* file;
        Rgb8 value;
    };
    // ambient (0.25, 0.125, 0.5), emission (0.25, 0.5, 0.75), colour clamp(0.5, 0.625, 1.25)
    const Expected expected[] = {{"p.png", {128, 159, 255}},
                                 {"p-ambient.png", {64, 32, 128}},
                                 {"p-diffuse.png", {0, 0, 0}},
                                 {"p-specular.png", {0, 0, 0}},
                                 {"p-emission.png", {64, 128, 191}}};
    for (const Expected& e : expected) {
        Image image = read_codes(dir + "/out/" + e.file);
        ASSERT_EQ(image.width, 24) << e.file;
        ASSERT_EQ(image.height, 12) << e.file;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) ASSERT_EQ(code_at(image, x, y), e.value) << e.file << " " << x << "," << y;
    }
}

TEST(CliPasses, ExrPassesAreExactAndUnclamped) {
    std::string dir = test::scratch_dir();
    std::string scene = test::write_file(dir, "plane.toml", ambient_glow_scene());
    test::CommandResult r =
        test::run_senca("render " + quote(scene) + " -o " + quote(dir + "/p.exr") + " --passes --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    struct Expected {
        const char* file;
        Color value;
    };
    const Expected expected[] = {{"p.exr", {0.5f, 0.625f, 1.0f}},
                                 {"p-ambient.exr", {0.25f, 0.125f, 0.5f}},
                                 {"p-diffuse.exr", {0, 0, 0}},
                                 {"p-specular.exr", {0, 0, 0}},
                                 {"p-emission.exr", {0.25f, 0.5f, 0.75f}}};
    for (const Expected& e : expected) {
        Image image = read_image(dir + "/" + e.file, OutputEncoding::Linear);
        ASSERT_EQ(image.width, 24) << e.file;
        ASSERT_EQ(image.height, 12) << e.file;
        const Color& c = image.at(11, 6);
        EXPECT_EQ(c.x, e.value.x) << e.file;
        EXPECT_EQ(c.y, e.value.y) << e.file;
        EXPECT_EQ(c.z, e.value.z) << e.file;
        EXPECT_EQ(differing_pixels(image, Image(24, 12, e.value)), 0) << e.file;
    }
}

// The reproduction: a mirror of an environment, whose reflection and background were in
// the image and in no pass. The six EXR passes add up to the image (fog and clamp are off there)
// to float rounding, by either backend that draws passes.
TEST(CliPasses, TheSixPassesAddUpToTheImageOfAReflectiveScene) {
    const std::string dir = test::scratch_dir();
    for (const char* backend : {"raster", "gl"}) {
        const std::string out = dir + "/er-" + backend + ".exr";
        const std::string args = "render " + quote(scene_path("environment-reflection.toml")) +
                                 " --passes --size 200x75 --quiet --backend " + backend + " -o " + quote(out);
        test::CommandResult r = std::string(backend) == "gl" ? test::run_senca_on_gl(args) : test::run_senca(args);
        if (std::string(backend) == "gl" && r.exit_code != 0 && !std::getenv("CI") &&
            r.output.find("no OpenGL 4.5 context") != std::string::npos)
            continue;  // no GL context here (CI has one)
        ASSERT_EQ(r.exit_code, 0) << r.output;
        const Image image = read_image(out, OutputEncoding::Linear);
        Image sum(image.width, image.height);
        for (const char* pass : {"ambient", "diffuse", "specular", "emission", "reflection", "background"}) {
            const std::string path = dir + "/er-" + backend + "-" + pass + ".exr";
            const Image p = read_image(path, OutputEncoding::Linear);
            ASSERT_EQ(p.pixels.size(), sum.pixels.size()) << path;
            for (size_t i = 0; i < p.pixels.size(); ++i) sum.pixels[i] += p.pixels[i];
        }
        float worst = 0;
        for (size_t i = 0; i < image.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(sum.pixels[i][c] - image.pixels[i][c]) / std::max(1.0f, image.pixels[i][c]));
        EXPECT_LE(worst, 1e-5f) << backend;
    }
}

// ---------------------------------------------------------------------------------------------
// info

namespace {
// The number after "KEY:" on a line of `senca info`'s output, or -1.
long info_count(const std::string& output, const std::string& key) {
    std::smatch m;
    if (!std::regex_search(output, m, std::regex("(^|\n)" + key + ":[ \t]+([0-9]+)"))) return -1;
    return std::stol(m[2]);
}
}  // namespace

TEST(CliInfo, DemoCounts) {
    test::CommandResult r = test::run_senca("info " + quote(scene_path("demo.toml")));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(scene_path("demo.toml"));
    int material_tables = 0, light_tables = 0;
    for (std::string line; std::getline(in, line);) {
        material_tables += line.rfind("[[material]]", 0) == 0;
        light_tables += line.rfind("[[light]]", 0) == 0;
    }
    EXPECT_EQ(material_tables, 6);
    EXPECT_EQ(light_tables, 3);
    EXPECT_EQ(info_count(r.output, "lights"), 3) << r.output;
    EXPECT_EQ(info_count(r.output, "materials"), material_tables) << r.output;
    long triangles = info_count(r.output, "triangles"), vertices = info_count(r.output, "vertices");
    EXPECT_GT(triangles, 10000) << r.output;
    EXPECT_GT(vertices, 3) << r.output;
    // One line per light, with its type, in file order.
    EXPECT_NE(r.output.find("lights:     3\n  spot\n  point\n  directional\n"), std::string::npos) << r.output;
    // The per-material triangle counts add up to the triangle count.
    std::regex per_material("\n  [^\n]*[^ ] +([0-9]+) triangles");
    long sum = 0;
    int materials_listed = 0;
    for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), per_material); it != std::sregex_iterator();
         ++it) {
        sum += std::stol((*it)[1]);
        ++materials_listed;
    }
    EXPECT_EQ(materials_listed, material_tables) << r.output;
    EXPECT_EQ(sum, triangles) << r.output;
    EXPECT_NE(r.output.find("image:      960x540, 4 samples per pixel"), std::string::npos) << r.output;
}

TEST(CliInfo, BunnyHas3674Triangles) {
    test::CommandResult r = test::run_senca("info " + quote(test::bunny_obj()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(info_count(r.output, "triangles"), 3674) << r.output;
    // A bare mesh gets three directional lights and the default material.
    EXPECT_EQ(info_count(r.output, "lights"), 3) << r.output;
    EXPECT_EQ(info_count(r.output, "materials"), 1) << r.output;
    EXPECT_GT(info_count(r.output, "vertices"), 1000) << r.output;
}

TEST(CliInfo, SizesOfPrimitives) {
    std::string dir = test::scratch_dir();
    // A unit cube has 12 triangles, and a plane with 4 divisions 2 * 4^2 = 32; no [[light]].
    std::string scene = test::write_file(dir, "two.toml",
                                         "[[material]]\nname = \"a\"\n[[material]]\nname = \"b\"\n"
                                         "[[object]]\nmesh = \"cube\"\nmaterial = \"b\"\n"
                                         "[[object]]\nmesh = \"plane\"\ndivisions = 4\nmaterial = \"a\"\n");
    test::CommandResult r = test::run_senca("info " + quote(scene));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(info_count(r.output, "triangles"), 44) << r.output;
    EXPECT_EQ(info_count(r.output, "materials"), 2) << r.output;
    EXPECT_EQ(info_count(r.output, "lights"), 0) << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex("\n  a +32 triangles\n"))) << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex("\n  b +12 triangles\n"))) << r.output;
}

// ---------------------------------------------------------------------------------------------
// compare

TEST(CliCompare, ThreePanelsSideBySideThatDiffer) {
    std::string dir = test::scratch_dir();
    std::string out = dir + "/sheet.png";
    test::CommandResult r = test::run_senca("compare " + quote(scene_path("compare.toml")) + " -o " + quote(out) +
                                            " --size 160x120 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"sheet.png"});
    Image sheet = read_codes(out);
    ASSERT_EQ(sheet.width, 480);
    ASSERT_EQ(sheet.height, 120);
    Image flat = crop(sheet, 0, 0, 160, 120), gouraud = crop(sheet, 160, 0, 160, 120),
          phong = crop(sheet, 320, 0, 160, 120);
    EXPECT_GT(distinct_colours(flat), 8);
    // Each pair differs in many pixels beyond the labels (a label is at most ~1/4 of a panel's width
    // and ~1/10 of its height, i.e. a few hundred pixels).
    EXPECT_GT(differing_pixels(flat, gouraud, 2.0f / 255), 500);
    EXPECT_GT(differing_pixels(flat, phong, 2.0f / 255), 500);
    EXPECT_GT(differing_pixels(gouraud, phong, 2.0f / 255), 200);
    // Below the labels too.
    EXPECT_GT(differing_pixels(crop(flat, 0, 30, 160, 90), crop(gouraud, 0, 30, 160, 90), 2.0f / 255), 300);
    EXPECT_GT(differing_pixels(crop(gouraud, 0, 30, 160, 90), crop(phong, 0, 30, 160, 90), 2.0f / 255), 100);
    // The geometry is the same in all three: the background pixels of the bottom row agree.
    Image bg_flat = crop(flat, 0, 119, 160, 1), bg_phong = crop(phong, 0, 119, 160, 1);
    EXPECT_LT(differing_pixels(bg_flat, bg_phong, 2.0f / 255), 20);
}

TEST(CliCompare, PanelsMatchTheRenderOfEachMethodBelowTheLabels) {
    std::string dir = test::scratch_dir();
    std::string scene = quote(scene_path("compare.toml"));
    ASSERT_EQ(test::run_senca("compare " + scene + " -o " + quote(dir + "/sheet.png") + " --size 96x72 --quiet").exit_code, 0);
    Image sheet = read_codes(dir + "/sheet.png");
    ASSERT_EQ(sheet.width, 288);
    ASSERT_EQ(sheet.height, 72);
    const char* methods[3] = {"flat", "gouraud", "phong"};
    for (int i = 0; i < 3; ++i) {
        std::string out = dir + "/" + methods[i] + ".png";
        ASSERT_EQ(test::run_senca("render " + scene + " -o " + quote(out) + " --size 96x72 --quiet --shading " + methods[i])
                      .exit_code,
                  0);
        Image single = read_codes(out);
        // The label sits in the top-left corner; the lower half of the panel is the plain render.
        EXPECT_EQ(differing_pixels(crop(sheet, i * 96, 36, 96, 36), crop(single, 0, 36, 96, 36)), 0) << methods[i];
    }
}

// ---------------------------------------------------------------------------------------------
// --repeat, --threads

TEST(CliRender, RepeatPrintsLoadAndMedianRenderTimes) {
    std::string dir = test::scratch_dir();
    test::CommandResult r = test::run_senca("render " + quote(scene_path("demo.toml")) + " -o " +
                                            quote(dir + "/r.png") + " --size 64x36 --repeat 3 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.output, m, std::regex("(^|\n)load_ms=([0-9]+(\\.[0-9]+)?)\n"))) << r.output;
    EXPECT_GT(std::stod(m[2]), 0.0);
    ASSERT_TRUE(std::regex_search(r.output, m, std::regex("(^|\n)render_ms_median=([0-9]+(\\.[0-9]+)?)\n")))
        << r.output;
    EXPECT_GT(std::stod(m[2]), 0.0);
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"r.png"});
    // The timings go to stderr only: with stderr discarded (run_senca's own 2>&1 then applies to cat),
    // nothing is left.
    test::CommandResult stdout_only = test::run_senca("render " + quote(scene_path("demo.toml")) + " -o " +
                                                      quote(dir + "/r.png") + " --size 64x36 --repeat 3 --quiet 2>/dev/null | cat");
    EXPECT_EQ(stdout_only.exit_code, 0);
    EXPECT_EQ(stdout_only.output, "");
    // Without --repeat nothing is printed.
    test::CommandResult once =
        test::run_senca("render " + quote(scene_path("demo.toml")) + " -o " + quote(dir + "/r.png") + " --size 64x36 --quiet");
    EXPECT_EQ(once.exit_code, 0);
    EXPECT_EQ(once.output, "");
}

TEST(CliRender, ThreadCountDoesNotChangeTheFile) {
    std::string dir = test::scratch_dir();
    std::string args = "render " + quote(scene_path("demo.toml")) + " --size 160x90 --quiet -o ";
    ASSERT_EQ(test::run_senca(args + quote(dir + "/t1.png") + " --threads 1").exit_code, 0);
    ASSERT_EQ(test::run_senca(args + quote(dir + "/t2.png") + " --threads 2").exit_code, 0);
    ASSERT_EQ(test::run_senca(args + quote(dir + "/t0.png") + " --threads 0").exit_code, 0);
    std::string one = read_bytes(dir + "/t1.png"), two = read_bytes(dir + "/t2.png"), all = read_bytes(dir + "/t0.png");
    ASSERT_GT(one.size(), 100u);
    EXPECT_TRUE(one == two) << "--threads 1 and --threads 2 give different files";
    EXPECT_TRUE(one == all) << "--threads 1 and --threads 0 give different files";
}

// ---------------------------------------------------------------------------------------------
// a bare mesh

namespace {
// Renders the bunny at w x h and checks it is framed: it covers a good part of the view, is lit,
// and stays inside it with (almost) only background on the border.
void expect_framed_bunny(int w, int h) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    std::string dir = test::scratch_dir();
    std::string out = dir + "/bunny.png";
    std::string size = std::to_string(w) + "x" + std::to_string(h);
    test::CommandResult r =
        test::run_senca("render " + quote(test::bunny_obj()) + " -o " + quote(out) + " --size " + size + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    Image image = read_codes(out);
    ASSERT_EQ(image.width, w);
    ASSERT_EQ(image.height, h);
    const Rgb8 background{0, 0, 0};  // the default background
    int covered = 0, x_lo = w, x_hi = -1, y_lo = h, y_hi = -1, lit = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Rgb8 c = code_at(image, x, y);
            if (c == background) continue;
            ++covered;
            lit += c.r > 100;
            x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
            y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
        }
    EXPECT_GT(covered, w * h / 20);
    EXPECT_GT(lit, w * h / 200);  // the key light makes some of it bright
    // It fills the view one way (the framing sphere fits the tighter field of view with 10% margin).
    EXPECT_TRUE(x_hi - x_lo > w / 2 || y_hi - y_lo > h / 2) << x_lo << ".." << x_hi << " x " << y_lo << ".." << y_hi;
    int border = 0, border_background = 0;
    for (int x = 0; x < w; ++x)
        for (int y : {0, h - 1}) ++border, border_background += code_at(image, x, y) == background;
    for (int y = 0; y < h; ++y)
        for (int x : {0, w - 1}) ++border, border_background += code_at(image, x, y) == background;
    EXPECT_GE(border_background, border * 95 / 100) << border_background << " of " << border;
    EXPECT_GT(x_lo, 0);
    EXPECT_LT(x_hi, w - 1);
    EXPECT_GT(y_lo, 0);
    EXPECT_LT(y_hi, h - 1);
}
}  // namespace

TEST(CliRender, BareObjIsFramedAndLit) { expect_framed_bunny(200, 200); }

// --size re-frames an automatically placed camera for the new aspect ratio.
TEST(CliRender, BareObjIsFramedAtWideAndTallSizes) {
    expect_framed_bunny(320, 80);
    expect_framed_bunny(60, 240);
}

TEST(CliRender, LoaderWarningsGoToStderrUnlessQuiet) {
    std::string in = test::scratch_dir(), out = test::scratch_dir();
    std::string obj = test::write_file(in, "tri.obj",
                                       "mtllib nothere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
    test::CommandResult loud = test::run_senca("render " + quote(obj) + " -o " + quote(out + "/t.png") + " --size 16x16");
    EXPECT_EQ(loud.exit_code, 0) << loud.output;
    EXPECT_EQ(loud.output.rfind("senca: warning: " + obj + ": ", 0), 0u) << loud.output;
    EXPECT_NE(loud.output.find("nothere.mtl"), std::string::npos) << loud.output;
    std::istringstream lines(loud.output);
    for (std::string line; std::getline(lines, line);)
        EXPECT_EQ(line.rfind("senca: warning: ", 0), 0u) << line;
    test::CommandResult quiet =
        test::run_senca("render " + quote(obj) + " -o " + quote(out + "/t.png") + " --size 16x16 --quiet");
    EXPECT_EQ(quiet.exit_code, 0);
    EXPECT_EQ(quiet.output, "");
    EXPECT_EQ(files_in(out), std::vector<std::string>{"t.png"});
}

// ---------------------------------------------------------------------------------------------
// --shading, --specular, --samples

TEST(CliRender, ShadingAndSpecularFlagsChangeTheImage) {
    std::string dir = test::scratch_dir();
    std::string args = "render " + quote(scene_path("compare.toml")) + " --size 160x120 --quiet ";
    std::vector<std::pair<std::string, std::string>> runs = {
        {"flat", "--shading flat"}, {"gouraud", "--shading gouraud"}, {"phong", "--shading phong"},
        {"default", ""}, {"blinn", "--specular blinn"}, {"phong-spec", "--specular phong"}};
    for (const auto& [name, flags] : runs)
        ASSERT_EQ(test::run_senca(args + flags + " -o " + quote(dir + "/" + name + ".png")).exit_code, 0) << flags;
    auto load = [&](const std::string& name) { return read_codes(dir + "/" + name + ".png"); };
    Image flat = load("flat"), gouraud = load("gouraud"), phong = load("phong");
    EXPECT_GT(differing_pixels(flat, gouraud, 2.0f / 255), 500);
    EXPECT_GT(differing_pixels(flat, phong, 2.0f / 255), 500);
    EXPECT_GT(differing_pixels(gouraud, phong, 2.0f / 255), 200);
    // compare.toml's own method is Phong (the default) with the Phong specular term.
    EXPECT_EQ(differing_pixels(load("default"), phong), 0);
    EXPECT_EQ(differing_pixels(load("default"), load("phong-spec")), 0);
    // Blinn's highlight is wider than Phong's for the same shininess.
    Image blinn = load("blinn");
    EXPECT_GT(differing_pixels(blinn, phong, 2.0f / 255), 100);
    double sum_blinn = 0, sum_phong = 0;
    for (size_t i = 0; i < blinn.pixels.size(); ++i) {
        sum_blinn += blinn.pixels[i].x + blinn.pixels[i].y + blinn.pixels[i].z;
        sum_phong += phong.pixels[i].x + phong.pixels[i].y + phong.pixels[i].z;
    }
    EXPECT_GT(sum_blinn, sum_phong);
}

TEST(CliRender, SupersamplingChangesEdgesNotInteriors) {
    std::string dir = test::scratch_dir();
    std::string scene = test::write_file(dir, "sphere.toml", sphere_scene(96));
    std::string args = "render " + quote(scene) + " --quiet ";
    ASSERT_EQ(test::run_senca(args + "--samples 1 -o " + quote(dir + "/s1.png")).exit_code, 0);
    ASSERT_EQ(test::run_senca(args + "--samples 4 -o " + quote(dir + "/s4.png")).exit_code, 0);
    ASSERT_EQ(test::run_senca(args + "-o " + quote(dir + "/default.png")).exit_code, 0);
    Image one = read_codes(dir + "/s1.png"), four = read_codes(dir + "/s4.png");
    ASSERT_EQ(one.width, 96);
    ASSERT_EQ(four.width, 96);
    EXPECT_EQ(differing_pixels(one, read_codes(dir + "/default.png")), 0) << "the scene says samples = 1";
    auto covered = [&](int x, int y) { return code_at(one, x, y) != Rgb8{0, 0, 0}; };
    auto difference = [&](int x, int y) {
        const Color &p = one.at(x, y), &q = four.at(x, y);
        return std::max({std::fabs(p.x - q.x), std::fabs(p.y - q.y), std::fabs(p.z - q.z)});
    };
    // Boundary pixels: covered with an uncovered 4-neighbour or the reverse (at one sample per pixel).
    auto boundary = [&](int x, int y) {
        bool c = covered(x, y);
        return c != covered(x + 1, y) || c != covered(x - 1, y) || c != covered(x, y + 1) || c != covered(x, y - 1);
    };
    int edge = 0, edge_changed = 0, interior = 0, interior_changed = 0, changed = 0, changed_near_edge = 0;
    float interior_max = 0;
    for (int y = 2; y < 94; ++y)
        for (int x = 2; x < 94; ++x) {
            bool all_in = true, near_edge = false;
            for (int dy = -2; dy <= 2; ++dy)
                for (int dx = -2; dx <= 2; ++dx) {
                    all_in = all_in && covered(x + dx, y + dy);
                    if (std::abs(dx) <= 1 && std::abs(dy) <= 1) near_edge = near_edge || boundary(x + dx, y + dy);
                }
            float d = difference(x, y);
            if (d > 2.0f / 255) {
                ++changed;
                changed_near_edge += near_edge;
            }
            if (boundary(x, y)) {
                ++edge;
                edge_changed += d > 4.0f / 255;
            } else if (all_in) {
                ++interior;
                interior_changed += d > 2.0f / 255;
                interior_max = std::max(interior_max, d);
            }
        }
    ASSERT_GT(edge, 100);
    ASSERT_GT(interior, 1000);
    // Many silhouette pixels become partial coverage (a pixel whose four samples agree does not
    // change, so not all of them) ...
    EXPECT_GT(edge_changed, edge / 4) << edge_changed << " of " << edge;
    EXPECT_GT(changed, 100);
    // ... every pixel that changes is next to the silhouette ...
    EXPECT_EQ(changed_near_edge, changed);
    // ... and the smooth inside barely moves.
    EXPECT_EQ(interior_changed, 0) << interior_changed << " of " << interior << ", max " << interior_max * 255;
    EXPECT_LE(interior_max, 2.0f / 255);
}

// ---------------------------------------------------------------------------------------------
// --exposure and --tone-map

namespace {

int count_lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

// A linear-encoded glow of emission (0.25, 0.5, 0.75): the PNG holds round(255 x mapped value).
std::string linear_glow(const std::string& dir) { return test::write_file(dir, "glow.toml", glow_scene("linear")); }

}  // namespace

TEST(CliToneMap, ExposureAndOperatorChangeThe8BitValues) {
    std::string dir = test::scratch_dir();
    std::string scene = quote(linear_glow(dir));
    // +1 EV: (0.5, 1, 1.5), clamped: codes 128, 255, 255.
    ASSERT_EQ(test::run_senca("render " + scene + " -o " + quote(dir + "/ev.png") + " --exposure 1 --quiet").exit_code, 0);
    EXPECT_EQ(code_at(read_codes(dir + "/ev.png"), 5, 5), (Rgb8{128, 255, 255}));
    // +2 EV then Reinhard: (1, 2, 3), L = 0.2126 + 1.4304 + 0.2166 = 1.8596, scaled by 1 / 2.8596:
    // (0.3497, 0.6994, 1.0491 -> 1): codes 89, 178, 255.
    test::CommandResult r =
        test::run_senca("render " + scene + " -o " + quote(dir + "/r.png") + " --exposure 2 --tone-map reinhard --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(code_at(read_codes(dir + "/r.png"), 5, 5), (Rgb8{89, 178, 255}));
    // The scene's [output] keys do the same, and the command line overrides them.
    std::string keyed = glow_scene("linear");
    keyed.insert(keyed.find("samples = 1\n"), "exposure = 2\ntone_map = \"reinhard\"\n");
    std::string keyed_scene = quote(test::write_file(dir, "keyed.toml", keyed));
    ASSERT_EQ(test::run_senca("render " + keyed_scene + " -o " + quote(dir + "/k.png") + " --quiet").exit_code, 0);
    EXPECT_EQ(code_at(read_codes(dir + "/k.png"), 5, 5), (Rgb8{89, 178, 255}));
    ASSERT_EQ(test::run_senca("render " + keyed_scene + " -o " + quote(dir + "/k0.png") +
                              " --exposure 0 --tone-map clamp --quiet")
                  .exit_code,
              0);
    EXPECT_EQ(code_at(read_codes(dir + "/k0.png"), 5, 5), (Rgb8{64, 128, 191}));
}

TEST(CliToneMap, ClampAtZeroExposureIsTheDefaultByteForByte) {
    std::string dir = test::scratch_dir();
    std::string scene = quote(scene_path("demo.toml"));
    ASSERT_EQ(test::run_senca("render " + scene + " -o " + quote(dir + "/a.png") + " --size 96x54 --quiet").exit_code, 0);
    ASSERT_EQ(test::run_senca("render " + scene + " -o " + quote(dir + "/b.png") +
                              " --size 96x54 --quiet --tone-map clamp --exposure 0")
                  .exit_code,
              0);
    EXPECT_EQ(read_bytes(dir + "/a.png"), read_bytes(dir + "/b.png"));
}

TEST(CliToneMap, ExrIsUnaffected) {
    std::string dir = test::scratch_dir();
    std::string scene = quote(test::write_file(dir, "glow.toml", glow_scene("srgb")));
    ASSERT_EQ(test::run_senca("render " + scene + " -o " + quote(dir + "/plain.exr") + " --quiet").exit_code, 0);
    test::CommandResult r = test::run_senca("render " + scene + " -o " + quote(dir + "/mapped.exr") +
                                            " --exposure 3 --tone-map aces --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    Image plain = read_image(dir + "/plain.exr", OutputEncoding::Linear);
    Image mapped = read_image(dir + "/mapped.exr", OutputEncoding::Linear);
    EXPECT_EQ(differing_pixels(plain, mapped), 0);
    EXPECT_EQ(mapped.at(3, 3).z, 0.75f);  // the linear emission, not 2^3 x 0.75 mapped
}

TEST(CliToneMap, UnknownNameFailsWithOneLineAndASuggestion) {
    std::string dir = test::scratch_dir();
    test::CommandResult r = test::run_senca("render " + quote(scene_path("demo.toml")) + " -o " +
                                            quote(dir + "/x.png") + " --tone-map reinhart --quiet");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(count_lines(r.output), 1) << r.output;
    EXPECT_NE(r.output.find("did you mean 'reinhard'?"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("clamp, reinhard, reinhard-white, aces, filmic"), std::string::npos) << r.output;
    EXPECT_TRUE(files_in(dir).empty());
    r = test::run_senca("compare " + quote(scene_path("demo.toml")) + " -o " + quote(dir + "/x.png") +
                        " --tone-map ACES --quiet");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("did you mean 'aces'?"), std::string::npos) << r.output;
}

// ---------------------------------------------------------------------------------------------
// --time

namespace {

std::string cornell_trace(const std::string& out, const std::string& extra) {
    return "render " + quote(scene_path("cornell-box.toml")) + " -o " + quote(out) +
           " --backend trace --size 24x24 --max-depth 4 --threads 2 --quiet " + extra;
}

}  // namespace

TEST(CliTime, RendersWithinTheBudgetAndReportsTheSamples) {
    std::string dir = test::scratch_dir();
    const auto start = std::chrono::steady_clock::now();
    test::CommandResult r = test::run_senca(cornell_trace(dir + "/t.exr", "--time 1.5"));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.output, m, std::regex("--time 1.5: ([0-9]+) samples per pixel in ([0-9.]+) s")))
        << r.output;
    const int spp = std::stoi(m[1]);
    const double reported = std::stod(m[2]);
    // A 24x24 Cornell box traces thousands of samples per pixel a second even under the
    // sanitizers; the doubling passes reach well past 8.
    EXPECT_GT(spp, 8) << r.output;
    // The budget is kept: the last pass is predicted to end by 1.5 s, so the overrun is that
    // prediction's error. A pass adds at most the samples done so far, so it is predicted to
    // take at most half the budget: even if the machine's load halved the rate during it, it
    // would end by 1.5 x 1.5 = 2.25 s. And the budget is mostly used: the passes stop when the
    // next would not fit, and the next may be as large as all before it.
    EXPECT_LE(reported, 2.25) << r.output;
    EXPECT_GE(reported, 0.75) << "the budget should be mostly used: " << r.output;
    EXPECT_LT(seconds, 5.0);
    ImageMetadata metadata;
    Image image = read_image(dir + "/t.exr", OutputEncoding::Linear, &metadata);
    EXPECT_EQ(image.width, 24);
    EXPECT_EQ(metadata.ints["senca.samples"], spp);
    EXPECT_EQ(metadata.strings["senca.sampleRange"], "0:" + std::to_string(spp));
    // The image is the --spp render of the same count, bit for bit: every sample keeps its
    // Sobol' index and is added to the same per-pixel sum in the same order.
    ASSERT_EQ(test::run_senca(cornell_trace(dir + "/s.exr", "--spp " + std::to_string(spp))).exit_code, 0);
    Image same = read_image(dir + "/s.exr", OutputEncoding::Linear);
    EXPECT_EQ(differing_pixels(image, same), 0);
    // And a PNG works too (no metadata there).
    r = test::run_senca(cornell_trace(dir + "/t.png", "--time 0.2"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(read_codes(dir + "/t.png").width, 24);
}

TEST(CliTime, ConflictingFlagsFailWithOneLine) {
    std::string dir = test::scratch_dir();
    for (const std::string bad : {"--time 1 --spp 16", "--time 1 --sample-range 0:4", "--time 0", "--time x"}) {
        test::CommandResult r = test::run_senca(cornell_trace(dir + "/x.exr", bad));
        EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
        EXPECT_EQ(count_lines(r.output), 1) << bad << ": " << r.output;
    }
    test::CommandResult r = test::run_senca(cornell_trace(dir + "/x.exr", "--time 1 --spp 16"));
    EXPECT_NE(r.output.find("--time and --spp exclude each other"), std::string::npos) << r.output;
    r = test::run_senca("render " + quote(scene_path("demo.toml")) + " -o " + quote(dir + "/x.png") + " --time 1");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("--backend trace"), std::string::npos) << r.output;
    EXPECT_TRUE(files_in(dir).empty());
}

// ---------------------------------------------------------------------------------------------
// compare --backends

TEST(CliCompare, BackendsSideBySideMatchTheirOwnRenders) {
    std::string dir = test::scratch_dir();
    std::string scene = quote(scene_path("cornell-box.toml"));
    const std::string trace_flags = " --spp 4 --max-depth 2 --seed 3 --threads 2";
    test::CommandResult r = test::run_senca("compare --backends raster,trace " + scene + " -o " +
                                            quote(dir + "/sheet.png") + " --size 64x48 --quiet" + trace_flags);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    Image sheet = read_codes(dir + "/sheet.png");
    ASSERT_EQ(sheet.width, 128);
    ASSERT_EQ(sheet.height, 48);
    ASSERT_EQ(test::run_senca("render " + scene + " -o " + quote(dir + "/raster.png") + " --size 64x48 --quiet").exit_code,
              0);
    ASSERT_EQ(test::run_senca("render " + scene + " -o " + quote(dir + "/trace.png") +
                              " --size 64x48 --quiet --backend trace" + trace_flags)
                  .exit_code,
              0);
    // Below the labels (top-left corner, under a third of the height) each panel is its backend's render.
    EXPECT_EQ(differing_pixels(crop(sheet, 0, 24, 64, 24), crop(read_codes(dir + "/raster.png"), 0, 24, 64, 24)), 0);
    EXPECT_EQ(differing_pixels(crop(sheet, 64, 24, 64, 24), crop(read_codes(dir + "/trace.png"), 0, 24, 64, 24)), 0);
    // The two backends differ: the raster Cornell box is unlit but for the emissive ceiling.
    EXPECT_GT(differing_pixels(crop(sheet, 0, 24, 64, 24), crop(sheet, 64, 24, 64, 24), 4.0f / 255), 500);
    // The labels are there: the top-left corners differ from the plain renders.
    // (The text is 12 pixels tall from (4, 4); white letters over a dark band.)
    EXPECT_GT(differing_pixels(crop(sheet, 0, 0, 48, 20), crop(read_codes(dir + "/raster.png"), 0, 0, 48, 20)), 20);
    EXPECT_GT(differing_pixels(crop(sheet, 64, 0, 48, 20), crop(read_codes(dir + "/trace.png"), 0, 0, 48, 20)), 20);
    // Without --backends compare is the three shading methods, as before.
    ASSERT_EQ(test::run_senca("compare " + scene + " -o " + quote(dir + "/methods.png") + " --size 64x48 --quiet").exit_code,
              0);
    EXPECT_EQ(read_codes(dir + "/methods.png").width, 192);
}

TEST(CliCompare, BadBackendsListFailsWithOneLine) {
    std::string dir = test::scratch_dir();
    for (const std::string bad : {"raster,path", "trace,trace", "raster,", ""}) {
        test::CommandResult r = test::run_senca("compare " + quote(scene_path("cornell-box.toml")) + " -o " +
                                                quote(dir + "/x.png") + " --quiet --backends '" + bad + "'");
        EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
        EXPECT_EQ(count_lines(r.output), 1) << bad << ": " << r.output;
    }
    EXPECT_TRUE(files_in(dir).empty());
}

TEST(CliTime, ProgressBarStaysOffStderrWhenItIsNotATerminal) {
    // Over a second of tracing without --quiet: stderr is a pipe here, so only the count line.
    std::string dir = test::scratch_dir();
    test::CommandResult r = test::run_senca("render " + quote(scene_path("cornell-box.toml")) + " -o " +
                                            quote(dir + "/t.png") + " --backend trace --size 24x24 --time 1.2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output.find("paths/s"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find('\r'), std::string::npos) << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << r.output;
}
