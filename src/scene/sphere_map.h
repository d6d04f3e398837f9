// Sphere-map environments (a mirror ball's picture), converted when a scene is loaded to the
// latitude-longitude (equirectangular) map the renderers read (scene/environment.h), so one
// EnvironmentMap serves every kind of environment.
//
// The parameterisation is OpenGL's GL_SPHERE_MAP texture generation (The OpenGL Graphics
// System 2.1, section 2.11.4 "Generating Texture Coordinates", equations 2.19 and 2.20): a unit
// reflection direction r (eye coordinates, the viewer looking along -z with +y up) is looked up at
//
//     m = 2 sqrt(r_x^2 + r_y^2 + (r_z + 1)^2),   s = r_x / m + 1/2,   t = r_y / m + 1/2,
//
// so the map's centre shows +z (back toward the viewer), its rim -z, and the disc of radius 1/2
// about (1/2, 1/2) holds every direction. The map is taken in world space (as if photographed
// from +z along -z, +y up: the usual fixed-environment use of a sphere map). s runs along the
// image's columns (0 the left edge) and t up its rows (t = 0 the bottom row, as OpenGL's t axis
// points up; an upright photograph of a mirror ball, top row first in the file, is the right
// way up). The lookup is bilinear between texel centres, clamped at the edges; directions within
// half a texel of -z (where m reaches 0 and the rim is one point) take the rim's texel there.
#pragma once

#include "core/image.h"
#include "core/math.h"

namespace senca {

// (s, t) of a unit direction by equations 2.19 and 2.20 (s, t in [0, 1]; -z itself: (1/2, 0)).
Vec2 sphere_map_coordinate(const Vec3& direction);

// The equirectangular map of a sphere map of W x H texels: 2N x N texels, N = max(W, H), each
// the bilinear value of the sphere map in the direction of its centre (no rotation).
Image equirect_from_sphere_map(const Image& sphere);

}  // namespace senca
