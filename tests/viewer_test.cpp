// `senca view` in a real window: each test starts an X server without a screen (Xvfb) with
// Mesa behind it, runs the viewer with a script, and compares the screenshots it writes (read
// back from the window) with `senca render` of the same scene and view.
//
// Tolerance: 2/255 per channel between the window and `senca render --backend gl`, the GL
// backend's own criterion against itself: both draw with the same GL code on the same driver,
// but in different contexts (a GLX window's against an EGL surfaceless one), where llvmpipe may
// pick other code paths for the same shaders. The path trace is compared exactly (its samples
// are the same floats in the same order, view/progressive_trace.h).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/image_file.h"
#include "scene/scene_loader.h"
#include "test_support.h"

namespace senca {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;

// An X server of this test program's own, stopped at its end.
class VirtualDisplay {
public:
    VirtualDisplay() {
        for (int n = 90 + int(getpid() % 400);; ++n) {
            if (fs::exists("/tmp/.X" + std::to_string(n) + "-lock") || fs::exists("/tmp/.X11-unix/X" + std::to_string(n)))
                continue;
            number_ = n;
            break;
        }
        const std::string display = ":" + std::to_string(number_);
        pid_ = fork();
        if (pid_ == 0) {
            const int null = open("/dev/null", O_WRONLY);
            dup2(null, 1);
            dup2(null, 2);
            execlp("Xvfb", "Xvfb", display.c_str(), "-screen", "0", "1600x900x24", "-nolisten", "tcp", "-noreset",
                   static_cast<char*>(nullptr));
            _exit(127);
        }
        const auto start = std::chrono::steady_clock::now();
        while (std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
            if (fs::exists("/tmp/.X11-unix/X" + std::to_string(number_))) {
                setenv("DISPLAY", display.c_str(), 1);
                ready_ = true;
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
                return;
            }
            int status = 0;
            if (waitpid(pid_, &status, WNOHANG) == pid_) break;  // it failed to start
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }
    ~VirtualDisplay() {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            waitpid(pid_, nullptr, 0);
        }
    }
    bool ready() const { return ready_; }

private:
    int number_ = 0;
    pid_t pid_ = -1;
    bool ready_ = false;
};

VirtualDisplay& display() {
    static VirtualDisplay d;
    return d;
}

#define REQUIRE_DISPLAY() ASSERT_TRUE(display().ready()) << "Xvfb did not start (is the xvfb package installed?)"

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Runs `senca view INPUT ARGS --script` with these lines.
CommandResult view(const std::string& input, const std::string& args, const std::string& script_text) {
    const std::string script = test::write_file(test::scratch_dir(), "script.txt", script_text);
    return test::run_senca_on_gl("view " + quoted(input) + " " + args + " --script " + quoted(script));
}

Image codes(const std::string& path) { return read_image(path, OutputEncoding::Linear); }

// The largest difference in 8-bit code values, and how many pixels differ at all.
struct Difference {
    int largest = 0;
    size_t pixels = 0;
};
Difference difference(const Image& a, const Image& b) {
    Difference d;
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    if (a.width != b.width || a.height != b.height) return {255, a.pixels.size()};
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        int here = 0;
        for (int c = 0; c < 3; ++c)
            here = std::max(here, int(std::lround(std::abs((&a.pixels[i].x)[c] - (&b.pixels[i].x)[c]) * 255.0f)));
        d.largest = std::max(d.largest, here);
        d.pixels += here > 0;
    }
    return d;
}

const std::string demo() { return test::source_dir() + "/scenes/demo.toml"; }

TEST(Viewer, WindowShowsWhatRenderDraws) {
    REQUIRE_DISPLAY();
    const std::string dir = test::scratch_dir();
    const CommandResult r = view(demo(), "--size 320x180",
                                 "screenshot " + dir + "/window.png\nscreenshot-window " + dir + "/whole.png\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ASSERT_EQ(test::run_senca_on_gl("render " + demo() + " --backend gl --size 320x180 --quiet -o " + dir + "/render.png")
                  .exit_code,
              0);
    const Image window = codes(dir + "/window.png");
    EXPECT_EQ(window.width, 320);
    EXPECT_EQ(window.height, 180);
    EXPECT_LE(difference(window, codes(dir + "/render.png")).largest, 2);
    // The whole window holds the panels beside the picture.
    const Image whole = codes(dir + "/whole.png");
    EXPECT_GE(whole.width, 320 + 380);
    EXPECT_GE(whole.height, 180);
}

// A spot light straight down onto a floor seen from above (orthographic, 10 units high over 96
// pixels): its cone is the disk of radius 4 tan 30 about (1, 0). Turning its I_sd off changes
// every pixel inside the disk and none outside (1.5 pixels either side of the rim excepted).
TEST(Viewer, OneLightsEditChangesExactlyThePixelsItLights) {
    REQUIRE_DISPLAY();
    const std::string dir = test::scratch_dir();
    const std::string scene = test::write_file(dir, "spot.toml", R"(
[output]
width = 128
height = 96
[camera]
projection = "orthographic"
position = [0, 10, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
height = 10
near = 1
far = 20
[shadows]
enabled = false
[[light]]
type = "directional"
direction = [0, -1, 0]
diffuse = [0.2, 0.2, 0.2]
specular = [0, 0, 0]
[[light]]
type = "spot"
position = [1, 4, 0]
direction = [0, -1, 0]
cutoff = 30
diffuse = [0.6, 0.4, 0.2]
specular = [0, 0, 0]
[[material]]
name = "floor"
diffuse = [0.8, 0.8, 0.8]
[[object]]
mesh = "plane"
scale = 10
material = "floor"
)");
    const CommandResult r = view(scene, "", "screenshot " + dir + "/before.png\nset light[1].diffuse = [0, 0, 0]\n" +
                                                "screenshot " + dir + "/after.png\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Image before = codes(dir + "/before.png"), after = codes(dir + "/after.png");
    ASSERT_EQ(before.width, 128);
    const float radius = 4.0f * std::tan(radians(30.0f)), margin = 1.5f * 10.0f / 96.0f;
    int inside = 0, outside = 0;
    for (int y = 0; y < 96; ++y)
        for (int x = 0; x < 128; ++x) {
            const float wx = (float(x) + 0.5f - 64.0f) * 10.0f / 96.0f, wz = (float(y) + 0.5f - 48.0f) * 10.0f / 96.0f;
            const float r_here = std::hypot(wx - 1.0f, wz);
            const bool changed = !(before.at(x, y) == after.at(x, y));
            if (r_here < radius - margin) {
                EXPECT_TRUE(changed) << "(" << x << ", " << y << ") is in the cone";
                ++inside;
            } else if (r_here > radius + margin) {
                EXPECT_FALSE(changed) << "(" << x << ", " << y << ") is outside the cone";
                ++outside;
            }
        }
    EXPECT_GT(inside, 1000);
    EXPECT_GT(outside, 5000);
}

TEST(Viewer, MethodSwitchDrawsGouraud) {
    REQUIRE_DISPLAY();
    const std::string dir = test::scratch_dir();
    const CommandResult r = view(demo(), "--size 320x180",
                                 "screenshot " + dir + "/phong.png\nset shading.method = \"gouraud\"\nscreenshot " + dir +
                                     "/gouraud.png\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ASSERT_EQ(test::run_senca_on_gl("render " + demo() + " --backend gl --size 320x180 --shading gouraud --quiet -o " + dir +
                                    "/render.png")
                  .exit_code,
              0);
    const Image gouraud = codes(dir + "/gouraud.png");
    EXPECT_LE(difference(gouraud, codes(dir + "/render.png")).largest, 2);
    // The highlight smears: a good part of the picture changes with the method.
    EXPECT_GT(difference(gouraud, codes(dir + "/phong.png")).pixels, size_t(320 * 180 / 20));
}

// The scene file changes on disk while the window is open: it reloads, keeping the camera; a
// broken edit shows the loader's error and keeps the last good scene.
TEST(Viewer, ReloadsWhenTheFileChanges) {
    REQUIRE_DISPLAY();
    const std::string dir = test::scratch_dir();
    const std::string original = test::read_bytes(demo());
    const std::string scene = test::write_file(dir, "demo.toml", original);
    const std::string script = test::write_file(
        dir, "script.txt",
        "orbit 20 5\nscreenshot " + dir + "/first.png\nwait-reload\nscreenshot " + dir + "/second.png\nwait-reload\n" +
            "print-status\nscreenshot " + dir + "/third.png\nsave " + dir + "/camera.toml\nquit\n");
    CommandResult r;
    std::thread viewer([&] {
        r = test::run_senca_on_gl("view " + quoted(scene) + " --size 320x180 --script " + quoted(script));
    });
    auto wait_for = [&](const std::string& path) {
        const auto start = std::chrono::steady_clock::now();
        while (!fs::exists(path) && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        return fs::exists(path);
    };
    // The spot light's cone narrows in the file.
    std::string narrowed = original;
    narrowed.replace(narrowed.find("cutoff = 28"), 11, "cutoff = 12");
    const bool first = wait_for(dir + "/first.png");
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a new modification time
    test::write_file(dir, "demo.toml", narrowed);
    const bool second = wait_for(dir + "/second.png");
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    std::string broken = narrowed;
    broken.replace(broken.find("mode = \"exp2\""), 13, "mode = \"fgo\"");
    test::write_file(dir, "demo.toml", broken);
    viewer.join();
    ASSERT_TRUE(first && second) << r.output;
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // The status line is the loader's one-line error, with the file and line.
    EXPECT_NE(r.output.find(scene + ":"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("fgo"), std::string::npos) << r.output;
    // The reload kept the orbited camera and drew the narrow cone; the bad edit changed nothing.
    const Image second_image = codes(dir + "/second.png");
    EXPECT_GT(difference(codes(dir + "/first.png"), second_image).pixels, size_t(200));
    EXPECT_EQ(difference(second_image, codes(dir + "/third.png")).pixels, 0u);
    // Rendered from the saved scene (the orbited camera, the narrow cone): the same picture.
    ASSERT_EQ(test::run_senca_on_gl("render " + dir + "/camera.toml --backend gl --quiet -o " + dir + "/render.png")
                  .exit_code,
              0);
    EXPECT_LE(difference(second_image, codes(dir + "/render.png")).largest, 2);
}

TEST(Viewer, SaveAsThenRenderGivesTheWindowsPicture) {
    REQUIRE_DISPLAY();
    const std::string dir = test::scratch_dir();
    const CommandResult r = view(demo(), "--size 320x180",
                                 "orbit 35 12\ndolly 0.8\nset light[0].cutoff = 15\n"
                                 "set material[\"red plastic\"].diffuse = [0.1, 0.6, 0.1]\n"
                                 "set fog.density = 0.06\nscreenshot " +
                                     dir + "/window.png\nsave " + dir + "/saved.toml\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const CommandResult render =
        test::run_senca_on_gl("render " + dir + "/saved.toml --backend gl --quiet -o " + dir + "/render.png");
    ASSERT_EQ(render.exit_code, 0) << render.output;
    EXPECT_LE(difference(codes(dir + "/window.png"), codes(dir + "/render.png")).largest, 2);
}

TEST(Viewer, ConvergingTraceEqualsAnSppRender) {
    REQUIRE_DISPLAY();
    const std::string dir = test::scratch_dir();
    const std::string box = test::source_dir() + "/scenes/cornell-box.toml";
    const CommandResult r = view(box, "--size 96x72",
                                 "backend trace\ntrace-samples 3\nwait-samples 3\nscreenshot " + dir + "/window.png\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ASSERT_EQ(test::run_senca("render " + box + " --backend trace --spp 3 --size 96x72 --quiet -o " + dir + "/render.png")
                  .exit_code,
              0);
    EXPECT_EQ(difference(codes(dir + "/window.png"), codes(dir + "/render.png")).pixels, 0u);
}

// Three pictures side by side: the methods differ from each other; the backends view converges.
TEST(Viewer, SideBySideViews) {
    REQUIRE_DISPLAY();
    const std::string dir = test::scratch_dir();
    const CommandResult r =
        view(demo(), "--size 480x270",
             "view methods\nscreenshot " + dir + "/methods.png\nview backends\ntrace-samples 2\nwait-samples 2\n" +
                 "screenshot " + dir + "/backends.png\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* name : {"methods.png", "backends.png"}) {
        const Image image = codes(dir + "/" + name);
        SCOPED_TRACE(name);
        ASSERT_GT(image.width, 3 * image.height / 2);  // three pictures of 16:9 side by side at least
        // The thirds are different pictures.
        const int third = image.width / 3;
        int differing = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < third - 10; ++x) differing += !(image.at(x, y) == image.at(x + 2 * third + 5, y));
        EXPECT_GT(differing, third * image.height / 20);
    }
}

TEST(Viewer, WithoutADisplaySaysSoInOneLine) {
    const CommandResult r = test::run_command("env -u DISPLAY -u WAYLAND_DISPLAY '" + std::string(SENCA_EXECUTABLE) +
                                              "' view " + demo());
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.output, "senca view: no display (DISPLAY is not set); senca render draws without one\n");
}

TEST(Viewer, BadScriptOrSceneFailsBeforeTheWindow) {
    const std::string dir = test::scratch_dir();
    const std::string script = test::write_file(dir, "bad.txt", "orbit 10 10\nzoom 2\n");
    const CommandResult r = test::run_command("env -u DISPLAY '" + std::string(SENCA_EXECUTABLE) + "' view " + demo() +
                                              " --script " + script);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.output, "senca view: " + script + ":2: unknown command 'zoom'\n");
    const CommandResult missing = test::run_command("env -u DISPLAY '" + std::string(SENCA_EXECUTABLE) + "' view " + dir +
                                                    "/none.toml");
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_NE(missing.output.find("none.toml"), std::string::npos) << missing.output;
}

TEST(Viewer, ScriptErrorNamesTheLine) {
    REQUIRE_DISPLAY();
    const CommandResult r = view(demo(), "--size 160x90", "set light[0].cutoff = 200\nquit\n");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("script.txt:1: 'cutoff' in [[light]] 0 must be in [0, 90] (got 200)"), std::string::npos)
        << r.output;
}

}  // namespace
}  // namespace senca

namespace senca {
namespace {

// The notes' "ambientna + difuzna + zrcalna", live: each pass alone is the pass `senca render
// --passes` writes.
TEST(Viewer, PassesAreTheRendersPasses) {
    REQUIRE_DISPLAY();
    const std::string dir = test::scratch_dir();
    const CommandResult r = view(demo(), "--size 320x180",
                                 "pass diffuse\nscreenshot " + dir + "/diffuse.png\npass specular\nscreenshot " + dir +
                                     "/specular.png\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ASSERT_EQ(test::run_senca_on_gl("render " + demo() + " --backend gl --size 320x180 --passes --quiet -o " + dir +
                                    "/render.png")
                  .exit_code,
              0);
    EXPECT_LE(difference(codes(dir + "/diffuse.png"), codes(dir + "/render-diffuse.png")).largest, 2);
    EXPECT_LE(difference(codes(dir + "/specular.png"), codes(dir + "/render-specular.png")).largest, 2);
    EXPECT_GT(difference(codes(dir + "/diffuse.png"), codes(dir + "/specular.png")).pixels, size_t(320 * 180 / 2));
}

// A texture node's parameter edited live (the checker floor's scale): the picture changes, and
// the saved scene (the document's node as edited) renders it.
TEST(Viewer, TextureNodeParametersEditLive) {
    REQUIRE_DISPLAY();
    const std::string dir = test::scratch_dir();
    const std::string scene = test::source_dir() + "/scenes/textures.toml";
    const CommandResult r = view(scene, "--size 240x135",
                                 "screenshot " + dir + "/before.png\nset material[\"floor\"].diffuse.scale = 3\n" +
                                     "set material[\"marble\"].diffuse.b = [0.6, 0.1, 0.1]\nscreenshot " + dir +
                                     "/after.png\nsave " + dir + "/saved.toml\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_GT(difference(codes(dir + "/before.png"), codes(dir + "/after.png")).pixels, size_t(240 * 135 / 10));
    const std::string saved = test::read_bytes(dir + "/saved.toml");
    EXPECT_NE(saved.find("scale = 3"), std::string::npos) << saved;
    const CommandResult render =
        test::run_senca_on_gl("render " + dir + "/saved.toml --backend gl --quiet -o " + dir + "/render.png");
    ASSERT_EQ(render.exit_code, 0) << render.output;
    EXPECT_LE(difference(codes(dir + "/after.png"), codes(dir + "/render.png")).largest, 2);
    // A bad parameter is the node parser's error, on the script's line.
    const CommandResult bad = view(scene, "--size 120x68", "set material[\"floor\"].diffuse.scale = \"big\"\nquit\n");
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.output.find("script.txt:1: "), std::string::npos) << bad.output;
}

// The mouse, for real: X events (xdotool's XTEST) drag across the picture; the camera orbits
// about look_at by 0.3 degrees per pixel, and the picture after the drag (drawn again at the
// scene's samples once the button is up) is what `senca render` draws from the saved camera.
TEST(Viewer, MouseDragOrbits) {
    REQUIRE_DISPLAY();
    if (test::run_command("command -v xdotool").exit_code != 0) {
        if (std::getenv("CI")) FAIL() << "xdotool is not installed (scripts/install-deps.sh installs it)";
        GTEST_SKIP() << "no xdotool";
    }
    const std::string dir = test::scratch_dir();
    const std::string script = test::write_file(dir, "script.txt",
                                                "screenshot " + dir + "/before.png\nsleep 9000\nscreenshot " + dir +
                                                    "/after.png\nsave " + dir + "/after.toml\nquit\n");
    CommandResult r;
    std::thread viewer([&] {
        r = test::run_senca_on_gl("view " + quoted(demo()) + " --size 320x180 --script " + quoted(script));
    });
    const auto start = std::chrono::steady_clock::now();
    while (!fs::exists(dir + "/before.png") && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    // The picture is at x 390..710, y 28..208 of the window (at the screen's top-left corner).
    const CommandResult drag = test::run_command(
        "xdotool mousemove 550 120 sleep 0.5 mousedown 1 sleep 1 mousemove 600 120 sleep 1 mousemove 650 120 sleep 1 "
        "mouseup 1");
    viewer.join();
    ASSERT_EQ(drag.exit_code, 0) << drag.output;
    ASSERT_EQ(r.exit_code, 0) << r.output;
    LoadOptions small;
    small.width = 32;
    small.height = 18;
    const Scene original = load_scene(demo(), small), moved = load_scene(dir + "/after.toml", small);
    const Vec3 a = original.camera.position - original.camera.look_at, b = moved.camera.position - moved.camera.look_at;
    EXPECT_NEAR(length(b), length(a), 1e-3f * length(a));  // an orbit keeps the distance
    const float yaw = degrees(std::atan2(b.x, b.z) - std::atan2(a.x, a.z));
    EXPECT_NEAR(std::abs(yaw), 30.0f, 0.5f);  // 100 pixels at 0.3 degrees each, whatever the frames
    EXPECT_NEAR(b.y, a.y, 1e-3f * length(a));  // no vertical motion, no pitch
    const CommandResult render =
        test::run_senca_on_gl("render " + dir + "/after.toml --backend gl --quiet -o " + dir + "/render.png");
    ASSERT_EQ(render.exit_code, 0) << render.output;
    EXPECT_LE(difference(codes(dir + "/after.png"), codes(dir + "/render.png")).largest, 2);
    EXPECT_GT(difference(codes(dir + "/after.png"), codes(dir + "/before.png")).pixels, size_t(320 * 180 / 4));
}

}  // namespace
}  // namespace senca
