// Exposure and the tone map operators (core/tone_map.h): hand-computed values of each formula,
// monotonicity, black staying black, the default leaving 8-bit output exactly as it was, and the
// [output] keys of scene files.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "core/tone_map.h"
#include "scene/scene_loader.h"
#include "test_support.h"

using namespace senca;

namespace {

// The operators are a few float operations from the values, computed here in double by hand
// (see each test): 1e-6 is a few float ulps at these magnitudes (<= 1).
constexpr float kTolerance = 1e-6f;

void expect_colour(const Color& got, const Color& want, const char* what) {
    EXPECT_NEAR(got.x, want.x, kTolerance) << what;
    EXPECT_NEAR(got.y, want.y, kTolerance) << what;
    EXPECT_NEAR(got.z, want.z, kTolerance) << what;
}

constexpr ToneMapOperator kAll[] = {ToneMapOperator::Clamp, ToneMapOperator::Reinhard, ToneMapOperator::ReinhardWhite,
                                    ToneMapOperator::Aces, ToneMapOperator::Filmic};

Scene load_output_section(const std::string& lines) {
    const std::string dir = test::scratch_dir();
    return load_scene(test::write_file(dir, "s.toml", "[output]\n" + lines + "\n[[object]]\nmesh = \"cube\"\n"));
}

}  // namespace

TEST(ToneMap, ClampClipsEachChannel) {
    expect_colour(tone_map({-0.5f, 0.25f, 3.0f}, ToneMapOperator::Clamp), {0, 0.25f, 1}, "clamp");
}

TEST(ToneMap, ReinhardMapsLuminanceAndKeepsTheChannelRatios) {
    // Grey L = 1: 1 / (1 + 1) = 0.5; L = 3: 3 / 4.
    expect_colour(tone_map({1, 1, 1}, ToneMapOperator::Reinhard), {0.5f, 0.5f, 0.5f}, "grey 1");
    expect_colour(tone_map({3, 3, 3}, ToneMapOperator::Reinhard), {0.75f, 0.75f, 0.75f}, "grey 3");
    // (0.5, 0.25, 0.1): L = 0.2126 * 0.5 + 0.7152 * 0.25 + 0.0722 * 0.1 = 0.29232, every channel
    // scaled by 1 / (1 + L), so the ratios 5 : 2.5 : 1 stay.
    const Color c = tone_map({0.5f, 0.25f, 0.1f}, ToneMapOperator::Reinhard);
    expect_colour(c, {0.3869010771f, 0.1934505386f, 0.0773802154f}, "colour");
    EXPECT_NEAR(c.x / c.z, 5.0f, 1e-5f);
    // Saturated red (2, 0, 0): L = 0.4252, 2 / 1.4252 = 1.403 > 1 is clipped.
    expect_colour(tone_map({2, 0, 0}, ToneMapOperator::Reinhard), {1, 0, 0}, "red");
}

TEST(ToneMap, ReinhardWhiteMapsTheWhitePointToOne) {
    // L (1 + L / Lw^2) / (1 + L) with Lw = 2: L = 1 gives 1.25 / 2 = 0.625, L = 2 gives 1.
    expect_colour(tone_map({1, 1, 1}, ToneMapOperator::ReinhardWhite, 2.0f), {0.625f, 0.625f, 0.625f}, "L = 1");
    expect_colour(tone_map({2, 2, 2}, ToneMapOperator::ReinhardWhite, 2.0f), {1, 1, 1}, "L = Lw");
    // In an image L_white is its largest luminance: that pixel becomes white.
    Image image(2, 1);
    image.at(0, 0) = {1, 1, 1};
    image.at(1, 0) = {4, 4, 4};
    const Image mapped = apply_tone_mapping(image, {0.0f, ToneMapOperator::ReinhardWhite});
    // 1 (1 + 1 / 16) / 2 = 0.53125.
    expect_colour(mapped.at(0, 0), {0.53125f, 0.53125f, 0.53125f}, "darker pixel");
    expect_colour(mapped.at(1, 0), {1, 1, 1}, "brightest pixel");
}

TEST(ToneMap, AcesIsNarkowiczsCurvePerChannel) {
    // x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14): x = 1 gives 2.54 / 3.16; x = 0.18 gives
    // 0.086724 / 0.324932; x = 4 gives 40.28 / 41.38.
    expect_colour(tone_map({1, 0.18f, 4}, ToneMapOperator::Aces), {0.8037974684f, 0.2668989204f, 0.9734171097f}, "aces");
    // The curve tends to 2.51 / 2.43 > 1: clipped.
    EXPECT_EQ(tone_map({1000, 1000, 1000}, ToneMapOperator::Aces).x, 1.0f);
}

TEST(ToneMap, FilmicIsHablesCurveWithItsWhitePoint) {
    // f(2x) / f(11.2), f(x) = (x (0.15 x + 0.05) + 0.004) / (x (0.15 x + 0.5) + 0.06) - 0.02 / 0.3.
    expect_colour(tone_map({0.18f, 1, 4}, ToneMapOperator::Filmic), {0.1283384489f, 0.4929185460f, 0.9180300793f},
                  "filmic");
    // 2 x = W: exactly the white point.
    EXPECT_NEAR(tone_map({5.6f, 5.6f, 5.6f}, ToneMapOperator::Filmic).x, 1.0f, kTolerance);
}

TEST(ToneMap, EveryOperatorKeepsBlackAndIsMonotone) {
    for (ToneMapOperator op : kAll) {
        const std::string name(tone_map_name(op));
        expect_colour(tone_map({0, 0, 0}, op, 4.0f), {0, 0, 0}, name.c_str());
        // Negative and NaN channels are no light.
        const float nan = std::numeric_limits<float>::quiet_NaN();
        expect_colour(tone_map({-1, nan, -0.0f}, op, 4.0f), {0, 0, 0}, name.c_str());
        // Grey and a colour, from 0 to 64 in steps of 1/64: never decreasing, within [0, 1].
        for (const Color& tint : {Color{1, 1, 1}, Color{0.9f, 0.5f, 0.2f}}) {
            Color previous{0, 0, 0};
            for (int i = 1; i <= 64 * 64; ++i) {
                const Color c = tone_map(tint * (float(i) / 64.0f), op, 4.0f);
                for (int k = 0; k < 3; ++k) {
                    ASSERT_GE(c[k], previous[k]) << name << " at " << float(i) / 64.0f << " channel " << k;
                    ASSERT_LE(c[k], 1.0f) << name;
                }
                previous = c;
            }
        }
    }
}

TEST(ToneMap, ClampWithoutExposureLeavesEveryCodeValueAsBefore) {
    // Today's 8-bit output is encode_8bit of the value; through the clamp operator it must be
    // the same byte for every value, in both encodings, above 1 and below 0 included.
    for (OutputEncoding encoding : {OutputEncoding::Srgb, OutputEncoding::Linear})
        for (int i = -1000; i <= 4000; ++i) {
            const float v = float(i) / 2000.0f;
            ASSERT_EQ(encode_8bit(tone_map({v, v, v}, ToneMapOperator::Clamp).x, encoding), encode_8bit(v, encoding)) << v;
        }
    // And the default mapping returns the image itself, bit for bit.
    Image image(3, 1);
    image.at(0, 0) = {-1, 0.5f, 7};
    image.at(1, 0) = {std::numeric_limits<float>::quiet_NaN(), 1e30f, 0.1f};
    image.at(2, 0) = {0.3f, 0.6f, 0.9f};
    const Image same = apply_tone_mapping(image, ToneMapping{});
    ASSERT_TRUE(ToneMapping{}.is_identity());
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            const float a = image.pixels[i][k], b = same.pixels[i][k];
            EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << i << " " << k;
        }
}

TEST(ToneMap, ExposureScalesByTwoToTheStops) {
    Image image(1, 1, {0.25f, 0.1f, 0.3f});
    // +1 EV doubles, -2 EV quarters, then the clamp.
    expect_colour(apply_tone_mapping(image, {1.0f, ToneMapOperator::Clamp}).at(0, 0), {0.5f, 0.2f, 0.6f}, "+1");
    expect_colour(apply_tone_mapping(image, {-2.0f, ToneMapOperator::Clamp}).at(0, 0), {0.0625f, 0.025f, 0.075f}, "-2");
    // +2 EV then Reinhard on grey 0.25 x 4 = 1: 0.5.
    expect_colour(apply_tone_mapping(Image(1, 1, {0.25f, 0.25f, 0.25f}), {2.0f, ToneMapOperator::Reinhard}).at(0, 0),
                  {0.5f, 0.5f, 0.5f}, "reinhard +2");
}

TEST(ToneMap, NamesRoundTrip) {
    for (ToneMapOperator op : kAll) EXPECT_EQ(tone_map_from_name(tone_map_name(op)), op);
    EXPECT_EQ(tone_map_from_name("Reinhard"), std::nullopt);
    EXPECT_EQ(tone_map_from_name("agx"), std::nullopt);
}

TEST(ToneMapScene, OutputKeysSetExposureAndEveryOperator) {
    EXPECT_TRUE(load_output_section("").output.tone_mapping.is_identity());
    for (ToneMapOperator op : kAll) {
        const Scene scene =
            load_output_section("exposure = -1.5\ntone_map = \"" + std::string(tone_map_name(op)) + "\"");
        EXPECT_EQ(scene.output.tone_mapping.op, op);
        EXPECT_EQ(scene.output.tone_mapping.exposure, -1.5f);
    }
}

TEST(ToneMapScene, BadValuesNameTheLineAndSuggest) {
    try {
        load_output_section("width = 8\ntone_map = \"reinhart\"");
        FAIL() << "no error";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_EQ(e.line(), 3) << message;
        EXPECT_NE(message.find("did you mean \"reinhard\"?"), std::string::npos) << message;
    }
    EXPECT_THROW(load_output_section("exposure = 100"), InputError);
    EXPECT_THROW(load_output_section("exposure = \"bright\""), InputError);
}
