// Vertex normals from face normals, and the ways averaging goes wrong.
#pragma once

#include "scene/mesh.h"

namespace senca {

// How the face normals around a vertex are weighted in the average.
enum class NormalWeighting {
    Uniform,  // every face counts the same: skewed by uneven tessellation (the notes' "slabo povprečenje")
    Area,     // by face area (the unnormalised cross product)
    Angle,    // by the face's angle at the vertex (Thürmer and Wüthrich 1998): independent of tessellation
};

// Unit normal of triangle t (counter-clockwise front), or zero for a degenerate triangle.
Vec3 face_normal(const Mesh& mesh, size_t t);

// Replaces the mesh's normals by averages of its face normals. Vertices at equal positions
// are treated as one (so a mesh whose faces have separate vertices still smooths), and a
// face only joins the average at a corner when its normal is within crease_degrees of that
// corner's face normal; where the faces around a position fall into several such groups
// the vertex is split, so a cube with crease 30 keeps its sharp edges and a sphere is smooth.
// crease_degrees >= 180 smooths everything. Degenerate faces contribute nothing.
// A split vertex keeps its texture coordinate. Tangents are cleared, since they are built
// against the normals: call compute_tangents (scene/tangents.h) afterwards.
void compute_vertex_normals(Mesh& mesh, NormalWeighting weighting, float crease_degrees);

}  // namespace senca
