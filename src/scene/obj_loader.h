// Wavefront OBJ + MTL meshes, parsed by tinyobjloader.
#pragma once

#include <string>
#include <vector>

#include "scene/material.h"
#include "scene/mesh.h"

namespace senca {

struct ObjModel {
    Mesh mesh;                        // polygons triangulated; normals from vn when every face has them
    std::vector<Material> materials;  // from the MTL files (Ka Kd Ks Ns Ke d); mesh.material_ids index these
    bool normals_from_file = false;
    std::vector<std::string> warnings;  // what tinyobjloader tolerated (a missing MTL file); never printed here
};

// The grey plastic given to faces without a material and to bare meshes:
// ambient 0.2, diffuse 0.6, specular 0.4, shininess 32, named "default".
Material default_material();

// Throws InputError naming the file (and line where it can be found) on bad input.
ObjModel load_obj(const std::string& path);

}  // namespace senca
