// A path trace stopped by SIGTERM or SIGINT keeps the sample passes it finished: a part whose
// header names exactly those samples and whose pixels are their render bit for bit, exit status
// 143 or 130; the rest rendered later merges to the whole render. `senca merge` names the
// missing samples of an incomplete set (--complete refuses it, writing nothing).
#include <gtest/gtest.h>

#include <chrono>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>
#include <regex>
#include <string>

#include "core/image_file.h"
#include "render/interruption.h"
#include "render/sample_passes.h"
#include "test_support.h"
#include "trace/path_tracer.h"

using namespace senca;

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }
std::string cornell() { return quote(test::source_dir() + "/scenes/cornell-box.toml"); }

std::string trace_args(const std::string& out, const std::string& spp, const std::string& extra = "",
                       const std::string& size = "32x32") {
    return "render " + cornell() + " -o " + quote(out) + " --backend trace --spp " + spp +
           " --max-depth 4 --size " + size + " --threads 1 --quiet " + extra;
}

// Starts the render in the background, sends it `signal` after `seconds`, and waits for it; the
// output ends with "status=N".
test::CommandResult render_and_signal(const std::string& args, const char* signal, double seconds) {
    return test::run_command("exec 2>&1; '" + std::string(SENCA_EXECUTABLE) + "' " + args + " & pid=$!; sleep " +
                             std::to_string(seconds) + "; kill -" + signal + " $pid; wait $pid; echo status=$?");
}

int status_of(const test::CommandResult& r) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(r.output, m, std::regex("status=([0-9]+)"))) << r.output;
    return m.empty() ? -1 : std::stoi(m[1]);
}

bool same_bytes(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(Color)) == 0;
}

double worst_relative(const Image& a, const Image& b) {
    double worst = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double x = a.pixels[i][c], y = b.pixels[i][c], scale = std::max(std::abs(x), std::abs(y));
            if (scale > 0) worst = std::max(worst, std::abs(x - y) / scale);
        }
    return worst;
}

TEST(Interruption, SigtermKeepsTheFinishedSamplesAsAPartThatMergesToTheWholeRender) {
    const std::string dir = test::scratch_dir();
    const std::string stopped = dir + "/stopped.exr";
    // 100000 spp at 32x32 take minutes: the signal comes mid-render.
    const test::CommandResult r = render_and_signal(trace_args(stopped, "100000", "--sample-range 100:100000"), "TERM", 1.5);
    ASSERT_EQ(status_of(r), 143) << r.output;
    ASSERT_TRUE(test::file_exists(stopped)) << r.output;
    ImageMetadata meta;
    const Image part = read_image(stopped, OutputEncoding::Linear, &meta);
    const int samples = meta.ints["senca.samples"];
    ASSERT_GT(samples, 0);
    ASSERT_LT(samples, 100000 - 100);
    const std::string kept = "100:" + std::to_string(100 + samples);
    EXPECT_EQ(meta.strings["senca.sampleRange"], kept);
    EXPECT_EQ(meta.ints["senca.spp"], 100000);
    EXPECT_NE(r.output.find("SIGTERM: stopped after " + std::to_string(samples) + " of samples 100:100000; " + stopped +
                            " holds samples " + kept),
              std::string::npos)
        << r.output;
    std::printf("stopped after %d samples per pixel\n", samples);

    // The part is the render of exactly those samples, bit for bit.
    const std::string same = dir + "/same.exr";
    ASSERT_EQ(test::run_senca(trace_args(same, "100000", "--sample-range " + kept)).exit_code, 0);
    EXPECT_TRUE(same_bytes(part, read_image(same, OutputEncoding::Linear)));

    // An incomplete set: the merge names what is missing; --complete refuses it.
    const std::string merged = dir + "/merged.exr";
    test::CommandResult m = test::run_senca("merge " + quote(stopped) + " -o " + quote(merged));
    ASSERT_EQ(m.exit_code, 0) << m.output;
    EXPECT_EQ(m.output, "senca: note: samples 0:100," + std::to_string(100 + samples) +
                            ":100000 of 100000 are missing (render them with --sample-range A:B and merge again)\n");
    const std::string refused = dir + "/refused.exr";
    m = test::run_senca("merge --complete " + quote(stopped) + " -o " + quote(refused));
    EXPECT_EQ(m.exit_code, 2);
    EXPECT_NE(m.output.find("senca merge --complete: samples 0:100,"), std::string::npos) << m.output;
    EXPECT_FALSE(test::file_exists(refused));
}

TEST(Interruption, AStoppedPartAndTheRestMergeToTheWholeRender) {
    // The whole range 0:N stopped by SIGINT (exit 130), the rest rendered after: the merge equals
    // an --spp render of the same samples and seed to float rounding.
    const std::string dir = test::scratch_dir();
    const std::string stopped = dir + "/stopped.exr", whole = dir + "/whole.exr";
    // The whole render first, timed, so the signal comes a third of the way into the same work
    // however fast the machine is.
    const auto start = std::chrono::steady_clock::now();
    ASSERT_EQ(test::run_senca(trace_args(whole, "6000", "--seed 7", "16x16")).exit_code, 0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const test::CommandResult r =
        render_and_signal(trace_args(stopped, "6000", "--seed 7", "16x16"), "INT", std::max(0.2, seconds / 3));
    ASSERT_EQ(status_of(r), 130) << r.output;
    ImageMetadata meta;
    read_image(stopped, OutputEncoding::Linear, &meta);
    const int samples = meta.ints["senca.samples"];
    ASSERT_GT(samples, 0);
    ASSERT_LT(samples, 6000);
    const std::string rest = dir + "/rest.exr", merged = dir + "/merged.exr";
    const std::string rest_range = std::to_string(samples) + ":6000";
    ASSERT_EQ(test::run_senca(trace_args(rest, "6000", "--seed 7 --sample-range " + rest_range, "16x16")).exit_code, 0);
    const test::CommandResult m = test::run_senca("merge --complete " + quote(rest) + " " + quote(stopped) + " -o " + quote(merged));
    ASSERT_EQ(m.exit_code, 0) << m.output;
    EXPECT_EQ(m.output, "");
    const double worst = worst_relative(read_image(whole, OutputEncoding::Linear), read_image(merged, OutputEncoding::Linear));
    EXPECT_LE(worst, 1e-5);
    std::printf("stopped at %d of 6000; merged vs whole: worst relative difference %.3g\n", samples, worst);
}

TEST(Interruption, APngOutputStoppedWritesNothing) {
    const std::string dir = test::scratch_dir();
    const test::CommandResult r = render_and_signal(trace_args(dir + "/x.png", "100000"), "TERM", 1.0);
    EXPECT_EQ(status_of(r), 143) << r.output;
    EXPECT_NE(r.output.find("nothing written (only an .exr output keeps the samples of a stopped render)"),
              std::string::npos)
        << r.output;
    EXPECT_TRUE(test::files_in(dir).empty());
}

TEST(Interruption, ARenderThatDoesNotPollEndsAtOnce) {
    // --repeat renders whole frames: SIGTERM ends it at once (the default action), nothing written.
    const std::string dir = test::scratch_dir();
    const test::CommandResult r = render_and_signal(trace_args(dir + "/x.exr", "100000", "--repeat 2"), "TERM", 1.0);
    EXPECT_EQ(status_of(r), 143) << r.output;
    EXPECT_EQ(r.output.find("stopped after"), std::string::npos) << r.output;
    EXPECT_TRUE(test::files_in(dir).empty());
}

Scene small_scene() {
    Scene scene;
    scene.output.width = 8;
    scene.output.height = 8;
    scene.camera.position = {0, 0, 0};
    scene.camera.look_at = {0, 0, -1};
    scene.camera.near = 0.1f;
    scene.camera.far = 100;
    scene.output.background = {0.25f, 0.5f, 1.0f};
    return scene;
}

// In process: passes stopped after the third give the render of the samples they hold bit for
// bit; without a stop, the whole range as PathTracer::render gives it.
TEST(SamplePasses, AStopAfterAnyPassIsTheRenderOfItsSamples) {
    const Scene scene = small_scene();
    trace::TraceSettings settings;
    settings.samples_per_pixel = 64;
    const trace::PathTracer tracer(scene, settings);
    int asked = 0;
    const PassedRender stopped = render_in_passes(tracer, 8, 8, {5, 64}, 1, 1e-3, [&] { return ++asked > 3; });
    EXPECT_TRUE(stopped.stopped);
    ASSERT_GE(stopped.samples, 3);
    ASSERT_LT(stopped.samples, 59);
    EXPECT_TRUE(same_bytes(stopped.color, tracer.render({}, 5, 5 + stopped.samples).color));
    const PassedRender whole = render_in_passes(tracer, 8, 8, {0, 64}, 1, 1e-3, {});
    EXPECT_FALSE(whole.stopped);
    EXPECT_EQ(whole.samples, 64);
    EXPECT_TRUE(same_bytes(whole.color, tracer.render({}).color));
    const PassedRender none = render_in_passes(tracer, 8, 8, {0, 64}, 1, 1e-3, [] { return true; });
    EXPECT_TRUE(none.stopped);
    EXPECT_EQ(none.samples, 0);
}

TEST(SampleParts, MissingSamplesAreTheGapsOfTheHeldRanges) {
    using R = std::vector<SampleRange>;
    EXPECT_EQ(format_sample_ranges(missing_samples(R{{3, 8}, {0, 2}}, 10)), "2:3,8:10");
    EXPECT_EQ(format_sample_ranges(missing_samples(R{{0, 10}}, 10)), "");
    EXPECT_EQ(format_sample_ranges(missing_samples(R{}, 4)), "0:4");
    EXPECT_EQ(format_sample_ranges(missing_samples(R{{0, 4}, {2, 6}}, 8)), "6:8");
}

TEST(StopOnSignals, ASignalSetsTheFlagAndTheShellStatus) {
    StopOnSignals::request_for_test(0);
    {
        StopOnSignals stop;
        EXPECT_FALSE(StopOnSignals::requested());
        std::raise(SIGTERM);
        EXPECT_TRUE(StopOnSignals::requested());
        EXPECT_EQ(StopOnSignals::exit_status(), 143);
        EXPECT_STREQ(StopOnSignals::signal_name(), "SIGTERM");
    }
    StopOnSignals::request_for_test(0);
}

}  // namespace
