// Displacement mapping: real geometry from a height map. The triangles of a material with a
// displacement node are subdivided and their vertices moved along the normal, once, when the
// scene is loaded; both renderers then draw the displaced mesh as any other (Cook 1984,
// "Shade trees", the displacement shader; here on a uniformly subdivided mesh).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace senca {

// The most triangles the whole mesh may have after subdivision (16 Mi).
constexpr int64_t kMaxDisplacedTriangles = int64_t(16) << 20;
// The deepest subdivision: each level splits a triangle in 4, so 4^8 = 65536 per triangle.
constexpr int kMaxTessellationLevel = 8;
// The on-screen edge length a material with an MTL `disp` map is subdivided to: MTL has no
// tessellation statement, and a map on the mesh's own vertices would rarely show.
constexpr float kMtlDisplacementEdgePixels = 4.0f;

// Splits every triangle of the mesh into 4, `levels` times: the edge midpoints become vertices,
// one per edge (vertex pair), shared by the two triangles of the edge, so a closed mesh stays
// closed. A midpoint takes the mean of its edge's positions and texture coordinates and the
// renormalised mean of its normals (the vertices' own normals where the sum vanishes); the
// children keep their parent's material and textured flag. Tangents are cleared (compute them
// again for the new normals).
void subdivide_triangles(Mesh& mesh, int levels);

// The smallest level L in [0, 8] such that every edge of the material's triangles, projected by
// the camera onto the output image (width x height pixels), has pieces of at most edge_pixels
// pixels after L levels. A level splits an edge into halves, so L levels give the pieces between
// the points at k / 2^L along it; under perspective the longest piece is at one end (the
// projected speed along a line grows toward the eye), so both end pieces are measured. An edge
// with an end behind the eye (perspective, eye-space z >= 0) counts as long: level 8.
int tessellation_level_for_edges(const Mesh& mesh, uint32_t material, const Camera& camera, int width, int height,
                                 float edge_pixels);

// Where a material was defined, for the messages of apply_displacement: its file and line.
struct MaterialSource {
    std::string file;
    int line = 0;
};

// Displaces the triangles of every material with textures.displacement set, in world space,
// with the scene's camera and output size known:
//  1. the level: tessellation_level, else from tessellation_edge_pixels
//     (tessellation_level_for_edges, measured on the mesh before displacement), else 0 (the
//     mesh's own vertices);
//  2. the material's triangles are taken out of the mesh with their own copies of their
//     vertices (triangles of other materials keep theirs: a crack can open along the border)
//     and subdivided;
//  3. each vertex moves to p + d h, h = displacement_scale times the node's scalar value at the
//     vertex (its texture coordinate, its world position as the solid-texture position, a point
//     sample: what the renderers' ShadingPoint holds there) and d its unit normal. Vertices that
//     share a position (split at a crease or a texture seam) move along the renormalised mean of
//     their distinct normals, and by one height where their node values agree (within 1e-4), so
//     the surface does not tear; where a map disagrees with itself across a seam the copies
//     move apart;
//  4. normals are recomputed from the displaced faces (angle-weighted, Thuermer and Wuethrich
//     1998), shared by the vertices at one position whose normals agreed before (so smooth
//     surfaces and texture seams stay smooth, creases of the original stay creases), then the
//     tangents (scene/tangents.h).
// The displaced triangles follow the others in the mesh. Throws InputError at the material's
// source when the mesh would exceed kMaxDisplacedTriangles (an MTL material's automatic level
// is lowered to fit instead, with a warning) or a vertex would leave float range. sources is
// indexed by material; a material it lacks is named by its MTL `disp` statement, else by
// scene.source. Returns whether any triangle was displaced.
bool apply_displacement(Scene& scene, const std::vector<MaterialSource>& sources = {});

}  // namespace senca
