// The viewer's parts that need no window: camera moves (view/camera_control.h), scripts
// (view/view_script.h), the files a scene is made of (view/scene_files.h) and the converging
// trace (view/progressive_trace.h), which must equal an --spp render of its sample count.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/error.h"
#include "scene/scene_loader.h"
#include "test_support.h"
#include "trace/path_tracer.h"
#include "view/camera_control.h"
#include "view/progressive_trace.h"
#include "view/scene_files.h"
#include "view/view_script.h"

namespace senca {
namespace {

Camera test_camera() {
    Camera c;
    c.position = {0, 0, 10};
    c.look_at = {0, 0, 0};
    c.up = {0, 1, 0};
    return c;
}

TEST(CameraControl, OrbitKeepsTheDistanceAndTurnsAboutUp) {
    Camera c = test_camera();
    view::orbit(c, 90, 0);
    EXPECT_NEAR(length(c.position - c.look_at), 10.0f, 1e-4f);
    EXPECT_NEAR(c.position.y, 0.0f, 1e-4f);
    EXPECT_NEAR(std::abs(c.position.x), 10.0f, 1e-4f);  // a quarter turn about y
    Camera d = test_camera();
    view::orbit(d, 0, 30);  // the eye rises by 30 degrees
    EXPECT_NEAR(d.position.y, 10.0f * std::sin(radians(30.0f)), 1e-4f);
    EXPECT_NEAR(length(d.position), 10.0f, 1e-4f);
    view::orbit(d, 0, 200);  // stops a degree short of the pole
    EXPECT_NEAR(std::acos(d.position.y / length(d.position)), radians(1.0f), 1e-4f);
}

TEST(CameraControl, PanMovesBothPointsByViewHeights) {
    Camera c = test_camera();
    c.fov_y_degrees = 90;  // the view at distance 10 is 20 units high
    view::pan(c, 0.5f, 0.25f);
    EXPECT_NEAR(c.position.x, 10.0f, 1e-4f);
    EXPECT_NEAR(c.look_at.x, 10.0f, 1e-4f);
    EXPECT_NEAR(c.position.y, 5.0f, 1e-4f);
    EXPECT_NEAR(c.position.z, 10.0f, 1e-4f);
}

TEST(CameraControl, DollyAndFly) {
    Camera c = test_camera();
    view::dolly(c, 0.5f);
    EXPECT_NEAR(c.position.z, 5.0f, 1e-5f);
    view::dolly(c, 1e-9f);  // never onto look_at
    EXPECT_GT(c.position.z, 0.0f);
    Camera f = test_camera();
    view::fly(f, {1, 2, 3});  // right +x, up +y, forward -z
    EXPECT_NEAR(f.position.x, 1.0f, 1e-5f);
    EXPECT_NEAR(f.position.y, 2.0f, 1e-5f);
    EXPECT_NEAR(f.position.z, 7.0f, 1e-5f);
    EXPECT_NEAR(f.look_at.z, -3.0f, 1e-5f);
}

TEST(ViewScript, ReadsCommandsAndRefusesUnknownOnes) {
    const std::string dir = test::scratch_dir();
    const std::string good = test::write_file(dir, "good.txt",
                                              "# a comment\n"
                                              "set light[0].cutoff = 20   # trailing\n"
                                              "\n"
                                              "orbit 30 -10\n"
                                              "screenshot \"a#b.png\"\n"
                                              "quit\n");
    const auto script = view::read_script(good);
    ASSERT_EQ(script.size(), 4u);
    EXPECT_EQ(script[0].line, 2);
    EXPECT_EQ(script[0].rest, "light[0].cutoff = 20");
    EXPECT_EQ(script[1].words, (std::vector<std::string>{"30", "-10"}));
    EXPECT_EQ(script[2].words[0], "\"a#b.png\"");
    const std::string bad = test::write_file(dir, "bad.txt", "orbit 1 2\nscreenshoot a.png\n");
    try {
        view::read_script(bad);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), bad + ":2: unknown command 'screenshoot'; did you mean 'screenshot'?");
    }
    const std::string wrong = test::write_file(dir, "wrong.txt", "orbit 1\n");
    EXPECT_THROW(view::read_script(wrong), InputError);
    const std::string no_value = test::write_file(dir, "noeq.txt", "set light[0].cutoff 20\n");
    EXPECT_THROW(view::read_script(no_value), InputError);
}

TEST(SceneFiles, ListsTheSceneItsMeshesAndImages) {
    LoadOptions small;
    small.width = 32;
    small.height = 24;
    const Scene scene = load_scene(test::source_dir() + "/scenes/gallery.toml", small);
    std::vector<std::string> names;
    for (const auto& f : view::scene_files(scene)) names.push_back(f.filename().string());
    ASSERT_FALSE(names.empty());
    EXPECT_EQ(names[0], "gallery.toml");
    for (const char* named : {"sky.hdr", "demo.png", "tile-normal.png"})
        EXPECT_NE(std::find(names.begin(), names.end(), named), names.end()) << named;
    // An OBJ scene's MTL file too.
    const Scene box = load_scene(test::source_dir() + "/scenes/cornell-box.toml", small);
    std::vector<std::string> box_names;
    for (const auto& f : view::scene_files(box)) box_names.push_back(f.filename().string());
    for (const char* named : {"cornell-box.toml", "cornell-box.obj", "cornell-box.mtl"})
        EXPECT_NE(std::find(box_names.begin(), box_names.end(), named), box_names.end()) << named;
}

TEST(FileWatch, SeesAChangeOnce) {
    const std::string dir = test::scratch_dir();
    const std::string path = test::write_file(dir, "a.txt", "one");
    view::FileWatch watch({path});
    EXPECT_FALSE(watch.changed());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    test::write_file(dir, "a.txt", "two, longer");
    EXPECT_TRUE(watch.changed());
    EXPECT_FALSE(watch.changed());
}

// The converging trace after N samples is the --spp N render, bit for bit; a restart starts again.
TEST(ProgressiveTrace, EqualsAnSppRenderOfItsCount) {
    LoadOptions small;
    small.width = 40;
    small.height = 30;
    const Scene scene = load_scene(test::source_dir() + "/scenes/cornell-box.toml", small);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 3;
    const Image expected = trace::PathTracer(scene, settings).render(RenderOptions{}).color;

    view::ProgressiveTrace progressive;
    Scene other = scene;
    other.camera.fov_y_degrees *= 0.5f;
    progressive.restart(other, true, settings, 40, 30, 3, 0);  // soon replaced
    progressive.restart(scene, false, settings, 40, 30, 3, 0);
    Image mean;
    int samples = 0;
    const auto start = std::chrono::steady_clock::now();
    while (samples < 3 && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
        progressive.take(mean, samples);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_EQ(samples, 3);
    ASSERT_EQ(mean.pixels.size(), expected.pixels.size());
    for (size_t i = 0; i < mean.pixels.size(); ++i) {
        ASSERT_EQ(mean.pixels[i].x, expected.pixels[i].x) << i;
        ASSERT_EQ(mean.pixels[i].y, expected.pixels[i].y) << i;
        ASSERT_EQ(mean.pixels[i].z, expected.pixels[i].z) << i;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(progressive.samples(), 3);  // it stops at its maximum
}

}  // namespace
}  // namespace senca
