// Settings given beside a scene (the command's flags, the viewer's panels, Python's keywords)
// applied to a loaded Scene, so every front end changes a scene the same way.
#pragma once

#include <optional>
#include <string>

#include "core/tone_map.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"

namespace senca {

struct SceneOverrides {
    std::optional<int> width, height;        // the image size (a framed camera is framed again)
    std::optional<ShadingMethod> method;
    std::optional<SpecularModel> specular;
    std::optional<int> samples;              // supersamples per pixel: 1, 4 or 16
    std::optional<float> exposure;           // stops, for 8-bit outputs
    std::optional<ToneMapOperator> tone_map;
};

// Throws InputError naming the setting for a value out of range.
void apply_overrides(Scene& scene, const SceneOverrides& overrides);

// What of the overrides the loader must know while it loads (scene/scene_loader.h LoadOptions:
// the size, for displacement's tessellation and the framed camera).
LoadOptions load_options(const SceneOverrides& overrides);

// The parsers of the overrides' text forms, each throwing a one-line InputError naming the flag:
// "WIDTHxHEIGHT" (1..16384 per side, at most 64 Mpixels), a method and a specular model by
// name, a tone map of core/tone_map.h by name (with the nearest name as a suggestion).
void parse_size(const std::string& text, SceneOverrides& overrides);
ShadingMethod parse_shading_method(const std::string& name);
SpecularModel parse_specular_model(const std::string& name);
ToneMapOperator parse_tone_map(const std::string& name);

// "flat", "Gouraud", "Phong": how the method is written in labels and messages.
const char* method_name(ShadingMethod method);

}  // namespace senca
