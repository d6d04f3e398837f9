// Meshes in the formats assimp reads (Debian libassimp-dev 5.2): PLY, STL, Collada, FBX, 3DS,
// OFF, and the others its importers know, as a bare input and as `[[object]] mesh = ...`. OBJ
// stays on tinyobjloader and glTF on tinygltf (their semantics are tested exactly); every other
// extension assimp claims comes here.
//
// What is taken: every mesh of every node under its node transforms (the product down from the
// root), triangulated; points and lines are dropped (a warning says how many); normals where
// every mesh has them (else the loader computes them); the first texture-coordinate channel;
// the first vertex-colour set (linear RGB, alpha not read: Mesh::colors, drawn as
// scene/vertex_colors.h says); each material's diffuse, specular, ambient and emissive colours
// and shininess (assimp's AI_MATKEY_* keys; a format without materials gets assimp's default
// grey; a material with a specular colour but no shininess, as PLY's and STL's default ones, has
// no highlight; a material without a diffuse colour of its own is white where a mesh with vertex
// colours uses it, so that the colours show as they are), and its diffuse, specular, emissive,
// normal and bump textures as the same image nodes an MTL file's maps become
// (scene/mtl_textures.h): image files, or images the file holds (assimp's embedded textures,
// "*0" or by name: PNG or JPEG bytes, TGA or BMP ones where the file says so, or uncompressed
// BGRA texels). An embedded reference to an image the file lacks, or one that cannot be decoded,
// is a warning and the map is left out.
#pragma once

#include <string>
#include <vector>

#include "scene/material.h"
#include "scene/mesh.h"

namespace senca {

struct AssimpModel {
    Mesh mesh;                        // world space
    std::vector<Material> materials;  // mesh.material_ids index these
    bool normals_from_file = false;
    std::vector<std::string> warnings;
};

// Whether assimp has an importer for this extension (".ply"; any case), OBJ and glTF excepted.
bool assimp_reads(const std::string& extension);

// InputError("FILE: cannot read mesh: WHY") where assimp cannot import it or it has no triangles.
AssimpModel load_assimp(const std::string& path);

}  // namespace senca
