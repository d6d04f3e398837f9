// The editable settings of a loaded Scene, by the names of the scene file (docs/scene-format.md):
// one table per section ([output], [camera], [shading], [fog], [shadows], [environment],
// [[light]], [[material]]) of its keys, each with its kind, its range or choices and whether it
// applies to the owner as it is (a directional light has no 'position'). Every front end that
// changes a scene by name goes through these: the viewer's panels draw one widget per field, its
// scripts' `set light[0].cutoff = 20` parse the value here, and the scene writer
// (scene/scene_writer.h) writes each field that applies, so the three agree on every key.
//
// The ranges are the loader's (scene/scene_loader.cpp); a value outside one is an InputError
// worded as the loader words it.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <toml++/toml.h>

#include "scene/scene.h"

namespace senca {

enum class FieldKind {
    Number,   // a float in [lo, hi]
    Integer,  // an int in [lo, hi] (and one of `allowed` where that is not empty)
    Boolean,
    Colour,   // three floats >= 0
    Vector,   // three floats (a position, a direction, the attenuation's k_c k_l k_q)
    Choice,   // one of `choices`, by name
};

using FieldValue = std::variant<float, int, bool, Vec3, std::string>;

// One key of a section, over the struct that holds it (Owner: OutputSettings, Camera, Light, ...).
template <typename Owner>
struct Field {
    std::string_view key;
    FieldKind kind;
    double lo = -1e30, hi = 1e30;               // Number, Integer, Vector (per component)
    std::vector<std::string_view> choices = {}; // Choice
    std::vector<int> allowed = {};              // Integer: the only values (e.g. samples 1, 4, 16)
    std::function<FieldValue(const Owner&)> get;
    std::function<void(Owner&, const FieldValue&)> set;
    // Whether the key means anything for this owner (the loader rejects it where it does not).
    std::function<bool(const Owner&)> applies = [](const Owner&) { return true; };
    // Whether the writer leaves the key out (its value is the loader's default meaning "none").
    std::function<bool(const Owner&)> omitted = [](const Owner&) { return false; };
};

// [output], with its tone mapping; [camera]; [shading]; [fog]; [shadows]; [environment] (its
// image or cube stays as loaded); [[light]]; [[material]] (the constants; a parameter given as
// a texture node is the node's, see material_textured).
const std::vector<Field<OutputSettings>>& output_fields();
const std::vector<Field<Camera>>& camera_fields();
const std::vector<Field<ShadingSettings>>& shading_fields();
const std::vector<Field<Fog>>& fog_fields();
const std::vector<Field<ShadowSettings>>& shadow_fields();
const std::vector<Field<Environment>>& environment_fields();
const std::vector<Field<Light>>& light_fields();
const std::vector<Field<Material>>& material_fields();

// Whether a material's key is given by a texture node (the constant field then means nothing).
bool material_textured(const Material& material, std::string_view key);

// The field of that key, or null.
template <typename Owner>
const Field<Owner>* find_field(const std::vector<Field<Owner>>& fields, std::string_view key) {
    for (const Field<Owner>& f : fields)
        if (f.key == key) return &f;
    return nullptr;
}

// A TOML value (as a scene file writes it) as the field's value, checked against its kind and
// range: InputError(where + ": ...") otherwise, e.g. "'cutoff' in [[light]] 1 must be in [0, 90]".
template <typename Owner>
FieldValue field_value(const Field<Owner>& field, const toml::node& value, const std::string& where);

// Sets `key = VALUE` (VALUE in TOML syntax: 0.5, [1, 0, 0], "blinn", true) on the owner:
// InputError naming `where` for an unknown key (with the nearest one), a bad value, or a key
// that does not apply to the owner as it is.
template <typename Owner>
void set_field(const std::vector<Field<Owner>>& fields, Owner& owner, std::string_view key, std::string_view value_text,
               const std::string& where);

// A field's value in TOML syntax: numbers in their shortest round-trip form ("0.1", "30").
std::string field_text(const FieldValue& value);

// Sets a path such as `light[0].cutoff`, `material["red plastic"].shininess`,
// `material[2].diffuse`, `shading.method`, `camera.fov_y`, `fog.density` on the scene to a TOML
// value; InputError naming the path for anything wrong (an unknown section, a light index out
// of range, an unknown material name, the errors of set_field).
void set_scene_value(Scene& scene, std::string_view path, std::string_view value_text);

}  // namespace senca
