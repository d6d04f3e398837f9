// Texture nodes from TOML: composition, evaluation against the hand-composed functions,
// shared image loading, every error path with its line, and `senca texture`.
#include "texture/node_parser.h"

#include <gtest/gtest.h>

#include <toml++/toml.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/image_file.h"
#include "test_support.h"

using namespace senca;

namespace {

// Parses `diffuse` of a TOML text standing for FILE (its folder: relative image paths).
TextureNodePtr parse(const std::string& text, TextureCache& cache, const std::string& file = "scene.toml") {
    const toml::table root = toml::parse(text, std::string_view(file));
    const toml::node* node = root.get("diffuse");
    if (!node) throw std::logic_error("no diffuse in test text");
    const TextureParseContext context{file, std::filesystem::path(file).parent_path(), &cache};
    return parse_texture_node(*node, "'diffuse'", context);
}

// The one-line message of the InputError the text raises, or "" when it parses.
std::string error_of(const std::string& text) {
    TextureCache cache;
    try {
        parse(text, cache);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

ShadingPoint shading_point(Vec2 uv, Vec3 object, float footprint) {
    ShadingPoint p;
    p.lookup = {uv, {footprint, 0.0f}, {0.0f, footprint}};
    p.object_position = object;
    p.object_footprint = footprint;
    return p;
}

void expect_color_near(const Color& a, const Color& b, float tolerance) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(a.z, b.z, tolerance);
}

}  // namespace

TEST(TextureNodes, NestedNodesEvaluateAsComposedByHand) {
    TextureCache cache;
    const TextureNodePtr node = parse(
        R"(diffuse = { texture = "checker", scale = 8, a = [0.9, 0.9, 0.9], b = { texture = "marble", scale = 4 } })",
        cache);
    const Color a(0.9f), marble_a(0.92f, 0.9f, 0.86f), marble_b(0.2f, 0.2f, 0.25f);  // marble's default colours
    for (const ShadingPoint& p : {shading_point({0.1f, 0.2f}, {0.1f, 0.2f, 0}, 0.0f),
                                  shading_point({0.13f, 0.63f}, {0.13f, 0.63f, 0}, 0.01f),
                                  shading_point({0.49f, 0.51f}, {0.3f, -0.7f, 2}, 0.03f)}) {
        const Vec2 fw = footprint_width(p.lookup);
        const float t = checker_pattern({p.lookup.uv.x * 8, p.lookup.uv.y * 8}, {fw.x * 8, fw.y * 8});
        const Color marble = lerp(marble_a, marble_b, marble_pattern(p.object_position * 4.0f, {}, 4 * p.object_footprint));
        const Color expected = t <= 0 ? a : t >= 1 ? marble : lerp(a, marble, t);
        // The same float operations in the same order: equal but for fused multiply-adds, 1e-6.
        expect_color_near(node->evaluate(p), expected, 1e-6f);
    }
}

// docs/textures.md's nested.png and mix.png once showed marble swirling as if bent by an
// amount of about 2 where the same keys give straight, softly bent veins (the default amount
// 0.5, as marble.png alone shows): the pictures were old, not the evaluation. A node nested in
// a checker or a mix reads its own keys with the defaults, and is evaluated at the very point,
// footprint and all, that it is evaluated at alone.
TEST(TextureNodes, ANestedNodeIsTheSameNodeAlone) {
    TextureCache cache;
    const TextureNodePtr alone = parse(R"(diffuse = { texture = "marble", scale = 4 })", cache);
    const TextureNodePtr in_checker = parse(
        R"(diffuse = { texture = "checker", scale = 8, a = [0.9, 0.9, 0.9], b = { texture = "marble", scale = 4 } })",
        cache);
    const TextureNodePtr in_mix = parse(R"(diffuse = { texture = "mix", a = 0, b = { texture = "marble", scale = 4 }, factor = 1 })", cache);
    const SolidParameters nested = std::get<SolidParameters>(in_checker->description().inputs[1].node->description().parameters);
    EXPECT_EQ(nested.marble.amount, 0.5f);
    EXPECT_EQ(nested.marble.frequency, 1.0f);
    EXPECT_EQ(nested.marble.octaves.octaves, 5);
    EXPECT_EQ(nested.transform.scale, Vec3(4.0f));
    int dark = 0;
    for (int i = 0; i < 400; ++i) {
        const float u = (float(i % 20) + 0.37f) / 20.0f, v = (float(i / 20) + 0.61f) / 20.0f;
        for (float footprint : {0.0f, 1.0f / 256.0f}) {
            const ShadingPoint p = shading_point({u, v}, {u, v, 0.0f}, footprint);
            const Color marble = alone->evaluate(p);
            EXPECT_EQ(in_mix->evaluate(p), marble) << u << " " << v;
            // A dark square of the checker, away from its edges: its weight is 1 and it is the marble.
            const float su = u * 8 - std::floor(u * 8), sv = v * 8 - std::floor(v * 8);
            if ((int(std::floor(u * 8)) + int(std::floor(v * 8))) % 2 == 1 && su > 0.1f && su < 0.9f && sv > 0.1f &&
                sv < 0.9f) {
                EXPECT_EQ(in_checker->evaluate(p), marble) << u << " " << v;
                ++dark;
            }
        }
    }
    EXPECT_GT(dark, 100);
    // The veins: t = 1/2 + 1/2 sin(2 pi (x' + 0.5 turbulence(p'))) at p' = 4 p, by hand.
    const Vec3 q(0.3f * 4, 0.7f * 4, 0.0f);
    const float t = 0.5f + 0.5f * std::sin(2.0f * kPi * (q.x + 0.5f * turbulence(q, {5, 2.0f, 0.5f}, 0.0f)));
    expect_color_near(alone->evaluate(shading_point({0.3f, 0.7f}, {0.3f, 0.7f, 0.0f}, 0.0f)),
                      lerp(Color(0.92f, 0.9f, 0.86f), Color(0.2f, 0.2f, 0.25f), t), 1e-6f);
}

TEST(TextureNodes, ConstantsMixScaleAndRamp) {
    TextureCache cache;
    const ShadingPoint p = shading_point({0.3f, 0.3f}, {0.3f, 0.3f, 0}, 0.0f);
    EXPECT_EQ(parse("diffuse = 0.25", cache)->constant_value(), Color(0.25f));
    EXPECT_EQ(parse("diffuse = [0.1, 0.2, 0.3]", cache)->evaluate(p), Color(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(parse(R"(diffuse = { texture = "constant", value = [1, 2, 3] })", cache)->evaluate(p), Color(1, 2, 3));
    // mix: a + (b - a) factor.
    expect_color_near(parse(R"(diffuse = { texture = "mix", a = [1, 0, 0], b = [0, 0, 1], factor = 0.25 })", cache)->evaluate(p),
                      {0.75f, 0.0f, 0.25f}, 1e-7f);
    // scale: channel products; the checker is 0 (its a) in square (0, 0) and 1 (b) in square (1, 0).
    const TextureNodePtr scaled =
        parse(R"(diffuse = { texture = "scale", a = [0.5, 1, 2], b = { texture = "checker", scale = 2, a = 0.5, b = 4 } })", cache);
    EXPECT_EQ(scaled->evaluate(shading_point({0.25f, 0.25f}, {}, 0)), Color(0.25f, 0.5f, 1.0f));
    EXPECT_EQ(scaled->evaluate(shading_point({0.75f, 0.25f}, {}, 0)), Color(2.0f, 4.0f, 8.0f));
    // ramp: linear between stops, the end colours outside.
    const std::string ramp =
        R"(texture = "ramp", stops = [{ at = 0, color = [0, 0, 0] }, { at = 0.5, color = [1, 0, 0] }, { at = 1, color = [1, 1, 1] }])";
    expect_color_near(parse("diffuse = { input = 0.25, " + ramp + " }", cache)->evaluate(p), {0.5f, 0, 0}, 1e-7f);
    expect_color_near(parse("diffuse = { input = 0.75, " + ramp + " }", cache)->evaluate(p), {1, 0.5f, 0.5f}, 1e-7f);
    expect_color_near(parse("diffuse = { input = -3, " + ramp + " }", cache)->evaluate(p), {0, 0, 0}, 0);
    expect_color_near(parse("diffuse = { input = 7, " + ramp + " }", cache)->evaluate(p), {1, 1, 1}, 0);
    // A colour input is read as the mean of its channels: [0.2, 0.3, 0.4] -> 0.3 -> 0.6 of red.
    expect_color_near(parse("diffuse = { input = [0.2, 0.3, 0.4], " + ramp + " }", cache)->evaluate(p), {0.6f, 0, 0}, 1e-6f);
    // A noise input: the ramp of t = 1/2 + 1/2 noise(p * 3).
    const TextureNodePtr noisy = parse(R"(diffuse = { input = { texture = "noise", scale = 3 }, )" + ramp + " }", cache);
    const ShadingPoint q = shading_point({0, 0}, {0.37f, 0.81f, 0.05f}, 0.0f);
    const float t = 0.5f + 0.5f * perlin_noise(q.object_position * 3.0f);
    const Color expected = t < 0.5f ? lerp(Color(0), Color(1, 0, 0), t / 0.5f) : lerp(Color(1, 0, 0), Color(1), (t - 0.5f) / 0.5f);
    expect_color_near(noisy->evaluate(q), expected, 1e-5f);
}

TEST(TextureNodes, ImagesAreLoadedOnceAndRelativeToTheSceneFile) {
    const std::string dir = test::scratch_dir();
    Image image(2, 2);
    image.at(0, 0) = Color(1, 0, 0);  // top left
    image.at(1, 0) = Color(0, 1, 0);
    image.at(0, 1) = Color(0, 0, 1);  // bottom left
    image.at(1, 1) = Color(1, 1, 1);
    write_image(dir + "/tiles.png", image, OutputEncoding::Linear);
    const std::string scene = dir + "/scene.toml";
    TextureCache cache;
    const TextureNodePtr a = parse(R"(diffuse = { texture = "image", file = "tiles.png", filter = "nearest" })", cache, scene);
    const TextureNodePtr b = parse(R"(diffuse = { texture = "image", file = "./tiles.png", wrap = "clamp" })", cache, scene);
    EXPECT_EQ(cache.size(), 1u);  // the same file, the same colour space: one pyramid
    parse(R"(diffuse = { texture = "image", file = "tiles.png", color_space = "linear" })", cache, scene);
    EXPECT_EQ(cache.size(), 2u);
    // v up: (0.25, 0.25) is the bottom-left texel; flip_v makes it the top left. sRGB decoding
    // of codes 0 and 255 is exact.
    EXPECT_EQ(a->evaluate(shading_point({0.25f, 0.25f}, {}, 0)), Color(0, 0, 1));
    EXPECT_EQ(a->evaluate(shading_point({0.75f, 0.75f}, {}, 0)), Color(0, 1, 0));
    const TextureNodePtr flipped =
        parse(R"(diffuse = { texture = "image", file = "tiles.png", filter = "nearest", flip_v = true })", cache, scene);
    EXPECT_EQ(flipped->evaluate(shading_point({0.25f, 0.25f}, {}, 0)), Color(1, 0, 0));
    // uv scale and offset: uv' = (0.1, 0.3) * 2 + (0.5, 0) = (0.7, 0.6), the top-right texel.
    const TextureNodePtr tiled = parse(
        R"(diffuse = { texture = "image", file = "tiles.png", filter = "nearest", scale = 2, offset = [0.5, 0] })", cache, scene);
    EXPECT_EQ(tiled->evaluate(shading_point({0.1f, 0.3f}, {}, 0)), Color(0, 1, 0));
    // rotation = 90 (degrees, counter-clockwise): uv' = (-v, u); (0.25, 0.25) -> (-0.25, 0.25),
    // repeated to (0.75, 0.25), the bottom-right texel; (0.75, 0.25) -> (0.75, 0.75), top right.
    const TextureNodePtr turned = parse(
        R"(diffuse = { texture = "image", file = "tiles.png", filter = "nearest", rotation = 90 })", cache, scene);
    EXPECT_EQ(turned->evaluate(shading_point({0.25f, 0.25f}, {}, 0)), Color(1, 1, 1));
    EXPECT_EQ(turned->evaluate(shading_point({0.75f, 0.25f}, {}, 0)), Color(0, 1, 0));
    // Trilinear without a footprint at a texel centre is that texel.
    EXPECT_EQ(b->evaluate(shading_point({0.25f, 0.25f}, {}, 0)), Color(0, 0, 1));
}

namespace {

// A w x h texture whose texel (i, row j from the top) holds 10 j + i in red.
ImageTexture index_texture(int w, int h, TextureFilter filter) {
    Image image(w, h);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) image.at(i, j) = Color(float(10 * j + i), float(i), float(j));
    ImageSampler sampler;
    sampler.filter = filter;
    return ImageTexture(std::make_shared<const MipPyramid>(image), sampler);
}

// The red value of the texel that holds uv under nearest filtering and repeat (v up, rows down).
float index_texel(Vec2 uv, int w, int h) {
    const auto wrap = [](float c) { return c - std::floor(c); };
    const int i = int(std::floor(wrap(uv.x) * float(w))), j = int(std::floor((1.0f - wrap(uv.y)) * float(h)));
    return float(10 * j + i);
}

}  // namespace

TEST(TextureNodes, RotatedImagesReadTheTexelsOfTheMatrix) {
    // uv' = T(offset) R(rotation) S(scale) uv with R counter-clockwise in v-up uv space:
    // rotation 90, scale 0.5, offset (1, 0) give uv' = (1 - v / 2, u / 2).
    UvTransform quarter;
    quarter.scale = {0.5f, 0.5f};
    quarter.offset = {1.0f, 0.0f};
    quarter.rotation_degrees = 90.0f;
    const ImageNode turned(index_texture(4, 4, TextureFilter::Nearest), quarter);
    // (0.3, 0.1) -> (0.95, 0.15): column 3, row from the top floor(0.85 * 4) = 3: 33.
    EXPECT_EQ(turned.evaluate(shading_point({0.3f, 0.1f}, {}, 0)).x, 33.0f);
    // (0.9, 0.6) -> (0.7, 0.45): column 2, row floor(0.55 * 4) = 2: 22.
    EXPECT_EQ(turned.evaluate(shading_point({0.9f, 0.6f}, {}, 0)).x, 22.0f);
    // (0.2, 0.9) -> (0.55, 0.1): column 2, row 3: 32.
    EXPECT_EQ(turned.evaluate(shading_point({0.2f, 0.9f}, {}, 0)).x, 32.0f);
    // 30 degrees about the origin on 8 x 8 texels: u' = u cos 30 - v sin 30, v' = u sin 30 + v cos 30,
    // at points whose uv' stays over 0.01 texel from a texel edge.
    UvTransform thirty;
    thirty.rotation_degrees = 30.0f;
    const ImageNode tilted(index_texture(8, 8, TextureFilter::Nearest), thirty);
    const float c = std::sqrt(3.0f) / 2, s = 0.5f;
    for (Vec2 uv : {Vec2{0.5f, 0.2f}, Vec2{0.8f, 0.7f}, Vec2{0.15f, 0.9f}}) {
        const Vec2 expected{uv.x * c - uv.y * s, uv.x * s + uv.y * c};
        EXPECT_EQ(tilted.evaluate(shading_point(uv, {}, 0)).x, index_texel(expected, 8, 8)) << uv.x << "," << uv.y;
    }
    // By hand: (0.5, 0.2) -> (0.333, 0.423), column floor(2.66) = 2, row floor(0.577 * 8) = 4: 42.
    EXPECT_EQ(tilted.evaluate(shading_point({0.5f, 0.2f}, {}, 0)).x, 42.0f);
}

TEST(TextureNodes, RotatedImagesKeepTheMipLevelOfAnIsotropicFootprint) {
    // A footprint of 1/16 in uv on a 16 x 16 image through scale 2: 2 texels per pixel, level 1,
    // whatever the rotation, since the derivatives go through the same rotation.
    const ImageTexture texture = index_texture(16, 16, TextureFilter::Trilinear);
    UvTransform plain;
    plain.scale = {2.0f, 2.0f};
    const ShadingPoint p = shading_point({0.31f, 0.42f}, {}, 1.0f / 16);
    const float unrotated = texture.level_of_detail(plain.affine().apply(p.lookup));
    EXPECT_FLOAT_EQ(unrotated, 1.0f);
    for (float degrees : {30.0f, 45.0f, 90.0f, 200.0f}) {
        UvTransform rotated = plain;
        rotated.rotation_degrees = degrees;
        const TextureLookup l = rotated.affine().apply(p.lookup);
        // cos and sin round to ~1e-7 relative: the lengths, and log2 of them, move by as much.
        EXPECT_NEAR(texture.level_of_detail(l), unrotated, 1e-6f) << degrees;
        // The node samples level 1 at the rotated uv' (by hand: 2 R uv).
        const double r = degrees * M_PI / 180;
        const Vec2 uv{float(2 * (0.31 * std::cos(r) - 0.42 * std::sin(r))), float(2 * (0.31 * std::sin(r) + 0.42 * std::cos(r)))};
        EXPECT_NEAR(l.uv.x, uv.x, 1e-6f);
        EXPECT_NEAR(l.uv.y, uv.y, 1e-6f);
        // uv' agrees to 1e-6 and red changes by at most 160 per unit of uv (10 per row of 16
        // rows): 2e-4; a level off by 1e-6 blends in 1e-6 of another level (values under 160):
        // 2e-4 more. Hence 1e-3.
        EXPECT_NEAR(ImageNode(texture, rotated).evaluate(p).x, texture.sample_level(uv, 1.0f).x, 1e-3f) << degrees;
    }
}

TEST(TextureNodes, RotatedPatternsAreFilteredOverTheRotatedFootprint) {
    // A checker of scale 8 turned by 45 degrees: the weight at uv' = 8 R uv, its box filter over
    // the footprint of the derivatives turned and scaled alike (R = [cos -sin; sin cos]).
    TextureCache cache;
    const TextureNodePtr node = parse(R"(diffuse = { texture = "checker", scale = 8, rotation = 45 })", cache);
    const double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4);
    const auto turned = [&](Vec2 d) { return Vec2{float(8 * (c * d.x - s * d.y)), float(8 * (s * d.x + c * d.y))}; };
    for (const ShadingPoint& p : {shading_point({0.1f, 0.2f}, {}, 0.0f), shading_point({0.13f, 0.63f}, {}, 0.01f),
                                  shading_point({0.49f, 0.51f}, {}, 0.03f)}) {
        const TextureLookup l{turned(p.lookup.uv), turned(p.lookup.duv_dx), turned(p.lookup.duv_dy)};
        const float t = checker_pattern(l.uv, footprint_width(l));
        // uv' in float from float or double cos and sin: within 1e-6 of 8, and the filtered
        // weight moves by at most 1e-6 / footprint (>= 0.08 here) or jumps at an edge of the
        // point-sampled square, which these points are over 0.01 away from.
        EXPECT_NEAR(node->evaluate(p).x, t, 1e-4f) << p.lookup.uv.x << "," << p.lookup.uv.y;
    }
    // (0.1, 0.2) -> 8 R uv = (-0.566, 1.697): square (-1, 1), b (1) for scale 8 unturned at
    // (0.8, 1.6), square (0, 1), a (0).
    EXPECT_EQ(node->evaluate(shading_point({0.1f, 0.2f}, {}, 0.0f)).x, 0.0f);
    EXPECT_EQ(parse(R"(diffuse = { texture = "checker", scale = 8 })", cache)->evaluate(shading_point({0.1f, 0.2f}, {}, 0.0f)).x,
              1.0f);
}

TEST(TextureNodes, EveryErrorNamesItsLine) {
    struct Case {
        std::string text;
        std::string expected;  // the whole message after "scene.toml:"
    };
    const Case cases[] = {
        {"\ndiffuse = { scale = 8 }",
         "2: 'diffuse' needs 'texture', the kind of node: \"constant\", \"image\", \"checker\", \"stripes\", \"grid\", "
         "\"bricks\", \"noise\", \"fbm\", \"turbulence\", \"marble\", \"wood\", \"granite\", \"scale\", \"mix\" or \"ramp\""},
        {"\n\ndiffuse = { texture = \"chekcer\" }", "3: unknown texture 'chekcer' in 'diffuse'; did you mean 'checker'?"},
        {"diffuse = { texture = 3 }", "1: 'texture' in 'diffuse' must be a string, not an integer"},
        {"diffuse = { texture = \"checker\", scael = 4 }",
         "1: unknown key 'scael' in the 'checker' texture 'diffuse'; did you mean 'scale'?"},
        {"diffuse = { texture = \"checker\", scale = \"big\" }",
         "1: 'scale' in the 'checker' texture 'diffuse' must be a number or an array of 2 numbers, not a string"},
        {"diffuse = { texture = \"checker\", scale = [1, 2, 3] }",
         "1: 'scale' in the 'checker' texture 'diffuse' must be a number or an array of 2 numbers (got 3 elements)"},
        {"diffuse = { texture = \"checker\", scale = 0 }",
         "1: 'scale' in the 'checker' texture 'diffuse' must not be 0 (it would collapse the texture to a point)"},
        {"diffuse = { texture = \"fbm\", octaves = 0 }",
         "1: 'octaves' in the 'fbm' texture 'diffuse' must be an integer in 1..16 (got 0)"},
        {"diffuse = { texture = \"fbm\", gain = 1.5 }", "1: 'gain' in the 'fbm' texture 'diffuse' must be in (0, 1] (got 1.5)"},
        {"diffuse = { texture = \"stripes\", direction = \"uu\" }",
         "1: 'direction' in the 'stripes' texture 'diffuse' must be \"u\" or \"v\" (got \"uu\"); did you mean \"u\"?"},
        {"diffuse = { texture = \"image\" }",
         "1: the 'image' texture 'diffuse' needs 'file' (an image path, relative to scene.toml)"},
        {"diffuse = { texture = \"image\", file = \"nope.png\" }", "1: cannot read texture image nope.png (no such file)"},
        {"diffuse = { texture = \"image\", file = \"x.png\", wrap = \"repeet\" }",
         "1: 'wrap' in the 'image' texture 'diffuse' must be \"repeat\", \"clamp\" or \"mirror\" (got \"repeet\"); did you "
         "mean \"repeat\"?"},
        {"diffuse = { texture = \"image\", file = \"x.png\", rotation = \"left\" }",
         "1: 'rotation' in the 'image' texture 'diffuse' must be a number, not a string"},
        {"diffuse = { texture = \"mix\", a = 0, b = 1 }", "1: the 'mix' texture 'diffuse' needs 'factor'"},
        {"diffuse = { texture = \"checker\", a = \"red\" }",
         "1: 'a' of 'checker' must be a number, [R, G, B] or a texture table, not a string"},
        {"diffuse = { texture = \"checker\", b = [1, 2] }",
         "1: 'b' of 'checker' must be a number, [R, G, B] or a texture table (got an array of 2)"},
        {"diffuse = [1, 2, \"x\"]", "1: 'diffuse': element 3 must be a finite number, not a string"},
        {"diffuse = { texture = \"ramp\", input = 0.5 }",
         "1: the 'ramp' texture 'diffuse' needs 'stops', e.g. [{ at = 0, color = [0, 0, 0] }, { at = 1, color = [1, 1, 1] }]"},
        {"diffuse = { texture = \"ramp\", input = 0.5, stops = [] }",
         "1: 'stops' in the 'ramp' texture 'diffuse' must be a non-empty array of { at = NUMBER, color = [R, G, B] }"},
        {"diffuse = { texture = \"ramp\", input = 0.5, stops = [{ at = 1, color = 0 }, { at = 0, color = 1 }] }",
         "1: the stops of the 'ramp' texture 'diffuse' must be in increasing order of 'at' (0 after 1)"},
        {"diffuse = { texture = \"ramp\", input = 0.5, stops = [{ at = 1 }] }",
         "1: a stop of the 'ramp' texture 'diffuse' needs 'color'"},
        {"diffuse = { texture = \"ramp\", input = 0.5, stops = [{ at = 1, colour = 1 }] }",
         "1: unknown key 'colour' in a stop of the 'ramp' texture 'diffuse'; did you mean 'color'?"},
        {"diffuse = { texture = \"bricks\", size = [0.2, 0.1], mortar = 0.5 }",
         "1: 'mortar' in the 'bricks' texture 'diffuse' must be in [0, 0.1] (got 0.5)"},
        {"diffuse = true", "1: 'diffuse' must be a number, [R, G, B] or a texture table, not a boolean"},
        // A nested node in standard tables: the line of the nested key.
        {"[diffuse]\ntexture = \"checker\"\n\n[diffuse.b]\ntexture = \"marble\"\nfrequency = -1\n",
         "6: 'frequency' in the 'marble' texture 'b' of 'checker' must be in (0, 10000] (got -1)"},
    };
    for (const Case& c : cases) EXPECT_EQ(error_of(c.text), "scene.toml:" + c.expected) << c.text;
}

// Parameters no float picture can hold are refused at their line; within the caps every node
// gives finite colours over the whole coordinate range, however far the octaves go.
TEST(TextureNodes, AbsurdParametersAreRefused) {
    const std::pair<std::string, std::string> cases[] = {
        {"diffuse = { texture = \"checker\", scale = 1e7 }",
         "'scale' in the 'checker' texture 'diffuse' must be within 1e-06 and 1e+06 in magnitude (got 1e+07)"},
        {"diffuse = { texture = \"noise\", scale = [1, 1e-9, 1] }",
         "'scale' in the 'noise' texture 'diffuse' must be within 1e-06 and 1e+06 in magnitude (got 1e-09)"},
        {"diffuse = { texture = \"noise\", offset = [0, 2e18, 0] }",
         "'offset' in the 'noise' texture 'diffuse' must be within 1e+18 in magnitude (got 2e+18)"},
        {"diffuse = { texture = \"grid\", rotation = 1e9 }",
         "'rotation' in the 'grid' texture 'diffuse' must be in [-1e+06, 1e+06] (got 1e+09)"},
        {"diffuse = { texture = \"fbm\", lacunarity = 1e30 }",
         "'lacunarity' in the 'fbm' texture 'diffuse' must be in (1, 16] (got 1e+30)"},
        {"diffuse = { texture = \"wood\", rings = 1e5 }", "'rings' in the 'wood' texture 'diffuse' must be in (0, 10000] (got 1e+05)"},
        {"diffuse = { texture = \"marble\", amount = 1e38 }",
         "'amount' in the 'marble' texture 'diffuse' must be in [0, 10000] (got 1e+38)"},
        {"diffuse = { texture = \"bricks\", size = [3e6, 1] }",
         "'size' in the 'bricks' texture 'diffuse' must be within 1e-06 and 1e+06 in magnitude (got 3e+06)"},
        {"diffuse = { texture = \"constant\", value = -2e6 }",
         "'value' in the 'constant' texture 'diffuse' must be within 1e+06 in magnitude (got -2e+06)"},
        {"diffuse = 3e38", "'diffuse' must be within 1e+06 in magnitude (got 3e+38)"},
        {"diffuse = [0, 1e7, 0]", "'diffuse': element 2 must be within 1e+06 in magnitude (got 1e+07)"},
        {"diffuse = { texture = \"ramp\", input = 0.5, stops = [{ at = 0, color = [0, 0, 1e20] }] }",
         "'color' in a stop of the 'ramp' texture 'diffuse' must be within 1e+06 in magnitude (got 1e+20)"},
    };
    for (const auto& [text, expected] : cases) EXPECT_EQ(error_of(text), "scene.toml:1: " + expected) << text;

    TextureCache cache;
    for (const char* kind : {"fbm", "turbulence", "marble", "wood", "granite"}) {
        const std::string text = std::string("diffuse = { texture = \"") + kind +
                                 "\", scale = 1e6, octaves = 16, lacunarity = 16, a = 1e6, b = -1e6 }";
        const TextureNodePtr node = parse(text, cache);
        for (float at : {0.0f, 0.37f, 1e6f, -3e12f, 1e18f}) {
            for (float footprint : {0.0f, 1e-3f, 10.0f}) {
                const Color c = node->evaluate(shading_point({at, at}, {at, -at, 0.5f * at}, footprint));
                EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)) << kind << " at " << at;
            }
        }
    }
}

TEST(TextureNodes, NodeFilesAndTheCommand) {
    const std::string dir = test::scratch_dir();
    const std::string good = test::write_file(dir, "checker.toml", "texture = \"checker\"\nscale = 2\na = 0\nb = 1\n");
    const std::string out = dir + "/checker.png";
    test::CommandResult r = test::run_senca("texture " + good + " -o " + out + " --size 32");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Image image = read_image(out, OutputEncoding::Srgb);
    ASSERT_EQ(image.width, 32);
    ASSERT_EQ(image.height, 32);
    // Row 0 is v = 1 - 1/64: square (0, 1) is odd, b = 1; square (1, 1) even, a = 0. Codes 0 and 255 decode exactly.
    EXPECT_EQ(image.at(0, 0), Color(1.0f));
    EXPECT_EQ(image.at(31, 0), Color(0.0f));
    EXPECT_EQ(image.at(0, 31), Color(0.0f));
    // At the edge u = 1/2 the pixel straddling it would be grey; pixel 15 ends exactly on it: pure.
    EXPECT_EQ(image.at(15, 0), Color(1.0f));

    r = test::run_senca("texture " + good + " -o " + dir + "/sphere.png --size 24 --preview sphere");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Image sphere = read_image(dir + "/sphere.png", OutputEncoding::Srgb);
    EXPECT_NEAR(sphere.at(0, 0).x, 0.05f, 0.01f);  // the background (8-bit code of 0.05: 1e-2)

    // Band-limiting at a small size: 150 squares across 128 pixels. Point samples alias into a
    // full-contrast false pattern (standard deviation ~0.42 of the 0.05..0.9 range); the box
    // filter leaves a faint residue (~0.095, the box's response above Nyquist), both about the
    // mean 0.475. Bounds halfway between keep the check robust to 8-bit rounding.
    const std::string fine = test::write_file(dir, "fine.toml", "texture = \"checker\"\nscale = 150\na = 0.9\nb = 0.05\n");
    const auto deviation = [&](const std::string& extra) {
        const std::string path = dir + "/fine.png";
        const test::CommandResult run = test::run_senca("texture " + fine + " -o " + path + " --size 128" + extra);
        EXPECT_EQ(run.exit_code, 0) << run.output;
        const Image picture = read_image(path, OutputEncoding::Srgb);
        double sum = 0, square = 0;
        for (const Color& c : picture.pixels) {
            sum += c.x;
            square += double(c.x) * c.x;
        }
        const double mean = sum / double(picture.pixels.size());
        EXPECT_NEAR(mean, 0.475, 0.01);
        return std::sqrt(square / double(picture.pixels.size()) - mean * mean);
    };
    EXPECT_LT(deviation(""), 0.2);
    EXPECT_GT(deviation(" --unfiltered"), 0.35);

    const std::string bad = test::write_file(dir, "bad.toml", "texture = \"marble\"\nfrequncy = 3\n");
    r = test::run_senca("texture " + bad + " -o " + dir + "/bad.png");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.output, "senca: " + bad + ":2: unknown key 'frequncy' in the 'marble' texture; did you mean 'frequency'?\n");
    EXPECT_FALSE(test::file_exists(dir + "/bad.png"));

    const std::string syntax = test::write_file(dir, "syntax.toml", "texture = \"noise\"\nscale = [1, 2\n");
    r = test::run_senca("texture " + syntax + " -o " + dir + "/syntax.png");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find(syntax + ":"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("TOML syntax error"), std::string::npos) << r.output;

    const std::string kindless = test::write_file(dir, "kindless.toml", "scale = 2\n");
    r = test::run_senca("texture " + kindless + " -o " + dir + "/kindless.png");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find(kindless + ":1: a node file needs 'texture'"), std::string::npos) << r.output;
}

// Nodes as data: every kind's description names its kind, carries the parameters its evaluate
// reads and its inputs by name.
TEST(TextureNodes, DescriptionsGiveKindParametersAndNamedInputs) {
    TextureCache cache;
    const TextureNodePtr node = parse(R"(
[diffuse]
texture = "mix"
a = { texture = "bricks", scale = 4, mortar = 0.06, rotation = 30 }
b = { texture = "marble", scale = [3, 2, 1], frequency = 1.5, octaves = 7 }
factor = { texture = "ramp", input = { texture = "fbm", gain = 0.4 }, stops = [{ at = 0.45, color = [0, 0, 0] }, { at = 0.55, color = [1, 1, 1] }] }
)",
                                      cache);
    const TextureNodeDescription mix = node->description();
    EXPECT_EQ(mix.kind, TextureNodeKind::Mix);
    EXPECT_TRUE(std::holds_alternative<std::monostate>(mix.parameters));
    ASSERT_EQ(mix.inputs.size(), 3u);
    EXPECT_EQ(mix.inputs[0].name, "a");
    EXPECT_EQ(mix.inputs[1].name, "b");
    EXPECT_EQ(mix.inputs[2].name, "factor");

    const TextureNodeDescription bricks = mix.inputs[0].node->description();
    EXPECT_EQ(bricks.kind, TextureNodeKind::Bricks);
    EXPECT_EQ(texture_node_kind_name(bricks.kind), "bricks");
    const auto& b = std::get<Pattern2DParameters>(bricks.parameters);
    EXPECT_EQ(b.transform.scale.x, 4.0f);
    EXPECT_EQ(b.transform.rotation_degrees, 30.0f);
    EXPECT_EQ(b.bricks.mortar, 0.06f);
    ASSERT_EQ(bricks.inputs.size(), 2u);
    EXPECT_EQ(bricks.inputs[0].node->constant_value(), Color(0.0f));  // the defaults a = 0, b = 1
    EXPECT_EQ(bricks.inputs[1].node->constant_value(), Color(1.0f));

    const TextureNodeDescription marble = mix.inputs[1].node->description();
    EXPECT_EQ(marble.kind, TextureNodeKind::Marble);
    const auto& m = std::get<SolidParameters>(marble.parameters);
    EXPECT_EQ(m.transform.scale, Vec3(3, 2, 1));
    EXPECT_EQ(m.transform.footprint_scale(), 3.0f);
    EXPECT_EQ(m.marble.frequency, 1.5f);
    EXPECT_EQ(m.marble.octaves.octaves, 7);
    EXPECT_EQ(std::get<ConstantParameters>(marble.inputs[0].node->description().parameters).value, Color(0.92f, 0.9f, 0.86f));

    const TextureNodeDescription ramp = mix.inputs[2].node->description();
    EXPECT_EQ(ramp.kind, TextureNodeKind::Ramp);
    const auto& stops = std::get<RampParameters>(ramp.parameters).stops;
    ASSERT_EQ(stops.size(), 2u);
    EXPECT_EQ(stops[1].position, 0.55f);
    ASSERT_EQ(ramp.inputs.size(), 1u);
    EXPECT_EQ(ramp.inputs[0].name, "input");
    const TextureNodeDescription fbm = ramp.inputs[0].node->description();
    EXPECT_EQ(fbm.kind, TextureNodeKind::Fbm);
    EXPECT_EQ(std::get<SolidParameters>(fbm.parameters).octaves.gain, 0.4f);

    // The kinds the loaders build, and a node class of someone else's: Custom, no inputs.
    const ImageTexture texture = index_texture(4, 4, TextureFilter::Bilinear);
    const auto image = std::make_shared<ImageNode>(texture, UvTransform{{2.0f, 2.0f}, {0.5f, 0.0f}, 0.0f});
    const TextureNodeDescription i = image->description();
    EXPECT_EQ(i.kind, TextureNodeKind::Image);
    EXPECT_EQ(&std::get<ImageParameters>(i.parameters).texture.pyramid(), &texture.pyramid());
    EXPECT_EQ(std::get<ImageParameters>(i.parameters).transform.m[0][2], 0.5f);
    EXPECT_EQ(ImageAlphaChannelNode(image).description().kind, TextureNodeKind::ImageAlpha);
    const TextureNodeDescription channel = ChannelNode(image, 2).description();
    EXPECT_EQ(channel.kind, TextureNodeKind::Channel);
    EXPECT_EQ(std::get<ChannelParameters>(channel.parameters).channel, 2);
    EXPECT_EQ(ScaleNode(image, image).description().kind, TextureNodeKind::Scale);
    struct Elsewhere final : TextureNode {
        Color evaluate(const ShadingPoint&) const override { return Color(0.5f); }
    };
    EXPECT_EQ(Elsewhere().description().kind, TextureNodeKind::Custom);
    EXPECT_TRUE(Elsewhere().description().inputs.empty());
}

namespace senca {
namespace {

// The label of a node names it once, quotes as written: a material parameter by its key and
// its material, a node file's root by the file alone (the "FILE:LINE:" of the message).
TEST(TextureNodes, MessagesNameTheNodeOnceWithItsQuotes) {
    const std::string dir = test::scratch_dir();
    const std::string scene = test::write_file(dir, "te1.toml",
                                               "[[material]]\nname = \"red\"\ndiffuse = { texture = \"chekcer\" }\n"
                                               "[[object]]\nmesh = \"sphere\"\nmaterial = \"red\"\n");
    test::CommandResult r = test::run_senca("render " + scene + " -o " + dir + "/x.png --quiet");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.output, "senca: " + scene + ":3: unknown texture 'chekcer' in 'diffuse' in [[material]] 'red'; did you mean 'checker'?\n");

    const std::string nested = test::write_file(dir, "te2.toml",
                                                "[[material]]\nname = \"red\"\n[material.diffuse]\ntexture = \"checker\"\n"
                                                "scael = 2\n[[object]]\nmesh = \"sphere\"\nmaterial = \"red\"\n");
    r = test::run_senca("render " + nested + " -o " + dir + "/x.png --quiet");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.output, "senca: " + nested +
                            ":5: unknown key 'scael' in the 'checker' texture 'diffuse' in [[material]] 'red'; did you mean 'scale'?\n");

    const std::string file = test::write_file(dir, "node.toml", "texture = \"chekcer\"\n");
    r = test::run_senca("texture " + file + " -o " + dir + "/x.png");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.output, "senca: " + file + ":1: unknown texture 'chekcer'; did you mean 'checker'?\n");
    EXPECT_FALSE(test::file_exists(dir + "/x.png"));
}

}  // namespace
}  // namespace senca
