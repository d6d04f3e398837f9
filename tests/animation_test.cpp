// Animated scenes: [animation] tracks (linear, Catmull-Rom, step), the orbit turntable, frames of
// a scene file, `senca render --frame/--frames` and `senca info`, and the loader's one-line
// FILE:LINE errors for bad animations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/image_file.h"
#include "scene/animation.h"
#include "scene/scene_loader.h"
#include "test_support.h"

using namespace senca;

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }
std::string turntable() { return test::source_dir() + "/scenes/turntable.toml"; }

AnimationTrack track(std::vector<double> at, std::vector<double> values, KeyInterpolation interpolation) {
    AnimationTrack t;
    t.at = std::move(at);
    for (double v : values) t.values.push_back({v});
    t.scalar = true;
    t.interpolation = interpolation;
    return t;
}
double at(const AnimationTrack& t, double frame) { return evaluate_track(t, frame)[0]; }

TEST(AnimationTrack, LinearAndStepBetweenKeysAndHeldOutside) {
    const AnimationTrack linear = track({0, 10, 20}, {1, 3, -1}, KeyInterpolation::Linear);
    EXPECT_DOUBLE_EQ(at(linear, 5), 2);
    EXPECT_DOUBLE_EQ(at(linear, 15), 1);
    EXPECT_DOUBLE_EQ(at(linear, -4), 1);   // before the first key: held
    EXPECT_DOUBLE_EQ(at(linear, 30), -1);  // after the last: held
    const AnimationTrack step = track({0, 10, 20}, {1, 3, -1}, KeyInterpolation::Step);
    EXPECT_DOUBLE_EQ(at(step, 9.99), 1);
    EXPECT_DOUBLE_EQ(at(step, 10), 3);
}

TEST(AnimationTrack, CatmullRomPassesTheKeysAndIsTheUniformSplineOnEvenKeys) {
    const std::vector<double> p = {0, 2, 1, 5, 4};
    const AnimationTrack t = track({0, 1, 2, 3, 4}, p, KeyInterpolation::CatmullRom);
    for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(at(t, k), p[size_t(k)]);
    // The uniform Catmull-Rom segment between p1 and p2 (Catmull and Rom 1974, the matrix form):
    //   p(s) = 1/2 [2 p1 + (-p0 + p2) s + (2 p0 - 5 p1 + 4 p2 - p3) s^2 + (-p0 + 3 p1 - 3 p2 + p3) s^3]
    for (double s : {0.25, 0.5, 0.8}) {
        const double expected = 0.5 * (2 * p[2] + (-p[1] + p[3]) * s + (2 * p[1] - 5 * p[2] + 4 * p[3] - p[4]) * s * s +
                                       (-p[1] + 3 * p[2] - 3 * p[3] + p[4]) * s * s * s);
        EXPECT_NEAR(at(t, 2 + s), expected, 1e-12) << s;
    }
    // Two keys: the one-sided tangents make it a straight line.
    const AnimationTrack two = track({0, 4}, {1, 3}, KeyInterpolation::CatmullRom);
    EXPECT_NEAR(at(two, 1), 1.5, 1e-12);
}

TEST(AnimationScene, FramesOfTheTurntable) {
    // The orbit: frame 3 of 12 is a quarter turn about +y through the centre [0, 1.3, 0] of the
    // camera at [0, 5, 11]: (0, 3.7, 11) from the centre turns to (11, 3.7, 0).
    LoadOptions options;
    options.frame = 3;
    const Scene s = load_scene(turntable(), options);
    EXPECT_NEAR(s.camera.position.x, 11, 1e-5);
    EXPECT_NEAR(s.camera.position.y, 5, 1e-5);
    EXPECT_NEAR(s.camera.position.z, 0, 1e-5);
    EXPECT_NEAR(s.camera.look_at.y, 1.3, 1e-6);
    const std::optional<Animation> animation = read_scene_animation(turntable());
    ASSERT_TRUE(animation);
    EXPECT_EQ(animation->frame_count(), 12);
    EXPECT_EQ(animation->tracks.size(), 3u);
    EXPECT_TRUE(animation->orbit);
    // light[0].diffuse from [1, 1, 1] at 0 to [1, 0.7, 0.4] at 11, linearly.
    EXPECT_NEAR(s.lights[0].diffuse.y, 1 - 0.3 * 3 / 11, 1e-6);
    EXPECT_NEAR(s.lights[0].diffuse.z, 1 - 0.6 * 3 / 11, 1e-6);
    // material "red plastic" shininess from 60 to 10.
    EXPECT_NEAR(s.materials[0].shininess, 60 - 50.0 * 3 / 11, 1e-4);
    // Without --frame: the first frame, the file's camera.
    const Scene first = load_scene(turntable());
    EXPECT_NEAR(first.camera.position.z, 11, 1e-6);
    EXPECT_NEAR(first.camera.position.x, 0, 1e-6);
    EXPECT_FLOAT_EQ(first.materials[0].shininess, 60);
}

TEST(AnimationScene, AnObjectTrackMovesItsMesh) {
    // object[1] (the ball) from translate [3.2, 0.5, 0] at frame 0 to the key [3.2, 1.8, 0] of
    // frame 4: its vertices move up by 1.3, the teapot's and the floor's stay.
    LoadOptions options;
    options.frame = 4;
    const Scene moved = load_scene(turntable(), options);
    const Scene first = load_scene(turntable());
    ASSERT_EQ(moved.mesh.positions.size(), first.mesh.positions.size());
    size_t still = 0, up = 0;
    for (size_t i = 0; i < first.mesh.positions.size(); ++i) {
        const Vec3 d = moved.mesh.positions[i] - first.mesh.positions[i];
        if (d.x == 0 && d.y == 0 && d.z == 0) ++still;
        else if (std::abs(d.y - 1.3f) < 1e-5f && d.x == 0 && d.z == 0) ++up;
    }
    EXPECT_GT(up, 40u);  // an icosphere's vertices
    EXPECT_EQ(still + up, first.mesh.positions.size());
}

TEST(AnimationCli, FramesAreTheFrameRendersAndInfoListsTheAnimation) {
    const std::string dir = test::scratch_dir();
    const std::string common = " --size 64x48 --quiet";
    test::CommandResult r = test::run_senca("render " + quote(turntable()) + " --frames 2:4 -o " + quote(dir + "/f-%04d.png") + common);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(test::files_in(dir), (std::vector<std::string>{"f-0002.png", "f-0003.png", "f-0004.png"}));
    r = test::run_senca("render " + quote(turntable()) + " --frame 3 -o " + quote(dir + "/one.png") + common);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(test::read_bytes(dir + "/one.png"), test::read_bytes(dir + "/f-0003.png"));
    EXPECT_NE(test::read_bytes(dir + "/f-0002.png"), test::read_bytes(dir + "/f-0003.png"));
    r = test::run_senca("info " + quote(turntable()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("animation:  frames 0..11 (12 at 12 fps, 1 s)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("object[1].translate          4 keys at frames 0..11, catmull-rom"), std::string::npos);
    EXPECT_NE(r.output.find("camera orbit                 1 turn about [0, 1, 0] through [0, 1.3, 0]"), std::string::npos);
}

TEST(AnimationCli, FrameFlagsErrorsAreOneLine) {
    const std::string dir = test::scratch_dir();
    const auto expect = [&](const std::string& args, const std::string& line) {
        const test::CommandResult r = test::run_senca(args);
        EXPECT_EQ(r.exit_code, 2) << args;
        EXPECT_EQ(r.output, "senca: " + line + "\n") << args;
    };
    const std::string scene = quote(turntable());
    expect("render " + scene + " --frames 0:3 -o " + quote(dir + "/x.png"),
           dir + "/x.png: --frames 0:3 renders 4 frames: the output name needs a frame-number pattern, e.g. out-%04d.png");
    expect("render " + scene + " --frames 5:20 -o " + quote(dir + "/x-%d.png"),
           turntable() + ": --frames 5:20 is outside the scene's animation (frames 0..11)");
    expect("render " + scene + " --frame 12 -o " + quote(dir + "/x.png"),
           turntable() + ": --frame 12 is outside the scene's animation (frames 0..11)");
    expect("render " + scene + " --frames 3:1 -o " + quote(dir + "/x-%d.png"), "--frames: 3:1 ends before it starts");
    expect("render " + scene + " -o " + quote(dir + "/x-%04d.png"),
           dir + "/x-%04d.png: the output name has a frame-number pattern: give --frame N or --frames A:B");
    const std::string cornell = test::source_dir() + "/scenes/cornell-box.toml";
    expect("render " + quote(cornell) + " --frame 1 -o " + quote(dir + "/x.png"), cornell + ": --frame 1: the scene has no [animation]");
    EXPECT_TRUE(test::files_in(dir).empty());
}

// A scene file with an animation appended; the loader's error for it.
std::string error_of(const std::string& animation, const std::optional<int> frame = std::nullopt) {
    const std::string text = "[camera]\nposition = [0, 0, 5]\n\n[[light]]\ntype = \"spot\"\nposition = [0, 2, 0]\n"
                             "direction = [0, -1, 0]\n\n[[material]]\nname = \"red\"\n\n[[object]]\nmesh = \"cube\"\n\n" +
                             animation;
    const std::string path = test::write_file(test::scratch_dir(), "a.toml", text);
    LoadOptions options;
    options.frame = frame;
    try {
        load_scene(path, options);
    } catch (const InputError& e) {
        const std::string what = e.what();
        return what.substr(what.find(':', path.size()) == path.size() ? path.size() + 1 : 0);
    }
    return "no error";
}

TEST(AnimationErrors, BadAnimationsNameTheirLine) {
    // The appended animation starts on line 15.
    EXPECT_EQ(error_of("[animation]\nframs = 4\n"), "16: unknown key 'frams' in [animation]; did you mean 'frames'?");
    EXPECT_EQ(error_of("[animation]\nframes = 4\n[[animation.track]]\ntarget = \"camera.positon\"\nat = [0]\nvalues = [[0, 0, 1]]\n"),
              "18: 'target' \"camera.positon\": 'positon' of [camera] is not animated; did you mean 'position'?");
    EXPECT_EQ(error_of("[animation]\nframes = 4\n[[animation.track]]\ntarget = \"lihgt[0].diffuse\"\nat = [0]\nvalues = [[0, 0, 1]]\n"),
              "18: 'target' \"lihgt[0].diffuse\": unknown table 'lihgt'; did you mean 'light'?");
    EXPECT_EQ(error_of("[animation]\nframes = 4\n[[animation.track]]\ntarget = \"light[2].diffuse\"\nat = [0]\nvalues = [[0, 0, 1]]\n"),
              "18: 'target' \"light[2].diffuse\": the file has 1 [[light]] table (0..0)");
    EXPECT_EQ(error_of("[animation]\nframes = 4\n[[animation.track]]\ntarget = \"material[rde].shininess\"\nat = [0]\nvalues = [3]\n"),
              "18: 'target' \"material[rde].shininess\": no [[material]] is named 'rde'; did you mean 'red'?");
    EXPECT_EQ(error_of("[animation]\nframes = 4\n[[animation.track]]\ntarget = \"light[0].cutoff\"\nat = [0, 3]\nvalues = [30]\n"),
              "20: 'values' in [[animation.track]] has 1 value for 2 frames in 'at'");
    EXPECT_EQ(error_of("[animation]\nframes = 4\n[[animation.track]]\ntarget = \"light[0].cutoff\"\nat = [0, 3]\nvalues = [[1, 2, 3], 4]\n"),
              "20: 'values' of \"light[0].cutoff\" must be numbers");
    EXPECT_EQ(error_of("[animation]\nframes = 4\n[[animation.track]]\ntarget = \"light[0].cutoff\"\nat = [3, 0]\nvalues = [1, 2]\n"),
              "19: 'at' in [[animation.track]] must increase from key to key (3 then 0)");
    EXPECT_EQ(error_of("[animation]\nframes = 4\n[[animation.track]]\ntarget = \"light[0].cutoff\"\nat = [0]\nvalues = [1]\n"
                       "interpolation = \"cubic\"\n"),
              "21: 'interpolation' in [[animation.track]] must be \"linear\", \"catmull-rom\" or \"step\" (got \"cubic\")");
    EXPECT_EQ(error_of("[animation]\nstart = 1\n"), "16: [animation] needs both 'start' and 'end' (the first and last frames)");
    // An animated value out of range: the reader's own message at the track's line, with the frame.
    EXPECT_EQ(error_of("[animation]\nframes = 4\n[[animation.track]]\ntarget = \"light[0].cutoff\"\nat = [0, 3]\nvalues = [30, 120]\n", 3),
              "20: 'cutoff' in [[light]] must be in [0, 90] (got 120) (at frame 3)");
}

}  // namespace
