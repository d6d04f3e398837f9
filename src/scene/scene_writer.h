// A Scene written back as a TOML scene file (docs/scene-format.md), so what a front end changed
// in a loaded scene (the viewer's edits, a script's) renders again with `senca render`:
//
//   [output] [camera] [shading] [fog] [shadows] [environment] [[light]]   every field of
//       scene/scene_fields.h that applies, from the Scene as it is now;
//   [[material]]   each material the scene file defined, its fields from the Scene, and what
//       the fields do not hold (texture nodes, displacement and tessellation) from the file;
//   [[object]]     the file's objects as they are; for a mesh or glTF input, one object naming it.
//
// Materials that come from mesh files (an OBJ's MTL, a glTF's own) are the files' to define: they
// are not written, and `unwritten_materials` names them so that a caller can say so when one
// of them was edited. Relative file names (meshes, images) are rewritten for the new folder.
// Numbers are written in their shortest round-trip form, so loading the file gives the same floats.
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "scene/scene.h"

namespace senca {

struct SceneText {
    std::string toml;
    std::vector<std::string> unwritten_materials;
};

// The scene as a file at `destination` would hold it (its folder decides the relative paths).
// What the Scene does not keep comes from `document`, the scene file as parsed (a front end
// that edits texture nodes edits them there), or, when it is null, from the scene's own
// source file read again; InputError when that file cannot be read.
SceneText scene_toml(const Scene& scene, const std::string& destination, const toml::table* document = nullptr);

// Writes scene_toml to destination, whole or not at all (a temporary file renamed into place);
// RenderError when it cannot be written.
SceneText write_scene_file(const Scene& scene, const std::string& destination, const toml::table* document = nullptr);

}  // namespace senca
