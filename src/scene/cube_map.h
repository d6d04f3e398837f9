// Cube-map environments: six square face images, converted when the scene is loaded to the
// latitude-longitude (equirectangular) map every renderer reads (scene/environment.h), so the
// path tracer's environment light and the rasterizer use it unchanged.
//
// Faces and their orientation are OpenGL's (The OpenGL 4.6 Core Profile Specification,
// section 8.13 "Cube Map Texture Selection", table 8.19): a direction r picks the face of its
// largest component (the major axis, ma), and the face's coordinates are
//
//   face   sc    tc    ma          s = (sc / |ma| + 1) / 2,  t = (tc / |ma| + 1) / 2
//   +x     -rz   -ry   rx
//   -x     +rz   -ry   rx
//   +y     +rx   +rz   ry
//   -y     +rx   -rz   ry
//   +z     +rx   -ry   rz
//   -z     -rx   -ry   rz
//
// with s along the image's columns (s = 0 the left edge) and t down its rows (t = 0 the first
// row of the file): the face images as files store them, top row first, which is how the
// usual sky-box image sets are made and uploaded. A face is filtered bilinearly and clamped at
// its edges (GL's CLAMP_TO_EDGE, without TEXTURE_CUBE_MAP_SEAMLESS).
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include <toml++/toml.h>

#include "core/image.h"
#include "core/math.h"

namespace senca {

enum class CubeFace { PositiveX, NegativeX, PositiveY, NegativeY, PositiveZ, NegativeZ };

// Where a direction meets the cube (table 8.19): the face, and (s, t) in [0, 1]^2 on it.
struct CubeCoordinate {
    CubeFace face;
    float s, t;
};
CubeCoordinate cube_coordinate(const Vec3& direction);

// The faces in OpenGL's order: px, nx, py, ny, pz, nz.
using CubeFaces = std::array<Image, 6>;

// What is wrong with six faces (not square, not all one size), or "" when they fit together.
std::string cube_faces_problem(const CubeFaces& faces);

// The equirectangular map of six square faces of N x N texels: 4N x 2N texels (the equator
// then has as many texels as the four faces around it), each the bilinear value of the faces
// in the direction of its centre (scene/environment.h's convention, without the rotation,
// which applies at lookup). Throws std::invalid_argument where cube_faces_problem finds one.
Image equirect_from_cube(const CubeFaces& faces);

// [environment] cube = ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"]: the six
// files (relative to `folder`; .hdr, .exr, .png or .jpg, 8-bit files sRGB) read and converted.
// InputError(scene_file, line, ...) at the offending entry: not an array of 6 file names, a
// missing or unreadable file, a negative or non-finite value, faces that are not square or
// differ in size.
Image read_cube_map(const toml::node& cube, const std::string& scene_file, const std::filesystem::path& folder);

}  // namespace senca
