// Loading a Scene from a file: a TOML scene file, or a bare mesh with sensible defaults.
#pragma once

#include <string>

#include "scene/scene.h"

namespace senca {

// Loads INPUT by its extension: .toml is a scene file (docs/scene-format.md); .obj is a bare
// mesh, framed by a default camera and lit by a key/fill/back light set.
// Throws InputError ("FILE:LINE: what is wrong") on any bad input.
Scene load_scene(const std::string& path);

Scene load_scene_file(const std::string& path);
Scene load_mesh_as_scene(const std::string& path);

// Points the camera at the bounding sphere of the scene's mesh so it fills the view,
// and sets near/far to enclose it.
void frame_camera(Scene& scene);

}  // namespace senca
