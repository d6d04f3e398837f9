// Vertex colours drawn as the diffuse colour: what a mesh's colours (scene/mesh.h colors) do.
//
// The colour c interpolated at the point multiplies the material's diffuse and ambient
// reflectance, p_d' = p_d c and p_a' = p_a c, and nothing else (three.js's `vertexColors`, glTF's
// COLOR_0 times the base colour; with a white material OpenGL's
// glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE)). The product is a texture node,
// diffuse = scale(the diffuse node or constant, vertex-color) and ambient alike (texture/node.h
// VertexColorNode), so it goes through the textured-material paths of every backend: flat at the
// centroid (or the provoking vertex), Gouraud at the vertices, Phong at every sample, the path
// tracer at the hit, the GL backend as a vertex attribute.
#pragma once

#include <vector>

#include "scene/material.h"
#include "scene/mesh.h"

namespace senca {

// The material with its diffuse and ambient multiplied by the vertex colour, named
// "NAME (vertex colours)".
Material vertex_colored_material(const Material& material);

// Gives the triangles of `mesh` that have a vertex colour other than white the vertex-coloured
// variant of their material (one per material, appended to `materials`); a triangle whose three
// colours are white keeps its own (multiplying by white changes nothing). A mesh without
// colours is left as it is.
void apply_vertex_colors(Mesh& mesh, std::vector<Material>& materials);

}  // namespace senca
