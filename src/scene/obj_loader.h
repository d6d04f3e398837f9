// Wavefront OBJ + MTL meshes, parsed by tinyobjloader.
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
ObjModel load_obj(const std::string& path);

}  // namespace senca
