#include "render/scene_overrides.h"

#include <cmath>
#include <regex>

#include "core/error.h"
#include "scene/key_suggestion.h"
#include "scene/scene_loader.h"

namespace senca {

void parse_size(const std::string& text, SceneOverrides& overrides) {
    std::smatch m;
    if (!std::regex_match(text, m, std::regex(R"((\d{1,6})x(\d{1,6}))")))
        throw InputError("--size: expected WIDTHxHEIGHT, e.g. 800x600, got '" + text + "'");
    const int w = std::stoi(m[1]), h = std::stoi(m[2]);
    if (w < 1 || h < 1 || w > 16384 || h > 16384 || double(w) * h > 64e6)
        throw InputError("--size: " + text + " is out of range (1..16384 per side, at most 64 Mpixels)");
    overrides.width = w;
    overrides.height = h;
}

ShadingMethod parse_shading_method(const std::string& name) {
    if (name == "flat") return ShadingMethod::Flat;
    if (name == "gouraud") return ShadingMethod::Gouraud;
    if (name == "phong") return ShadingMethod::Phong;
    throw InputError("--shading: expected flat, gouraud or phong, got '" + name + "'");
}

SpecularModel parse_specular_model(const std::string& name) {
    if (name == "phong") return SpecularModel::Phong;
    if (name == "blinn") return SpecularModel::Blinn;
    throw InputError("--specular: expected phong or blinn, got '" + name + "'");
}

ToneMapOperator parse_tone_map(const std::string& name) {
    if (std::optional<ToneMapOperator> op = tone_map_from_name(name)) return *op;
    std::string message = "--tone-map: unknown tone map '" + name + "' (use ";
    const auto names = tone_map_names();
    for (size_t i = 0; i < names.size(); ++i) message += std::string(i ? ", " : "") + std::string(names[i]);
    message += ")";
    if (std::optional<std::string> nearest = nearest_key(name, names)) message += "; did you mean '" + *nearest + "'?";
    throw InputError(message);
}

const char* method_name(ShadingMethod method) {
    switch (method) {
        case ShadingMethod::Flat: return "flat";
        case ShadingMethod::Gouraud: return "Gouraud";
        case ShadingMethod::Phong: return "Phong";
    }
    return "?";
}

LoadOptions load_options(const SceneOverrides& overrides) {
    LoadOptions options;
    options.width = overrides.width;
    options.height = overrides.height;
    return options;
}

void apply_overrides(Scene& scene, const SceneOverrides& o) {
    if (o.width || o.height) {
        scene.output.width = o.width.value_or(scene.output.width);
        scene.output.height = o.height.value_or(scene.output.height);
        if (scene.camera_framed) frame_camera(scene);  // fit the new aspect ratio
    }
    if (o.method) scene.shading.method = *o.method;
    if (o.specular) scene.shading.specular = *o.specular;
    if (o.samples) {
        if (*o.samples != 1 && *o.samples != 4 && *o.samples != 16)
            throw InputError("--samples: must be 1, 4 or 16, not " + std::to_string(*o.samples));
        scene.output.samples = *o.samples;
    }
    if (o.exposure) {
        if (!std::isfinite(*o.exposure) || std::abs(*o.exposure) > 64)
            throw InputError("--exposure: must be in [-64, 64] stops");
        scene.output.tone_mapping.exposure = *o.exposure;
    }
    if (o.tone_map) scene.output.tone_mapping.op = *o.tone_map;
}

}  // namespace senca
