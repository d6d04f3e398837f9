// Per-vertex tangent frames from positions and texture coordinates, for tangent-space (normal and
// bump) maps.
#pragma once

#include "scene/mesh.h"

namespace senca {

// Replaces mesh.tangents by per-vertex tangents (see Mesh for the (t, w) convention):
//  - per triangle, the tangent T = dp/du and bitangent B = dp/dv solved from its edges and their
//    texcoord differences (Lengyel 2001, "Computing tangent space basis vectors for an arbitrary
//    mesh"): [T B] = [e1 e2] [du1 du2; dv1 dv2]^-1;
//  - at each corner T projected into the plane of the vertex normal, normalised, and summed
//    weighted by the triangle's angle at that corner (as MikkTSpace does); the unit B likewise,
//    for its side of the plane only;
//  - t = the sum made orthogonal to the normal (Gram-Schmidt) and normalised; w = +1 where
//    cross(n, t) agrees with the summed bitangent, -1 where the uv are mirrored.
// Triangles without texcoords, of zero area or with degenerate uv (collinear texcoords) are
// skipped; a vertex none of whose triangles counts gets orthogonal_tangent(n).
// Needs normals (computed first); a mesh without texcoords gets no tangents (cleared).
void compute_tangents(Mesh& mesh);

// Some unit vector orthogonal to the unit normal n, w = +1: for vertices with no usable uv.
// Built from the coordinate axis least aligned with n, so it is well conditioned for any n.
Vec4 orthogonal_tangent(const Vec3& n);

}  // namespace senca
