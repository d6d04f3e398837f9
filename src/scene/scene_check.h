// The last check of every loaded scene, whatever its source: the values the renderers compute
// with are finite and inside the range float arithmetic (and Embree) can handle, and the scene
// fits the memory budget (core/memory_budget.h). The loaders check what they read, with the
// file and line; this check sits where the world-space mesh is final (after node and object
// transforms and displacement), so no source can bypass it.
#pragma once

#include <optional>
#include <string>

#include "core/math.h"
#include "scene/scene.h"

namespace senca {

// The supported coordinate range: every world-space coordinate (vertex, camera, light) and every
// texture coordinate within +-1e18. Embree refuses rays whose origin has a coordinate beyond
// 1.8e18 (an assertion that aborts), and within 1e18 the squared length of the difference of two
// points, 3 (2e18)^2 = 1.2e37, stays inside float range (3.4e38), so every distance and dot
// product the renderers take is finite.
constexpr float kMaxCoordinate = 1e18f;
inline const char* kCoordinateRangeText = "every coordinate within +-1e18";

// The largest colour component (of a light, a material, the environment, the background, the
// fog) and the largest environment intensity and fog density: bright lights are 1e6 times a
// reflectance of 1 and still far from float overflow (3.4e38) when they are multiplied by a
// few reflectances and summed over many samples.
constexpr float kMaxColour = 1e6f;

// Why a point cannot be used ("is NaN", "is infinite", "(1e+30, 0, 0) is outside the supported
// range (every coordinate within +-1e18)"), or nothing when it can.
std::optional<std::string> coordinate_problem(const Vec3& p);
std::optional<std::string> coordinate_problem(float c);

// A point as messages show it: "(0, 1, -1e+30)".
std::string point_text(const Vec3& p);

// Throws InputError(scene.source, 0, ...) for a non-finite or out-of-range vertex position,
// normal, texture coordinate or tangent, camera, light, colour or fog value, and for a mesh or
// an output image over the memory budget. Adds a warning when many triangles are smaller than
// the float resolution at their distance from the origin (their shape is lost to rounding).
void check_world_scene(Scene& scene, bool passes = false);  // passes: the output with --passes

// Why the output image (width x height pixels, with the four --passes images when `passes`) does
// not fit the memory budget, or nothing when it does.
std::optional<std::string> output_memory_problem(const OutputSettings& output, bool passes);
// The output image (width x height pixels, with the four --passes images when `passes`) against
// the memory budget: InputError naming the size and the setting to lower.
void check_output_memory(const Scene& scene, bool passes);

}  // namespace senca
