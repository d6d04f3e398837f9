// Splitting a path-traced render: `senca render --sample-range A:B` parts and `senca merge`.
// Parts covering [0, spp) merge to the whole render's image up to float rounding; bad ranges,
// PNG parts, overlapping or mismatched parts are one-line errors with exit status 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image_file.h"
#include "test_support.h"
#include "trace/path_tracer.h"

using namespace senca;

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }
std::string cornell() { return quote(test::source_dir() + "/scenes/cornell-box.toml"); }

// The Cornell box by the trace backend, 8 spp, at most 4 bounces, 24x24 unless told.
struct Job {
    std::string spp = "8", max_depth = "4", seed = "0", size = "24x24";
};
// Renders to out with extra flags appended (e.g. "--sample-range 0:3").
test::CommandResult render(const std::string& out, const std::string& extra, const Job& job = {}) {
    return test::run_senca("render " + cornell() + " -o " + quote(out) + " --backend trace --spp " + job.spp +
                           " --max-depth " + job.max_depth + " --seed " + job.seed + " --size " + job.size +
                           " --threads 2 --quiet " + extra);
}

test::CommandResult merge(const std::vector<std::string>& parts, const std::string& out) {
    std::string args = "merge";
    for (const std::string& p : parts) args.append(" ").append(quote(p));
    args.append(" -o ").append(quote(out));
    return test::run_senca(args);
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

// A fixture rendering the whole image and the parts 0:3, 3:8 (and 0:2, 2:5, 5:8) once.
class Merge : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = new std::string(test::scratch_dir());
        for (const std::string range : {"", "0:3", "3:8", "0:2", "2:5", "5:8"}) {
            const std::string out = path(range);
            test::CommandResult r = render(out, range.empty() ? "" : "--sample-range " + range);
            ASSERT_EQ(r.exit_code, 0) << range << ": " << r.output;
        }
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static std::string path(const std::string& range) {
        std::string name = range.empty() ? "whole" : "part-" + range;
        std::replace(name.begin(), name.end(), ':', '-');
        return *dir_ + "/" + name + ".exr";
    }
    static std::string* dir_;
};
std::string* Merge::dir_ = nullptr;

// The whole render sums 8 non-negative float samples in order and divides by 8; the merge sums
// the parts' float means times their counts in double. Both are within a few float ulps
// (~8 x 2^-24 = 5e-7 relative) of the exact mean, as all terms are >= 0 (no cancellation):
// a relative 1e-5 bound is float rounding with a wide margin, and is far below the noise
// (a different sample differs by tens of percent).
void expect_same_within_rounding(const Image& whole, const Image& merged) {
    ASSERT_EQ(whole.width, merged.width);
    ASSERT_EQ(whole.height, merged.height);
    double worst = 0;
    int nonzero = 0;
    for (size_t i = 0; i < whole.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const float a = whole.pixels[i][c], b = merged.pixels[i][c];
            if (a != 0) ++nonzero;
            const float scale = std::max(std::abs(a), std::abs(b));
            EXPECT_LE(std::abs(a - b), 1e-5f * scale) << "pixel " << i << " channel " << c << ": " << a << " vs " << b;
            if (scale > 0) worst = std::max(worst, double(std::abs(a - b)) / scale);
        }
    EXPECT_GT(nonzero, int(whole.pixels.size()));  // the test sees a lit image
    std::printf("merged vs whole: worst relative difference %.3g\n", worst);
}

TEST_F(Merge, TwoPartsMergeToTheWholeRender) {
    const std::string out = *dir_ + "/merged.exr";
    test::CommandResult r = merge({path("0:3"), path("3:8")}, out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ImageMetadata meta;
    const Image merged = read_image(out, OutputEncoding::Linear, &meta);
    expect_same_within_rounding(read_image(path(""), OutputEncoding::Linear), merged);
    EXPECT_EQ(meta.ints["senca.samples"], 8);
    EXPECT_EQ(meta.strings["senca.sampleRange"], "0:8");
    EXPECT_EQ(meta.ints["senca.spp"], 8);
    EXPECT_EQ(meta.ints["senca.maxDepth"], 4);
    EXPECT_EQ(meta.ints["senca.seed"], 0);
}

TEST_F(Merge, APartRecordsItsSamplesAndIsNotTheWholeImage) {
    ImageMetadata meta;
    const Image part = read_image(path("3:8"), OutputEncoding::Linear, &meta);
    EXPECT_EQ(meta.ints["senca.samples"], 5);
    EXPECT_EQ(meta.strings["senca.sampleRange"], "3:8");
    EXPECT_EQ(meta.ints["senca.spp"], 8);
    const Image whole = read_image(path(""), OutputEncoding::Linear, &meta);
    EXPECT_TRUE(meta.empty());  // a render without --sample-range is as before: no attributes
    EXPECT_NE(0, std::memcmp(part.pixels.data(), whole.pixels.data(), part.pixels.size() * sizeof(Color)));
}

TEST_F(Merge, ThreePartsInAnyOrderMergeToTheSameImage) {
    const std::string a = path("0:2"), b = path("2:5"), c = path("5:8");
    const std::vector<std::vector<std::string>> orders = {{a, b, c}, {c, a, b}, {b, c, a}, {c, b, a}};
    std::vector<Image> images;
    for (size_t k = 0; k < orders.size(); ++k) {
        const std::string out = *dir_ + "/three-" + std::to_string(k) + ".exr";
        test::CommandResult r = merge(orders[k], out);
        ASSERT_EQ(r.exit_code, 0) << r.output;
        images.push_back(read_image(out, OutputEncoding::Linear));
    }
    for (size_t k = 1; k < images.size(); ++k)  // the same bytes: the merge sorts the parts by range
        EXPECT_EQ(0, std::memcmp(images[0].pixels.data(), images[k].pixels.data(),
                                 images[0].pixels.size() * sizeof(Color)))
            << "order " << k;
    expect_same_within_rounding(read_image(path(""), OutputEncoding::Linear), images[0]);
}

TEST_F(Merge, MergedPartsMergeAgainAndGapsAreKept) {
    // 0:2 + 5:8 leaves a gap: the union is recorded as two ranges; adding 2:5 fills it.
    const std::string gap = *dir_ + "/gap.exr", full = *dir_ + "/gap-filled.exr";
    test::CommandResult r = merge({path("5:8"), path("0:2")}, gap);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ImageMetadata meta;
    read_image(gap, OutputEncoding::Linear, &meta);
    EXPECT_EQ(meta.ints["senca.samples"], 5);
    EXPECT_EQ(meta.strings["senca.sampleRange"], "0:2,5:8");
    r = merge({gap, path("2:5")}, full);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Image merged = read_image(full, OutputEncoding::Linear, &meta);
    EXPECT_EQ(meta.strings["senca.sampleRange"], "0:8");
    expect_same_within_rounding(read_image(path(""), OutputEncoding::Linear), merged);
}

void expect_error(const test::CommandResult& r, const std::string& needle) {
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(lines(r.output), 1) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << "wanted '" << needle << "' in: " << r.output;
}

TEST_F(Merge, OverlappingPartsAreAnError) {
    const std::string out = *dir_ + "/overlap.exr";
    test::CommandResult r = merge({path("0:3"), path("2:5")}, out);
    expect_error(r, path("2:5") + ": samples 2:5 overlap samples 0:3 of " + path("0:3"));
    expect_error(merge({path("3:8"), path("3:8")}, out), "overlap");
    EXPECT_FALSE(test::file_exists(out));
}

TEST_F(Merge, MismatchedPartsAreAnError) {
    const std::string dir = *dir_;
    const std::string out = dir + "/mismatch.exr";
    ASSERT_EQ(render(dir + "/seed1.exr", "--sample-range 3:8", Job{.seed = "1"}).exit_code, 0);
    expect_error(merge({path("0:3"), dir + "/seed1.exr"}, out), dir + "/seed1.exr: seed 1 differs from 0 in ");
    ASSERT_EQ(render(dir + "/depth.exr", "--sample-range 3:8", Job{.max_depth = "2"}).exit_code, 0);
    expect_error(merge({path("0:3"), dir + "/depth.exr"}, out), "max-depth 2 differs from 4");
    ASSERT_EQ(render(dir + "/spp.exr", "--sample-range 3:8", Job{.spp = "16"}).exit_code, 0);
    expect_error(merge({path("0:3"), dir + "/spp.exr"}, out), "spp 16 differs from 8");
    ASSERT_EQ(render(dir + "/size.exr", "--sample-range 3:8", Job{.size = "16x24"}).exit_code, 0);
    expect_error(merge({path("0:3"), dir + "/size.exr"}, out), "size 16x24 differs from 24x24");
    // A whole render has no sample count: not a part.
    expect_error(merge({path("0:3"), path("")}, out), path("") + ": not a senca sample part");
    expect_error(merge({path("0:3"), dir + "/missing.exr"}, out), dir + "/missing.exr");
    EXPECT_FALSE(test::file_exists(out));
}

TEST(MergeCli, BadSampleRangesAreOneLineErrors) {
    const std::string dir = test::scratch_dir();
    expect_error(render(dir + "/x.exr", "--sample-range 5:3"), "--sample-range: 5:3 is out of range");
    expect_error(render(dir + "/x.exr", "--sample-range 3:3"), "--sample-range: 3:3 is out of range");
    expect_error(render(dir + "/x.exr", "--sample-range 0:9"), "need 0 <= A < B <= --spp 8");
    expect_error(render(dir + "/x.exr", "--sample-range=-1:3"), "expected A:B");
    expect_error(render(dir + "/x.exr", "--sample-range three"), "expected A:B");
    expect_error(render(dir + "/x.png", "--sample-range 0:3"), "x.png: --sample-range writes a part for senca merge");
    expect_error(merge({dir + "/x.exr"}, dir + "/x.png"), "senca merge writes an .exr file");
    EXPECT_TRUE(test::files_in(dir).empty());
}

TEST(MergeImageFile, MetadataRoundTripsThroughExrOnly) {
    const std::string dir = test::scratch_dir();
    Image image(2, 1);
    image.at(1, 0) = {0.5f, 1.5f, 2.5f};
    ImageMetadata meta;
    meta.ints["senca.samples"] = 3;
    meta.ints["senca.seed"] = -7;
    meta.strings["senca.sampleRange"] = "0:3";
    write_image(dir + "/m.exr", image, OutputEncoding::Linear, meta);
    ImageMetadata back;
    const Image read = read_image(dir + "/m.exr", OutputEncoding::Linear, &back);
    EXPECT_EQ(read.at(1, 0).y, 1.5f);
    EXPECT_EQ(back.ints, meta.ints);
    EXPECT_EQ(back.strings, meta.strings);
    EXPECT_THROW(write_image(dir + "/m.png", image, OutputEncoding::Linear, meta), InputError);
    EXPECT_FALSE(test::file_exists(dir + "/m.png"));
}

// In process: the whole range is the render as before, bit for bit; parts are the means of
// their samples.
TEST(MergeTracer, TheWholeRangeIsTheRenderAsBefore) {
    Scene scene;
    scene.output.width = 8;
    scene.output.height = 8;
    scene.camera.position = {0, 0, 0};
    scene.camera.look_at = {0, 0, -1};
    scene.camera.near = 0.1f;
    scene.camera.far = 100;
    scene.output.background = {0.25f, 0.5f, 1.0f};
    trace::TraceSettings settings;
    settings.samples_per_pixel = 4;
    const Image before = trace::PathTracer(scene, settings).render({}).color;
    settings.sample_begin = 0;
    settings.sample_end = 4;
    const Image range = trace::PathTracer(scene, settings).render({}).color;
    EXPECT_EQ(0, std::memcmp(before.pixels.data(), range.pixels.data(), before.pixels.size() * sizeof(Color)));
    settings.sample_begin = 1;
    settings.sample_end = 3;
    EXPECT_FLOAT_EQ(trace::PathTracer(scene, settings).render_pixel(2, 3).y, 0.5f);
}

TEST_F(Merge, APartWithANonFiniteValueIsRefusedNamingItsPixel) {
    // A part as senca writes it, with one NaN: refused, no output written.
    ImageMetadata meta;
    Image part = read_image(path("3:8"), OutputEncoding::Linear, &meta);
    part.at(5, 3).y = std::nanf("");
    const std::string bad = *dir_ + "/nan-part.exr", out = *dir_ + "/nan-merged.exr";
    write_image(bad, part, OutputEncoding::Linear, meta);
    const test::CommandResult r = merge({path("0:3"), bad}, out);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.output, "senca: " + bad + ": pixel (5, 3) channel G is NaN (every value must be finite)\n");
    EXPECT_FALSE(test::file_exists(out));
}

}  // namespace
