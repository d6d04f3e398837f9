// Wavefront OBJ + MTL meshes: the geometry by senca's own reader (scene/obj_parser.h) or by
// tinyobjloader, the MTL files by tinyobjloader.
#pragma once

#include <string>
#include <vector>

#include "scene/material.h"
#include "scene/mesh.h"

namespace senca {

// A vertex per distinct (v, vt, vn) triple the faces use. Texcoords come from vt as the file
// has them: OBJ's v axis points up, so (0, 0) is the bottom-left of the image, as Mesh expects.
// When only some faces have vt, the others are marked untextured (Mesh::textured_triangles).
struct ObjModel {
    Mesh mesh;                        // polygons triangulated; normals from vn when every face has them
    std::vector<Material> materials;  // from the MTL files (Ka Kd Ks Ns Ke d and the texture maps,
                                      // Material::maps); mesh.material_ids index these
    bool normals_from_file = false;
    // What the loader tolerated: a missing MTL file, a missing texture map file (named with the
    // MTL file and line); never printed here.
    std::vector<std::string> warnings;
};

// The grey plastic given to faces without a material and to bare meshes:
// ambient 0.2, diffuse 0.6, specular 0.4, shininess 32, named "default".
Material default_material();

// Throws InputError naming the file (and line where it can be found) on bad input.
// The geometry is read by read_obj_geometry (scene/obj_parser.h) where it can, else by
// load_obj_in_full; the two give the same model, to the bit.
ObjModel load_obj(const std::string& path);

// The full path: every line checked (the messages, with their lines), then tinyobjloader. Slower,
// and it holds the whole text and tinyobjloader's arrays; it reads every file load_obj reads.
ObjModel load_obj_in_full(const std::string& path);

}  // namespace senca
