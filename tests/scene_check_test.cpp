// The last check of every loaded scene (scene/scene_check.h): the supported coordinate range,
// finite values where the renderers need them, the precision warning, the mesh's memory.
#include "scene/scene_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "core/error.h"
#include "scene/primitives.h"
#include "test_support.h"

namespace senca {
namespace {

// A scene of one sphere (radius 1) moved to `offset`, its camera 4 units from it.
Scene sphere_at(const Vec3& offset) {
    Scene scene;
    scene.source = "test.toml";
    scene.mesh = make_icosphere(3);
    transform_mesh(scene.mesh, Mat4::translate(offset));
    scene.mesh.material_ids.assign(scene.mesh.triangle_count(), 0);
    scene.materials.push_back(Material{});
    scene.camera.position = offset + Vec3{0, 0, 4};
    scene.camera.look_at = offset;
    return scene;
}

std::string message_of(Scene scene) {
    try {
        check_world_scene(scene);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

TEST(SceneCheck, CoordinateProblems) {
    EXPECT_FALSE(coordinate_problem(Vec3{1e18f, -1e18f, 0}));
    EXPECT_EQ(*coordinate_problem(Vec3{0, 1.1e18f, 0}),
              "is at (0, 1.1e+18, 0), outside the supported range (every coordinate within +-1e18)");
    EXPECT_EQ(*coordinate_problem(Vec3{0, std::nanf(""), 0}), "is NaN");
    EXPECT_EQ(*coordinate_problem(Vec3{-std::numeric_limits<float>::infinity(), 0, 0}), "(-inf, 0, 0) is infinite");
    EXPECT_EQ(*coordinate_problem(2e18f), "is 2e+18, outside the supported range (every coordinate within +-1e18)");
}

TEST(SceneCheck, WorldSpaceValuesOutOfRangeAreRefused) {
    EXPECT_EQ(message_of(sphere_at({0, 0, 0})), "no error");
    Scene far = sphere_at({0, 0, 0});
    far.mesh.positions[7] = {0, 0, -3e18f};
    EXPECT_EQ(message_of(far), "test.toml: vertex 7 of the world-space mesh is at (0, 0, -3e+18), outside the supported "
                               "range (every coordinate within +-1e18)");
    Scene normal = sphere_at({0, 0, 0});
    normal.mesh.normals[3] = {std::nanf(""), 0, 0};
    EXPECT_EQ(message_of(normal), "test.toml: the normal of vertex 3 of the world-space mesh is (nan, 0, 0), not a unit vector");
    Scene camera = sphere_at({0, 0, 0});
    camera.camera.position = {0, 0, 5e18f};
    EXPECT_EQ(message_of(camera), "test.toml: the camera position is at (0, 0, 5e+18), outside the supported range "
                                  "(every coordinate within +-1e18)");
    Scene light = sphere_at({0, 0, 0});
    light.lights.push_back(Light{});
    light.lights[0].position = {0, 2e19f, 0};
    EXPECT_EQ(message_of(light), "test.toml: the position of light 0 is at (0, 2e+19, 0), outside the supported range "
                                 "(every coordinate within +-1e18)");
    Scene colour = sphere_at({0, 0, 0});
    colour.materials[0].diffuse = {1, std::numeric_limits<float>::infinity(), 1};
    EXPECT_EQ(message_of(colour), "test.toml: the diffuse colour of material 'default' is (1, inf, 1), not finite");
}

// Floats are 1 apart at 1e7 (2^23 < 1e7 < 2^24): a unit sphere there has its vertices rounded to
// whole units, its triangles (edges of about 0.3) collapse. At 1e4 floats are 0.001 apart, 300
// steps along an edge: no warning.
TEST(SceneCheck, TrianglesSmallerThanTheFloatResolutionGetAWarning) {
    Scene near = sphere_at({1e4f, 0, 0});
    check_world_scene(near);
    EXPECT_TRUE(near.warnings.empty());
    Scene far = sphere_at({1e7f, 0, 0});
    check_world_scene(far);
    ASSERT_EQ(far.warnings.size(), 1u);
    EXPECT_NE(far.warnings[0].find("test.toml: "), std::string::npos) << far.warnings[0];
    EXPECT_NE(far.warnings[0].find(" of 1280 triangles are shorter than 16 float steps, e.g. triangle "), std::string::npos)
        << far.warnings[0];
    EXPECT_NE(far.warnings[0].find("where floats are 1 apart: their vertices are rounded to that grid; move the scene "
                                   "nearer the origin"),
              std::string::npos)
        << far.warnings[0];
}

TEST(SceneCheck, TheMeshAndTheImageAgainstTheMemoryBudget) {
    // 1280 triangles x 192 bytes = 240 KiB; an image of 640 x 480 x 48 bytes = 14.1 MiB.
    setenv("SENCA_MEMORY_BUDGET_MIB", "1", 1);
    Scene scene = sphere_at({0, 0, 0});
    scene.output.width = 64, scene.output.height = 48;
    EXPECT_EQ(message_of(scene), "no error");
    scene.mesh = make_icosphere(5);  // 20480 triangles: 3.8 MiB
    scene.mesh.material_ids.assign(scene.mesh.triangle_count(), 0);
    EXPECT_EQ(message_of(scene), "test.toml: the mesh of 20480 triangles would take 3.8 MiB of memory, over the budget of "
                                 "1.0 MiB (SENCA_MEMORY_BUDGET_MIB); use a coarser mesh, fewer subdivisions or a lower "
                                 "tessellation level");
    Scene image = sphere_at({0, 0, 0});
    EXPECT_EQ(message_of(image), "test.toml: an image of 640 x 480 pixels would take 15 MiB of memory, over the budget of "
                                 "1.0 MiB (SENCA_MEMORY_BUDGET_MIB); lower [output] width and height (or --size)");
    unsetenv("SENCA_MEMORY_BUDGET_MIB");
}

}  // namespace
}  // namespace senca
