// Image textures: texel addressing, wrap modes, bilinear and trilinear filtering, the mip
// pyramid at odd sizes, the level of detail, and loading files by colour space.
#include "texture/texture_image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "core/color.h"
#include "core/error.h"
#include "core/image_file.h"
#include "test_support.h"

using namespace senca;

namespace {

// A w x h texture whose texel (i, row j from the top) holds 10 j + i in red, i in green,
// j in blue and (i + j) / 100 in alpha.
std::shared_ptr<const MipPyramid> index_pyramid(int w, int h) {
    Image image(w, h);
    std::vector<float> alpha(size_t(w) * size_t(h));
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            image.at(i, j) = Color(float(10 * j + i), float(i), float(j));
            alpha[size_t(j) * size_t(w) + size_t(i)] = float(i + j) / 100.0f;
        }
    return std::make_shared<const MipPyramid>(image, &alpha);
}

ImageTexture texture(std::shared_ptr<const MipPyramid> pyramid, TextureFilter filter, WrapMode wrap = WrapMode::Repeat,
                     bool flip_v = false) {
    ImageSampler s;
    s.filter = filter;
    s.wrap_u = s.wrap_v = wrap;
    s.flip_v = flip_v;
    return ImageTexture(std::move(pyramid), s);
}

TextureLookup point(float u, float v) { return {{u, v}, {}, {}}; }

// The mean of a level's red channel.
double level_mean(const TextureLevel& level) {
    double sum = 0;
    for (const Vec4& t : level.texels) sum += t.x;
    return sum / double(level.texels.size());
}

}  // namespace

// Float arithmetic on values below 100 with weights that are short binary fractions: the
// results are exact or within a few ulps, so 1e-4 is far below any addressing mistake (>= 0.25).
constexpr float kTol = 1e-4f;

TEST(ImageTexture, BilinearBetweenFourTexelsIsTheHandValue) {
    const ImageTexture t = texture(index_pyramid(4, 4), TextureFilter::Bilinear);
    // x = u w - 1/2 = 1.25: texels 1 and 2, weight 0.25. Rows run down from v = 1: y = (1 - v) h - 1/2 = 2.6,
    // rows 2 and 3, weight 0.6. Red: rows 21.25 and 31.25, blended 21.25 + 0.6 * 10 = 27.25.
    const float u = 1.75f / 4.0f, v = 1.0f - 3.1f / 4.0f;
    const Vec4 c = t.sample(point(u, v));
    EXPECT_NEAR(c.x, 27.25f, kTol);
    EXPECT_NEAR(c.y, 1.25f, kTol);
    EXPECT_NEAR(c.z, 2.6f, kTol);
    EXPECT_NEAR(c.w, (1.25f + 2.6f) / 100.0f, kTol);
    // At a texel centre bilinear is that texel: (i + 0.5) / w.
    EXPECT_NEAR(t.sample(point(2.5f / 4, 1.0f - 0.5f / 4)).x, 2.0f, kTol);
}

TEST(ImageTexture, WrapModesOutsideTheUnitSquare) {
    // Nearest at u = -0.25 and 1.25 on 4 texels: u w = -1 and 5.
    struct Case {
        WrapMode mode;
        int at_minus, at_plus;
    };
    // repeat: -1 -> 3, 5 -> 1; clamp: 0 and 3; mirrored repeat (period 8: 0..3, 3..0): -1 -> 0, 5 -> 2.
    for (const Case& c : {Case{WrapMode::Repeat, 3, 1}, Case{WrapMode::Clamp, 0, 3}, Case{WrapMode::Mirror, 0, 2}}) {
        const ImageTexture t = texture(index_pyramid(4, 4), TextureFilter::Nearest, c.mode);
        const float v = 1.0f - 0.5f / 4;  // row 0
        EXPECT_EQ(t.sample(point(-0.25f, v)).x, float(c.at_minus)) << int(c.mode);
        EXPECT_EQ(t.sample(point(1.25f, v)).x, float(c.at_plus)) << int(c.mode);
        // The same along v, whose rows run down: (1 - v) h = -1 at v = 1.25 and 5 at v = -0.25.
        EXPECT_EQ(t.sample(point(0.5f / 4, 1.25f)).z, float(c.at_minus)) << int(c.mode);
        EXPECT_EQ(t.sample(point(0.5f / 4, -0.25f)).z, float(c.at_plus)) << int(c.mode);
    }
    // Bilinear at u = 0 lies halfway between texel -1 and texel 0.
    const float v = 1.0f - 0.5f / 4;
    EXPECT_NEAR(texture(index_pyramid(4, 4), TextureFilter::Bilinear, WrapMode::Repeat).sample(point(0, v)).x, 1.5f, kTol);
    EXPECT_NEAR(texture(index_pyramid(4, 4), TextureFilter::Bilinear, WrapMode::Clamp).sample(point(0, v)).x, 0.0f, kTol);
    EXPECT_NEAR(texture(index_pyramid(4, 4), TextureFilter::Bilinear, WrapMode::Mirror).sample(point(0, v)).x, 0.0f, kTol);
}

TEST(ImageTexture, FarCoordinatesWrapWithoutOverflow) {
    const ImageTexture repeat = texture(index_pyramid(4, 4), TextureFilter::Bilinear, WrapMode::Repeat);
    const ImageTexture mirror = texture(index_pyramid(4, 4), TextureFilter::Bilinear, WrapMode::Mirror);
    // 4096.375 and -4095.625 are exact floats, whole periods from 0.375 (texel 1.5 - 0.5: red 1.0).
    EXPECT_NEAR(repeat.sample(point(4096.375f, 0.9f)).y, repeat.sample(point(0.375f, 0.9f)).y, kTol);
    EXPECT_NEAR(repeat.sample(point(-4095.625f, 0.9f)).y, repeat.sample(point(0.375f, 0.9f)).y, kTol);
    EXPECT_NEAR(mirror.sample(point(4096.375f, 0.9f)).y, mirror.sample(point(0.375f, 0.9f)).y, kTol);
    // Beyond int range, and NaN: some texel of the image, never a crash.
    const Vec4 huge = repeat.sample(point(3e30f, -3e30f));
    EXPECT_TRUE(huge.y >= 0.0f && huge.y <= 3.0f);
    const Vec4 nan = repeat.sample(point(std::nanf(""), 0.5f));
    EXPECT_TRUE(nan.y >= 0.0f && nan.y <= 3.0f);
}

TEST(ImageTexture, WrapTexelMatchesOpenGLTables) {
    EXPECT_EQ(wrap_texel(-5, 4, WrapMode::Repeat), 3);
    EXPECT_EQ(wrap_texel(8, 4, WrapMode::Repeat), 0);
    EXPECT_EQ(wrap_texel(-9, 4, WrapMode::Clamp), 0);
    EXPECT_EQ(wrap_texel(4, 4, WrapMode::Mirror), 3);
    EXPECT_EQ(wrap_texel(7, 4, WrapMode::Mirror), 0);
    EXPECT_EQ(wrap_texel(8, 4, WrapMode::Mirror), 0);
    EXPECT_EQ(wrap_texel(-4, 4, WrapMode::Mirror), 3);
    EXPECT_EQ(wrap_texel(-5, 4, WrapMode::Mirror), 3);
}

TEST(ImageTexture, NearestPicksTheTexelAtItsLeftAndBottomBoundary) {
    const ImageTexture t = texture(index_pyramid(4, 4), TextureFilter::Nearest);
    const float v = 0.9f;  // row 0
    EXPECT_EQ(t.sample(point(0.25f, v)).y, 1.0f);  // u w = 1 exactly: texel 1 owns [1, 2)
    EXPECT_EQ(t.sample(point(0.2499f, v)).y, 0.0f);
    EXPECT_EQ(t.sample(point(0.5f, v)).y, 2.0f);
    EXPECT_EQ(t.sample(point(0.0f, v)).y, 0.0f);
    EXPECT_EQ(t.sample(point(1.0f, v)).y, 0.0f);  // repeat: u = 1 is texel 4 = texel 0
    // Rows: (1 - v) h = 1 exactly at v = 0.75 is row 1.
    EXPECT_EQ(t.sample(point(0.1f, 0.75f)).z, 1.0f);
    EXPECT_EQ(t.sample(point(0.1f, 0.7501f)).z, 0.0f);
}

TEST(ImageTexture, FlipVPutsVZeroAtTheTopRow) {
    const ImageTexture up = texture(index_pyramid(4, 4), TextureFilter::Nearest);
    const ImageTexture down = texture(index_pyramid(4, 4), TextureFilter::Nearest, WrapMode::Repeat, true);
    EXPECT_EQ(up.sample(point(0.1f, 0.1f)).z, 3.0f);    // OBJ / OpenGL: v = 0 at the bottom row
    EXPECT_EQ(down.sample(point(0.1f, 0.1f)).z, 0.0f);  // glTF: v = 0 at the top row
}

TEST(ImageTexture, LevelOfDetailFromTheFootprint) {
    const ImageTexture t = texture(index_pyramid(16, 16), TextureFilter::Trilinear);
    ASSERT_EQ(t.pyramid().levels(), 5);  // 16, 8, 4, 2, 1
    // 4 texels per pixel along x: rho = 4, lambda = 2.
    EXPECT_FLOAT_EQ(t.level_of_detail({{0.5f, 0.5f}, {4.0f / 16, 0}, {0, 1.0f / 16}}), 2.0f);
    // rho is the larger of the two derivatives' lengths: sqrt(3^2 + 4^2) = 5 texels along y.
    EXPECT_FLOAT_EQ(t.level_of_detail({{0.5f, 0.5f}, {1.0f / 16, 0}, {3.0f / 16, 4.0f / 16}}), std::log2(5.0f));
    // Magnification and no footprint: the base level; a huge footprint: the last level.
    EXPECT_EQ(t.level_of_detail({{0.5f, 0.5f}, {0.5f / 16, 0}, {0, 0.5f / 16}}), 0.0f);
    EXPECT_EQ(t.level_of_detail(point(0.5f, 0.5f)), 0.0f);
    EXPECT_EQ(t.level_of_detail({{0.5f, 0.5f}, {100.0f, 0}, {0, 0}}), 4.0f);
}

TEST(ImageTexture, LevelOfDetailOfARotatedIsotropicFootprintIsUnchanged) {
    // On a square texture rho is the length of each derivative in texels, which a rotation of
    // both keeps: 3 texels per pixel at every angle, lambda = log2 3. The rotated derivatives'
    // lengths differ from 3 by float rounding of cos and sin (~1e-7 relative), so 1e-5.
    const ImageTexture t = texture(index_pyramid(16, 16), TextureFilter::Trilinear);
    const float d = 3.0f / 16;
    for (double degrees : {0.0, 17.0, 45.0, 90.0, 135.0, -60.0}) {
        const double r = degrees * M_PI / 180;
        const float c = float(std::cos(r)), s = float(std::sin(r));
        const TextureLookup rotated{{0.5f, 0.5f}, {d * c, d * s}, {-d * s, d * c}};
        EXPECT_NEAR(t.level_of_detail(rotated), std::log2(3.0f), 1e-5f) << degrees;
    }
}

TEST(ImageTexture, TrilinearHalfwayIsTheMeanOfTwoLevels) {
    Image image(16, 16);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    for (Color& c : image.pixels) c = Color(value(rng), value(rng), value(rng));
    const ImageTexture t = texture(std::make_shared<const MipPyramid>(image), TextureFilter::Trilinear);
    for (Vec2 uv : {Vec2{0.3f, 0.7f}, Vec2{0.52f, 0.11f}, Vec2{0.9f, 0.95f}}) {
        const Vec4 l1 = t.sample_level(uv, 1.0f), l2 = t.sample_level(uv, 2.0f);
        const Vec4 half = t.sample_level(uv, 1.5f);
        EXPECT_NEAR(half.x, 0.5f * (l1.x + l2.x), 1e-6f);
        EXPECT_NEAR(half.y, 0.5f * (l1.y + l2.y), 1e-6f);
        // sample() with a footprint of 2^1.5 texels is the same lookup.
        const float rho = std::pow(2.0f, 1.5f) / 16;
        const Vec4 s = t.sample({uv, {rho, 0}, {0, rho}});
        EXPECT_NEAR(s.x, half.x, 1e-5f);  // log2 and pow round to a few ulps of lambda
    }
}

TEST(MipPyramid, TwoByTwoCheckerReducesToItsMean) {
    Image checker(2, 2);
    checker.at(0, 0) = checker.at(1, 1) = Color(1.0f);
    const MipPyramid p(checker);
    ASSERT_EQ(p.levels(), 2);
    EXPECT_EQ(p.level(1).width, 1);
    EXPECT_FLOAT_EQ(p.level(1).at(0, 0).x, 0.5f);
    EXPECT_FLOAT_EQ(p.level(1).at(0, 0).w, 1.0f);
}

TEST(MipPyramid, OddSizesUseOverlapWeightsAndKeepTheMean) {
    // 5 -> 2: destination texels cover [0, 2.5) and [2.5, 5): weights 0.4 0.4 0.2 and 0.2 0.4 0.4.
    Image row(5, 1);
    for (int i = 0; i < 5; ++i) row.at(i, 0) = Color(float(i + 1));
    const MipPyramid p(row);
    ASSERT_EQ(p.levels(), 3);  // 5x1, 2x1, 1x1
    EXPECT_NEAR(p.level(1).at(0, 0).x, 0.4f * 1 + 0.4f * 2 + 0.2f * 3, 1e-6f);
    EXPECT_NEAR(p.level(1).at(1, 0).x, 0.2f * 3 + 0.4f * 4 + 0.4f * 5, 1e-6f);
    EXPECT_NEAR(p.level(2).at(0, 0).x, 3.0f, 1e-6f);

    // A random 37 x 23 image: every level has the base mean (float sums of ~1000 values: 1e-5).
    Image image(37, 23);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    for (Color& c : image.pixels) c = Color(value(rng));
    const MipPyramid odd(image);
    EXPECT_EQ(odd.levels(), 6);  // 37x23, 18x11, 9x5, 4x2, 2x1, 1x1
    EXPECT_EQ(odd.level(2).width, 9);
    EXPECT_EQ(odd.level(2).height, 5);
    const double mean = level_mean(odd.level(0));
    for (int k = 1; k < odd.levels(); ++k) EXPECT_NEAR(level_mean(odd.level(k)), mean, 1e-5) << "level " << k;
}

TEST(ImageTexture, FilesAreDecodedByColourSpace) {
    const std::string dir = test::scratch_dir();
    Image codes(2, 1);
    codes.at(0, 0) = Color(51.0f / 255, 128.0f / 255, 255.0f / 255);
    codes.at(1, 0) = Color(0.0f, 200.0f / 255, 10.0f / 255);
    const std::string path = dir + "/codes.png";
    write_image(path, codes, OutputEncoding::Linear);  // code values exactly k
    const auto colour = load_mip_pyramid(path, TextureColorSpace::Srgb);
    const auto data = load_mip_pyramid(path, TextureColorSpace::Linear);
    // 8-bit codes are exact; the decode is the sRGB curve of core/color.h, so 1e-6.
    EXPECT_NEAR(colour->level(0).at(0, 0).x, srgb_to_linear(51.0f / 255), 1e-6f);
    EXPECT_NEAR(colour->level(0).at(0, 0).y, srgb_to_linear(128.0f / 255), 1e-6f);
    EXPECT_NEAR(data->level(0).at(0, 0).x, 51.0f / 255, 1e-6f);
    EXPECT_NEAR(data->level(0).at(1, 0).y, 200.0f / 255, 1e-6f);
    EXPECT_EQ(data->level(0).at(1, 0).w, 1.0f);
    EXPECT_THROW(load_mip_pyramid(dir + "/missing.png", TextureColorSpace::Srgb), InputError);
}
