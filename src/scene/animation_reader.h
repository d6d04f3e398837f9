// Reading the [animation] table of a scene file and making a frame of the file from it
// (scene/animation.h says what an animation is).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "scene/animation.h"

namespace senca {

// The [animation] table of a parsed scene file, checked against the rest of the file (every
// target names a table and key there), or nullopt without one; InputError (FILE:LINE) if bad.
std::optional<Animation> read_animation(const toml::table& root, const std::string& file);

// The [[object]] tables of glTF models whose own animations play in the frames (their
// `animation` key not false): an [animation] of frames alone animates them.
std::vector<const toml::table*> objects_playing_models(const toml::table& root);

// The file at `frame`: every animated key of `root` replaced by its value there, each value a
// node on its track's line (so the scene reader's messages about it name that line), and the
// [animation] table removed.
void apply_animation(toml::table& root, const Animation& animation, double frame, const std::string& file);

}  // namespace senca
