// The progressive trace for a time budget (render/timed_render.h): passes on two threads whose
// sum is an --spp render of the count reached, bit for bit (also the ThreadSanitizer build's
// check of the pass loop, scripts/test.sh).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>

#include "render/timed_render.h"
#include "scene/scene_loader.h"
#include "test_support.h"
#include "trace/path_tracer.h"

using namespace senca;

TEST(TimedRender, EqualsAnSppRenderOfTheCountReached) {
    LoadOptions load;
    load.width = 48;  // six of the path tracer's 16x16 tiles: several for each of the two threads
    load.height = 32;
    const Scene scene = load_scene(test::source_dir() + "/scenes/cornell-box.toml", load);
    trace::TraceSettings settings;
    settings.max_depth = 3;
    settings.samples_per_pixel = kMaxSamplesPerPixel;
    const trace::PathTracer timed_tracer(scene, settings);
    std::atomic<int> progress_calls = 0;
    const TimedRender timed = render_for_time(timed_tracer, 48, 32, 0.3, std::chrono::steady_clock::now(), 2,
                                              [&](float, double) { ++progress_calls; });
    ASSERT_GE(timed.samples, 1);
    EXPECT_GT(progress_calls.load(), 0);
    EXPECT_LT(timed.seconds, 5.0);

    settings.samples_per_pixel = timed.samples;
    RenderOptions options;
    options.threads = 2;
    const Image fixed = trace::PathTracer(scene, settings).render(options).color;
    ASSERT_EQ(fixed.width, timed.color.width);
    ASSERT_EQ(fixed.height, timed.color.height);
    EXPECT_EQ(std::memcmp(fixed.pixels.data(), timed.color.pixels.data(), fixed.pixels.size() * sizeof(Color)), 0)
        << timed.samples << " samples";
}
