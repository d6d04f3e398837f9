// Loading a Scene from a file: a TOML scene file, or a bare mesh with sensible defaults.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>

#include <toml++/toml.h>

#include "scene/animation.h"
#include "scene/scene.h"

namespace senca {

// Loads INPUT by its extension: .toml is a scene file (docs/scene-format.md); .obj is a bare
// mesh, framed by a default camera and lit by a key/fill/back light set; .gltf and .glb are
// glTF 2.0 models with their own camera and lights where they have them (else the same defaults).
// Throws InputError ("FILE:LINE: what is wrong") on any bad input.
//
// Options that must hold while the scene is loaded, not only after it: the image size (a
// framed camera fits its aspect ratio, and displacement tessellates for its pixels, both at
// load; an --size applied afterwards would keep the tessellation chosen for another size).
struct LoadOptions {
    std::optional<int> width, height;
    bool passes = false;  // the render writes the four passes too (the output's memory check)
    // The frame of an animated scene (scene/animation.h): its first frame when not given; an
    // InputError for a frame outside the animation or a scene without one.
    std::optional<int> frame;
    // The clock of glTF models' own node animations, in seconds: set by the loader for a frame of
    // an animated scene file (frame / fps; [[object]] animation chooses which plays); unset, a
    // model's nodes stand as written. A bare .gltf/.glb plays its first animation at frame / 24.
    std::optional<double> model_time;
    // Meshes given in memory (the library's Scene::add_mesh), by name: `[[object]] mesh = NAME`
    // takes one of these before a built-in primitive or a file of that name. Their vertices are
    // in object space; their material ids are replaced by the object's material.
    const std::map<std::string, Mesh, std::less<>>* meshes = nullptr;
};
Scene load_scene(const std::string& path, const LoadOptions& options = {});

// A scene file's document, parsed: from the file, or from text that errors call `path`
// (InputError "FILE:LINE: TOML syntax error: ..." for a file that is not TOML).
toml::table parse_scene_file(const std::string& path);
toml::table parse_scene_text(std::string_view text, const std::string& path);

// A scene file's document already parsed (the library builds one in code): `path` is where its
// errors point and what its relative file names are resolved against (a scene file's path, or
// a file name in the folder they are relative to).
Scene load_scene_document(const toml::table& document, const std::string& path, const LoadOptions& options = {});

Scene load_scene_file(const std::string& path, const LoadOptions& options = {});
// The [animation] of a scene file alone (without loading its meshes and textures); nullopt for
// a file without one and for meshes and models.
std::optional<Animation> read_scene_animation(const std::string& path);
Scene load_mesh_as_scene(const std::string& path, const LoadOptions& options = {});
Scene load_gltf_as_scene(const std::string& path, const LoadOptions& options = {});

// The key/fill/back directional lights of a bare mesh, placed relative to the scene's camera.
void add_three_point_lights(Scene& scene);

// The frame rate of a bare glTF model's frames (`senca render model.glb --frame N` shows its
// first animation at N / 24 s; frames 0 .. its duration x 24).
constexpr double kModelFramesPerSecond = 24.0;

// Points the camera at the bounding sphere of the scene's mesh (or of its framing_points) so it
// fills the view, and sets near/far to enclose it.
void frame_camera(Scene& scene);

}  // namespace senca
