// Built-in primitives, each centred at the origin with exact normals, texture coordinates in
// [0, 1]^2 (the icosphere's u goes a little past 1, below) and material id 0. Where the texture
// wraps (a seam) the vertices are split, so no triangle interpolates back across the image.
#pragma once

#include "scene/mesh.h"

namespace senca {

// Unit sphere by repeated 4-way subdivision of an icosahedron: 20 * 4^subdivisions triangles,
// 10 * 4^subdivisions + 2 distinct positions. subdivisions in [0, 8]. Texcoords: the spherical
// projection about +y (spherical_texcoord in scene/texcoords.h). No chain of edges follows the
// u = 0 meridian, so the triangles across it take copies of their vertices on the u < 0.5 side
// at u + 1 (at most 1 + 0.2 / 2^subdivisions): the same point of a repeating texture. Each pole
// vertex (from level 1 on) has a copy per triangle at the triangle's mean u.
Mesh make_icosphere(int subdivisions);

// Unit sphere by latitude/longitude: `segments` around (>= 3) and `rings` from pole to pole
// (>= 2); 2 * segments * (rings - 1) triangles. Texcoords u = longitude, v = latitude, the same
// formula as the icosphere (spherical_texcoord): (segments + 1) vertices per ring (the seam
// twice) and one per triangle at each pole: 2 segments + (segments + 1)(rings - 1) vertices.
Mesh make_uv_sphere(int segments, int rings);

// Square [-1, 1] x [-1, 1] in the xz plane (y = 0), facing +y, as 2 * n * n triangles (n >= 1).
// Texcoords [0, 1]^2 across it: u = (x + 1) / 2, v = (1 - z) / 2 (v up toward -z).
Mesh make_plane(int divisions = 1);

// Cube [-1, 1]^3 with a face normal per side (24 vertices, 12 triangles), each face [0, 1]^2;
// the sides upright (v along +y), the top with v along -z, the bottom with v along +z.
Mesh make_cube();

// Torus around the y axis: ring radius `major`, tube radius `minor` (0 < minor < major),
// `segments` around the ring and `sides` around the tube (both >= 3). Texcoords: u around the
// ring, v around the tube (from the outer equator over the top); (segments + 1)(sides + 1)
// vertices, the seams twice.
Mesh make_torus(float major, float minor, int segments, int sides);

// The Utah teapot (Newell 1975) from its 32 bicubic Bezier patches, each patch cut into
// tessellation x tessellation quads (tessellation in [1, 64]). Upright along +y, sitting on
// y = 0, about 3.15 units tall with the lid knob; normals from the patch derivatives. Texcoords
// are each patch's own Bezier parameters, [0, 1]^2 per patch (see teapot.cpp for the orientation),
// so vertices on patch edges appear once per patch.
Mesh make_teapot(int tessellation);

}  // namespace senca
