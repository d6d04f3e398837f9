// glTF node animations (scene/gltf_animation.h): STEP, LINEAR (slerp for rotations) and
// CUBICSPLINE channels against values worked by hand, the loader posing nodes under their
// parents, the choice of animation, broken animations (errors when played, warnings otherwise),
// and the frames of a bare model and of a scene file on the command line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "scene/gltf_animation.h"
#include "scene/gltf_loader.h"
#include "scene/scene_loader.h"
#include "test_support.h"

using namespace senca;
using json = nlohmann::json;

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }
std::string mobile() { return test::source_dir() + "/scenes/assets/mobile.gltf"; }
std::string mobile_scene() { return test::source_dir() + "/scenes/gltf-animation.toml"; }

GltfChannel channel(GltfChannelPath path, GltfInterpolation interpolation, std::vector<float> times, std::vector<float> values) {
    GltfChannel c;
    c.node = 0;
    c.path = path;
    c.interpolation = interpolation;
    c.times = std::move(times);
    c.values = std::move(values);
    return c;
}

// The centre of the bounds of the triangles of material `material` (each of mobile.gltf's nodes
// has a material of its own: 0 plinth, 1 arm, 2 the red bob, 3 the blue grower), and their size.
struct Box {
    Vec3 centre, size;
};
Box box_of(const Mesh& mesh, uint32_t material) {
    Bounds b;
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
        if (mesh.material_ids[t] == material)
            for (int k = 0; k < 3; ++k) b.add(mesh.positions[mesh.indices[3 * t + size_t(k)]]);
    return {b.center(), b.extent()};
}
void expect_near(const Vec3& a, const Vec3& b, float tolerance, const std::string& what) {
    EXPECT_NEAR(a.x, b.x, tolerance) << what;
    EXPECT_NEAR(a.y, b.y, tolerance) << what;
    EXPECT_NEAR(a.z, b.z, tolerance) << what;
}

GltfModel mobile_at(double seconds) {
    GltfPose pose;
    pose.time = seconds;
    return load_gltf(mobile(), pose);
}

json mobile_json() {
    std::ifstream in(mobile());
    return json::parse(in);
}
std::string write_json(const json& j, const std::string& name) {
    return test::write_file(test::scratch_dir(), name, j.dump());
}

TEST(GltfChannel, LinearBetweenKeysAndHeldOutsideThem) {
    const GltfChannel c = channel(GltfChannelPath::Translation, GltfInterpolation::Linear, {0, 1, 3}, {0, 0, 0, 2, 4, -2, 2, 0, 0});
    using V = std::array<double, 4>;
    EXPECT_EQ(sample_channel(c, 0.5), (V{1, 2, -1, 0}));
    EXPECT_EQ(sample_channel(c, 2.0), (V{2, 2, -1, 0}));  // halfway between the keys at 1 and 3 s
    EXPECT_EQ(sample_channel(c, -1.0), (V{0, 0, 0, 0}));  // before the first key: its value
    EXPECT_EQ(sample_channel(c, 5.0), (V{2, 0, 0, 0}));   // after the last: its value
    EXPECT_EQ(sample_channel(c, 1.0), (V{2, 4, -2, 0}));  // on a key: that key
}

TEST(GltfChannel, StepHoldsTheEarlierKey) {
    const GltfChannel c = channel(GltfChannelPath::Scale, GltfInterpolation::Step, {0, 1}, {0.3f, 0.3f, 0.3f, 0.5f, 0.5f, 0.5f});
    EXPECT_FLOAT_EQ(float(sample_channel(c, 0.999)[0]), 0.3f);
    EXPECT_FLOAT_EQ(float(sample_channel(c, 1.0)[0]), 0.5f);
}

TEST(GltfChannel, SlerpTurnsAtAConstantRateAlongTheShorterArc) {
    const double s45 = std::sin(M_PI / 4), c45 = std::cos(M_PI / 4);
    // A quarter turn about +y: a third of the way is a 30-degree turn (half angle 15 degrees).
    const GltfChannel quarter = channel(GltfChannelPath::Rotation, GltfInterpolation::Linear, {0, 3},
                                        {0, 0, 0, 1, 0, float(s45), 0, float(c45)});
    const std::array<double, 4> q = sample_channel(quarter, 1.0);
    EXPECT_NEAR(q[0], 0, 1e-12);
    EXPECT_NEAR(q[1], std::sin(M_PI / 12), 1e-7);  // the keys are floats
    EXPECT_NEAR(q[3], std::cos(M_PI / 12), 1e-7);
    // The same turn with the second key written as its negation (the same rotation): still the
    // 45-degree halfway point, not the long way round.
    const GltfChannel negated = channel(GltfChannelPath::Rotation, GltfInterpolation::Linear, {0, 2},
                                        {0, 0, 0, 1, 0, -float(s45), 0, -float(c45)});
    const std::array<double, 4> h = sample_channel(negated, 1.0);
    EXPECT_NEAR(h[1], std::sin(M_PI / 8), 1e-7);
    EXPECT_NEAR(h[3], std::cos(M_PI / 8), 1e-7);
    // Equal keys: no division by sin(0).
    const GltfChannel still = channel(GltfChannelPath::Rotation, GltfInterpolation::Linear, {0, 1}, {0, 0, 0, 2, 0, 0, 0, 2});
    EXPECT_EQ(sample_channel(still, 0.5), (std::array<double, 4>{0, 0, 0, 1}));  // and normalised
}

TEST(GltfChannel, CubicSplineIsTheHermiteCurveOfItsValuesAndTangents) {
    // Keys at 0 and 2 s (dt = 2): values 0 and 1, key 0's out-tangent 0.5, key 1's in-tangent
    // -0.25 (x only). At t = 1 (u = 1/2): h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8, so
    // p = 1/8 * 2 * 0.5 + 1/2 * 1 - 1/8 * 2 * (-0.25) = 0.6875.
    const GltfChannel c = channel(GltfChannelPath::Translation, GltfInterpolation::CubicSpline, {0, 2},
                                  {9, 0, 0, 0, 0, 0, 0.5f, 0, 0,     // key 0: in-tangent (unused), value, out-tangent
                                   -0.25f, 0, 0, 1, 0, 0, 9, 0, 0});  // key 1: in-tangent, value, out-tangent (unused)
    EXPECT_DOUBLE_EQ(sample_channel(c, 1.0)[0], 0.6875);
    EXPECT_DOUBLE_EQ(sample_channel(c, 0.0)[0], 0.0);
    EXPECT_DOUBLE_EQ(sample_channel(c, 2.0)[0], 1.0);
    // Zero tangents ease in and out: at u = 1/4 the value is h01 = -2/64 + 3/16 = 0.15625 of the way.
    const GltfChannel eased = channel(GltfChannelPath::Translation, GltfInterpolation::CubicSpline, {0, 4},
                                      {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 8, 0, 0, 0, 0, 0});
    EXPECT_DOUBLE_EQ(sample_channel(eased, 1.0)[0], 8 * 0.15625);
}

TEST(GltfPosing, NodesArePosedAtTheTimeUnderTheirAnimatedParents) {
    // At 0.5 s the arm (at (0, 0.6, 0)) has turned 90 degrees about +y, which takes +x to -z; the
    // bob's own translation is (1.2, y, 0) with y eased from 0.35 to 1.0 over 0..1 s with zero
    // tangents: at u = 1/2 halfway, 0.675. So it sits at (0, 0.6 + 0.675, -1.2), 0.4 wide.
    const GltfModel half = mobile_at(0.5);
    const Box bob = box_of(half.mesh, 2);
    expect_near(bob.centre, {0, 1.275f, -1.2f}, 1e-5f, "bob at 0.5 s");
    expect_near(bob.size, {0.4f, 0.4f, 0.4f}, 1e-5f, "bob's size");
    const Box arm = box_of(half.mesh, 1);
    expect_near(arm.size, {0.15f, 0.1f, 2.8f}, 1e-5f, "the arm turned a quarter");
    // The grower (-1.2, 0.5, 0) under the arm: 0.3 wide until 1 s (STEP), 0.5 after; at 1.5 s the
    // arm has turned 270 degrees, which takes -x to -z.
    expect_near(box_of(half.mesh, 3).size, {0.3f, 0.3f, 0.3f}, 1e-5f, "grower before 1 s");
    const Box grown = box_of(mobile_at(1.5).mesh, 3);
    expect_near(grown.centre, {0, 1.1f, -1.2f}, 1e-5f, "grower at 1.5 s");
    expect_near(grown.size, {0.5f, 0.5f, 0.5f}, 1e-5f, "grower after 1 s");
    // The plinth is not animated.
    expect_near(box_of(half.mesh, 0).size, {2, 0.2f, 2}, 1e-6f, "plinth");
    // After the last key the last pose holds: a whole turn, the bob back down.
    expect_near(box_of(mobile_at(7.0).mesh, 2).centre, {1.2f, 0.95f, 0}, 1e-5f, "bob after the end");
}

TEST(GltfPosing, WithoutATimeTheNodesStandAsWritten) {
    const GltfModel model = load_gltf(mobile());
    ASSERT_EQ(model.animations.size(), 1u);
    EXPECT_EQ(model.animations[0].name, "swing");
    EXPECT_EQ(model.animations[0].channels.size(), 3u);
    EXPECT_DOUBLE_EQ(model.animations[0].duration(), 2.0);
    expect_near(box_of(model.mesh, 2).centre, {1.2f, 0.95f, 0}, 1e-6f, "bob as written");
    expect_near(box_of(model.mesh, 3).size, {0.3f, 0.3f, 0.3f}, 1e-6f, "grower as written");
    EXPECT_TRUE(model.warnings.empty());
}

TEST(GltfPosing, AnAnimationIsChosenByNameOrIndexAndAMissingOneIsNamed) {
    GltfPose by_name;
    by_name.time = 0.5;
    by_name.animation_name = "swing";
    EXPECT_EQ(load_gltf(mobile(), by_name).mesh.positions, mobile_at(0.5).mesh.positions);
    GltfPose missing = by_name;
    missing.animation_name = "walk";
    try {
        load_gltf(mobile(), missing);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), mobile() + ": no animation 'walk' (the file's animations: 'swing')");
    }
    GltfPose index = by_name;
    index.animation_name.clear();
    index.animation_index = 1;
    EXPECT_THROW(load_gltf(mobile(), index), InputError);
}

// A copy of mobile.gltf changed by `edit`, loaded posed at 0.5 s (played) and as written.
struct Outcome {
    std::string played_error;             // empty: no error
    std::vector<std::string> warnings;    // of the load as written
    std::string static_error;
};
Outcome broken(const std::function<void(json&)>& edit) {
    json j = mobile_json();
    edit(j);
    const std::string path = write_json(j, "broken.gltf");
    Outcome out;
    try {
        GltfPose pose;
        pose.time = 0.5;
        load_gltf(path, pose);
    } catch (const InputError& e) {
        out.played_error = e.what();
    }
    try {
        out.warnings = load_gltf(path).warnings;
    } catch (const InputError& e) {
        out.static_error = e.what();
    }
    return out;
}

TEST(GltfPosing, BrokenAnimationsAreErrorsWhenPlayedAndWarningsOtherwise) {
    const auto check = [](const std::function<void(json&)>& edit, const std::string& message) {
        const Outcome o = broken(edit);
        EXPECT_NE(o.played_error.find(": " + message), std::string::npos) << o.played_error;
        EXPECT_TRUE(o.static_error.empty()) << o.static_error;
        ASSERT_FALSE(o.warnings.empty());
        EXPECT_NE(o.warnings.back().find(message), std::string::npos) << o.warnings.back();
        EXPECT_NE(o.warnings.back().find("the animation is not played, so it is skipped"), std::string::npos);
    };
    // Five rotation keys for the two key times of the grower's sampler.
    check([](json& j) { j["animations"][0]["samplers"][0]["input"] = j["animations"][0]["samplers"][2]["input"]; },
          "animations[0].samplers[0].output: 5 values for 2 keys (LINEAR needs 1 per key)");
    // A rotation read from the bob's three-component values.
    check([](json& j) { j["animations"][0]["samplers"][0]["output"] = j["animations"][0]["samplers"][1]["output"]; },
          "animations[0].samplers[0].output: accessor 7 has 3 components, expected 4");
    check([](json& j) { j["animations"][0]["channels"][1]["target"]["node"] = 40; },
          "animations[0].channels[1].target.node 40 does not exist");
    // Key times that do not increase: the rotation keys' floats read as times (0, 0, 0, 1, 0).
    check([](json& j) {
              json times = j["accessors"][j["animations"][0]["samplers"][0]["output"].get<int>()];
              times["type"] = "SCALAR";
              times["min"] = {0};
              times["max"] = {1};
              j["accessors"].push_back(times);
              j["animations"][0]["samplers"][0]["input"] = j["accessors"].size() - 1;
          },
          "animations[0].samplers[0].input: key times must increase strictly (key 1 at 0.000000 s after 0.000000 s)");
    // An animated node must not have a matrix (glTF 2.0 section 3.5.3).
    check([](json& j) {
              j["nodes"][1].erase("translation");
              j["nodes"][1].erase("scale");
              j["nodes"][1]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0.6, 0, 1};
          },
          "animations[0].channels[0]: node 1 is animated but has a 'matrix'");
}

TEST(GltfPosing, MorphWeightsAreSkippedWithAWordWhenPlayed) {
    const Outcome o = broken([](json& j) { j["animations"][0]["channels"][2]["target"]["path"] = "weights"; });
    EXPECT_TRUE(o.played_error.empty()) << o.played_error;
    EXPECT_TRUE(o.warnings.empty());  // as written nothing is played, so nothing is said
    GltfPose pose;
    pose.time = 1.5;
    json j = mobile_json();
    j["animations"][0]["channels"][2]["target"]["path"] = "weights";
    const GltfModel played = load_gltf(write_json(j, "weights.gltf"), pose);
    ASSERT_EQ(played.warnings.size(), 1u);
    EXPECT_EQ(played.warnings[0], "animations[0].channels[2]: morph target weights are not animated by senca (the channel is skipped)");
    expect_near(box_of(played.mesh, 3).size, {0.3f, 0.3f, 0.3f}, 1e-6f, "the grower keeps its written scale");
}

TEST(GltfFrames, ABareModelPlaysItsFirstAnimationAt24FramesPerSecond) {
    LoadOptions frame12;
    frame12.frame = 12;  // 0.5 s
    const Scene scene = load_scene(mobile(), frame12);
    expect_near(box_of(scene.mesh, 2).centre, {0, 1.275f, -1.2f}, 1e-5f, "bob at frame 12");
    // Every frame is framed alike: the camera frames the model's bounds over the whole animation.
    LoadOptions frame30;
    frame30.frame = 30;
    const Scene later = load_scene(mobile(), frame30);
    EXPECT_EQ(later.camera.position.x, scene.camera.position.x);
    EXPECT_EQ(later.camera.position.z, scene.camera.position.z);
    EXPECT_EQ(later.camera.look_at.y, scene.camera.look_at.y);
    const std::optional<Animation> animation = read_scene_animation(mobile());
    ASSERT_TRUE(animation);
    EXPECT_EQ(animation->start, 0);
    EXPECT_EQ(animation->end, 48);
    EXPECT_EQ(animation->fps, 24);
}

TEST(GltfFrames, TheCommandRendersAModelsFramesAndSaysWhatIsWrong) {
    const std::string dir = test::scratch_dir();
    const std::string common = " --size 64x48 --quiet";
    test::CommandResult r = test::run_senca("render " + quote(mobile()) + " --frames 11:13 -o " + quote(dir + "/f-%02d.png") + common);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(test::files_in(dir), (std::vector<std::string>{"f-11.png", "f-12.png", "f-13.png"}));
    r = test::run_senca("render " + quote(mobile()) + " --frame 12 -o " + quote(dir + "/one.png") + common);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(test::read_bytes(dir + "/one.png"), test::read_bytes(dir + "/f-12.png"));
    EXPECT_NE(test::read_bytes(dir + "/f-11.png"), test::read_bytes(dir + "/f-12.png"));
    r = test::run_senca("info " + quote(mobile()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("animation:  frames 0..48 (49 at 24 fps"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("model mobile.gltf            'swing': 3 channels, 2 s"), std::string::npos) << r.output;

    const auto refused = [&](const std::string& args, const std::string& line) {
        const test::CommandResult e = test::run_senca(args);
        EXPECT_EQ(e.exit_code, 2) << args;
        EXPECT_EQ(e.output, "senca: " + line + "\n") << args;
    };
    refused("render " + quote(mobile()) + " --frame 49 -o " + quote(dir + "/x.png"),
            mobile() + ": --frame 49 is outside the model's animation 'swing' (frames 0..48 at 24 fps)");
    refused("render " + quote(mobile()) + " --frames 40:60 -o " + quote(dir + "/x-%d.png"),
            mobile() + ": --frames 40:60 is outside the scene's animation (frames 0..48)");
    const std::string cube = test::write_file(dir, "cube.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    refused("render " + quote(cube) + " --frame 2 -o " + quote(dir + "/x.png"),
            cube + ": --frame 2: the mesh has no animation (senca plays glTF models' animations and scene files' [animation])");
    EXPECT_FALSE(test::file_exists(dir + "/x.png"));
}

// scenes/gltf-animation.toml with its [[object]] of the model changed to `object_keys`.
std::string mobile_scene_with(const std::string& object_keys, const std::string& more = "") {
    std::ifstream in(mobile_scene());
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "mesh = \"assets/mobile.gltf\"\nanimation = \"swing\"";
    const size_t at = text.find(from.substr(0, from.find('\n')));
    const size_t end = text.find("translate", at);
    text.replace(at, end - at, "mesh = \"" + mobile() + "\"\n" + object_keys + "\n");
    text += more;
    return test::write_file(test::scratch_dir(), "scene.toml", text);
}

// The model's red bob in a scene: its material is "red", or "red 2" where the scene has one.
Box bob_of(const Scene& scene) {
    for (size_t m = 0; m < scene.materials.size(); ++m)
        if (scene.materials[m].name == "red") return box_of(scene.mesh, uint32_t(m));
    ADD_FAILURE() << "no material 'red'";
    return {};
}

TEST(GltfFrames, ASceneFilePlaysItsModelsAtFrameOverFps) {
    // Frame 12 at 24 fps is 0.5 s; the object is lifted by 0.1.
    LoadOptions frame12;
    frame12.frame = 12;
    expect_near(bob_of(load_scene(mobile_scene(), frame12)).centre, {0, 1.375f, -1.2f}, 1e-5f, "bob in the scene");
    // animation = false: the model as written in every frame (an orbit animates the frames then;
    // without it the [animation] would animate nothing, an error).
    const std::string still = mobile_scene_with("animation = false", "\n[animation.orbit]\ncenter = [0, 0.7, 0]\n");
    expect_near(bob_of(load_scene(still, frame12)).centre, {1.2f, 1.05f, 0}, 1e-5f, "bob not played");
    EXPECT_THROW(load_scene(mobile_scene_with("animation = false"), frame12), InputError);
    // By index, as by name.
    const std::string by_index = mobile_scene_with("animation = 0");
    expect_near(bob_of(load_scene(by_index, frame12)).centre, {0, 1.375f, -1.2f}, 1e-5f, "bob by index");
    const test::CommandResult r = test::run_senca("info " + quote(mobile_scene()));
    EXPECT_NE(r.output.find("model assets/mobile.gltf     'swing': 3 channels, 2 s"), std::string::npos) << r.output;
}

TEST(GltfFrames, ASceneFilesAnimationChoicesAreCheckedAtTheirLine) {
    const std::string walk = mobile_scene_with("animation = \"walk\"");
    LoadOptions frame1;
    frame1.frame = 1;
    try {
        load_scene(walk, frame1);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), walk);
        EXPECT_GT(e.line(), 0);
        EXPECT_NE(e.message().find("no animation 'walk' (the file's animations: 'swing')"), std::string::npos) << e.what();
    }
    const std::string wrong_type = mobile_scene_with("animation = 1.5");
    EXPECT_THROW(load_scene(wrong_type, frame1), InputError);
    const std::string on_a_sphere = test::write_file(test::scratch_dir(), "sphere.toml",
                                                     "[[object]]\nmesh = \"sphere\"\nanimation = \"swing\"\n");
    try {
        load_scene(on_a_sphere);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 3);
        EXPECT_NE(e.message().find("applies to glTF models"), std::string::npos) << e.what();
    }
}

}  // namespace
