// Built-in primitives, each centred at the origin with exact normals, material id 0.
#pragma once

#include "scene/mesh.h"

namespace senca {

// Unit sphere by repeated 4-way subdivision of an icosahedron: 20 * 4^subdivisions triangles.
// subdivisions in [0, 8].
Mesh make_icosphere(int subdivisions);

// Unit sphere by latitude/longitude: `segments` around (>= 3) and `rings` from pole to pole
// (>= 2); 2 * segments * (rings - 1) triangles.
Mesh make_uv_sphere(int segments, int rings);

// Square [-1, 1] x [-1, 1] in the xz plane (y = 0), facing +y, as 2 * n * n triangles (n >= 1).
Mesh make_plane(int divisions = 1);

// Cube [-1, 1]^3 with a face normal per side (24 vertices, 12 triangles).
Mesh make_cube();

// Torus around the y axis: ring radius `major`, tube radius `minor` (0 < minor < major),
// `segments` around the ring and `sides` around the tube (both >= 3).
Mesh make_torus(float major, float minor, int segments, int sides);

// The Utah teapot (Newell 1975) from its 32 bicubic Bezier patches, each patch cut into
// tessellation x tessellation quads (tessellation in [1, 64]). Upright along +y, sitting on
// y = 0, about 3.15 units tall with the lid knob; normals from the patch derivatives.
Mesh make_teapot(int tessellation);

}  // namespace senca
