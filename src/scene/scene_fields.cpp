#include "scene/scene_fields.h"

#include <charconv>
#include <cmath>

#include "core/error.h"
#include "core/tone_map.h"
#include "scene/key_suggestion.h"
#include "scene/toml_text.h"

namespace senca {

namespace {

constexpr double kBig = 1e18;      // the coordinate range the loader accepts (scene/scene_check.h)
constexpr double kColourMax = 1e6; // the loader's kColour

template <typename Owner>
Field<Owner> field(std::string_view key, FieldKind kind, double lo = -1e30, double hi = 1e30) {
    Field<Owner> f;
    f.key = key;
    f.kind = kind;
    f.lo = lo;
    f.hi = hi;
    return f;
}

template <typename Owner>
Field<Owner> number(std::string_view key, float Owner::*member, double lo, double hi) {
    Field<Owner> f = field<Owner>(key, FieldKind::Number, lo, hi);
    f.get = [member](const Owner& o) { return FieldValue(o.*member); };
    f.set = [member](Owner& o, const FieldValue& v) { o.*member = std::get<float>(v); };
    return f;
}

template <typename Owner>
Field<Owner> integer(std::string_view key, int Owner::*member, double lo, double hi, std::vector<int> allowed = {}) {
    Field<Owner> f = field<Owner>(key, FieldKind::Integer, lo, hi);
    f.allowed = std::move(allowed);
    f.get = [member](const Owner& o) { return FieldValue(o.*member); };
    f.set = [member](Owner& o, const FieldValue& v) { o.*member = std::get<int>(v); };
    return f;
}

template <typename Owner>
Field<Owner> boolean(std::string_view key, bool Owner::*member) {
    Field<Owner> f = field<Owner>(key, FieldKind::Boolean);
    f.get = [member](const Owner& o) { return FieldValue(o.*member); };
    f.set = [member](Owner& o, const FieldValue& v) { o.*member = std::get<bool>(v); };
    return f;
}

template <typename Owner>
Field<Owner> vector(std::string_view key, Vec3 Owner::*member, FieldKind kind = FieldKind::Vector, double lo = -kBig,
                    double hi = kBig) {
    Field<Owner> f = field<Owner>(key, kind, lo, hi);
    f.get = [member](const Owner& o) { return FieldValue(o.*member); };
    f.set = [member](Owner& o, const FieldValue& v) { o.*member = std::get<Vec3>(v); };
    return f;
}

template <typename Owner>
Field<Owner> colour(std::string_view key, Vec3 Owner::*member) {
    return vector(key, member, FieldKind::Colour, 0.0, kColourMax);
}

// An enum whose values are in the order of its names.
template <typename Owner, typename E>
Field<Owner> choice(std::string_view key, E Owner::*member, std::vector<std::string_view> names) {
    Field<Owner> f = field<Owner>(key, FieldKind::Choice);
    f.choices = names;
    f.get = [member, names](const Owner& o) { return FieldValue(std::string(names[size_t(o.*member)])); };
    f.set = [member, names](Owner& o, const FieldValue& v) {
        const std::string& name = std::get<std::string>(v);
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == name) o.*member = static_cast<E>(i);
    };
    return f;
}

bool has_cone(const Light& l) { return l.type == LightType::Spot; }

}  // namespace

const std::vector<Field<OutputSettings>>& output_fields() {
    static const std::vector<Field<OutputSettings>> fields = [] {
        std::vector<Field<OutputSettings>> f;
        f.push_back(integer("width", &OutputSettings::width, 1, 16384));
        f.push_back(integer("height", &OutputSettings::height, 1, 16384));
        f.push_back(colour("background", &OutputSettings::background));
        f.push_back(choice("encoding", &OutputSettings::encoding, {"srgb", "linear"}));
        f.push_back(integer("samples", &OutputSettings::samples, 1, 16, {1, 4, 16}));
        Field<OutputSettings> exposure = field<OutputSettings>("exposure", FieldKind::Number, -64, 64);
        exposure.get = [](const OutputSettings& o) { return FieldValue(o.tone_mapping.exposure); };
        exposure.set = [](OutputSettings& o, const FieldValue& v) { o.tone_mapping.exposure = std::get<float>(v); };
        f.push_back(exposure);
        Field<OutputSettings> tone = field<OutputSettings>("tone_map", FieldKind::Choice);
        for (std::string_view name : tone_map_names()) tone.choices.push_back(name);
        tone.get = [](const OutputSettings& o) { return FieldValue(std::string(tone_map_name(o.tone_mapping.op))); };
        tone.set = [](OutputSettings& o, const FieldValue& v) {
            o.tone_mapping.op = *tone_map_from_name(std::get<std::string>(v));
        };
        f.push_back(tone);
        return f;
    }();
    return fields;
}

const std::vector<Field<Camera>>& camera_fields() {
    static const std::vector<Field<Camera>> fields = [] {
        std::vector<Field<Camera>> f;
        f.push_back(choice("projection", &Camera::projection, {"perspective", "orthographic"}));
        f.push_back(vector("position", &Camera::position));
        f.push_back(vector("look_at", &Camera::look_at));
        f.push_back(vector("up", &Camera::up));
        auto fov = number("fov_y", &Camera::fov_y_degrees, 1e-3, 179.9);
        fov.applies = [](const Camera& c) { return c.projection == Projection::Perspective; };
        f.push_back(fov);
        auto height = number("height", &Camera::ortho_height, 1e-9, kBig);
        height.applies = [](const Camera& c) { return c.projection == Projection::Orthographic; };
        f.push_back(height);
        f.push_back(number("near", &Camera::near, 1e-9, kBig));
        f.push_back(number("far", &Camera::far, 1e-9, kBig));
        return f;
    }();
    return fields;
}

const std::vector<Field<ShadingSettings>>& shading_fields() {
    static const std::vector<Field<ShadingSettings>> fields = [] {
        std::vector<Field<ShadingSettings>> f;
        f.push_back(choice("method", &ShadingSettings::method, {"flat", "gouraud", "phong"}));
        f.push_back(choice("specular", &ShadingSettings::specular, {"phong", "blinn"}));
        f.push_back(boolean("local_viewer", &ShadingSettings::local_viewer));
        f.push_back(colour("global_ambient", &ShadingSettings::global_ambient));
        f.push_back(boolean("two_sided", &ShadingSettings::two_sided));
        f.push_back(choice("interpolation", &ShadingSettings::interpolation, {"perspective", "screen"}));
        f.push_back(choice("flat", &ShadingSettings::flat, {"centroid", "provoking-vertex"}));
        f.push_back(choice("cull", &ShadingSettings::cull, {"none", "back", "front"}));
        f.push_back(boolean("clamp", &ShadingSettings::clamp));
        return f;
    }();
    return fields;
}

const std::vector<Field<Fog>>& fog_fields() {
    static const std::vector<Field<Fog>> fields = [] {
        std::vector<Field<Fog>> f;
        auto height_fog = [](const Fog& g) { return g.mode == FogMode::Height; };
        auto distance_fog = [](const Fog& g) { return g.mode != FogMode::Height; };
        f.push_back(choice("mode", &Fog::mode, {"none", "linear", "exp", "exp2", "height"}));
        for (auto [key, member] : {std::pair{"start", &Fog::start}, std::pair{"end", &Fog::end}}) {
            auto field = number<Fog>(key, member, -kBig, kBig);
            field.applies = distance_fog;
            f.push_back(field);
        }
        f.push_back(number("density", &Fog::density, 0, kColourMax));
        f.push_back(colour("color", &Fog::color));
        auto distance = choice("distance", &Fog::distance, {"planar", "radial"});
        distance.applies = distance_fog;
        f.push_back(distance);
        auto height = number("height", &Fog::height, -kBig, kBig);
        height.applies = height_fog;
        f.push_back(height);
        auto falloff = number("falloff", &Fog::falloff, 0, kColourMax);
        falloff.applies = height_fog;
        f.push_back(falloff);
        return f;
    }();
    return fields;
}

const std::vector<Field<ShadowSettings>>& shadow_fields() {
    static const std::vector<Field<ShadowSettings>> fields = [] {
        std::vector<Field<ShadowSettings>> f;
        f.push_back(boolean("enabled", &ShadowSettings::enabled));
        f.push_back(integer("resolution", &ShadowSettings::resolution, 16, 16384));
        f.push_back(integer("filter", &ShadowSettings::filter, 0, 16));
        f.push_back(number("bias", &ShadowSettings::bias, 0, 1e6));
        f.push_back(number("normal_offset", &ShadowSettings::normal_offset, 0, 1e6));
        return f;
    }();
    return fields;
}

const std::vector<Field<Environment>>& environment_fields() {
    static const std::vector<Field<Environment>> fields = [] {
        std::vector<Field<Environment>> f;
        auto color = colour("color", &Environment::color);
        color.applies = [](const Environment& e) { return !e.has_image(); };
        f.push_back(color);
        f.push_back(number("intensity", &Environment::intensity, 0, kColourMax));
        f.push_back(number("rotation", &Environment::rotation_degrees, -kBig, kBig));
        return f;
    }();
    return fields;
}

const std::vector<Field<Light>>& light_fields() {
    static const std::vector<Field<Light>> fields = [] {
        std::vector<Field<Light>> f;
        auto type = choice("type", &Light::type, {"directional", "point", "spot"});
        const auto set_type = type.set;
        // A spot's cone must be in [0, 90]; a light that becomes one gets the loader's default.
        type.set = [set_type](Light& l, const FieldValue& v) {
            set_type(l, v);
            if (l.type == LightType::Spot && l.cutoff_degrees > 90) l.cutoff_degrees = 30;
            if (l.type != LightType::Spot) {
                l.cutoff_degrees = 180;
                l.exponent = 0;
                l.inner_cutoff_degrees = -1;
            }
        };
        f.push_back(type);
        auto position = vector("position", &Light::position);
        position.applies = [](const Light& l) { return l.type != LightType::Directional; };
        f.push_back(position);
        auto direction = vector("direction", &Light::direction);
        direction.applies = [](const Light& l) { return l.type != LightType::Point; };
        direction.set = [](Light& l, const FieldValue& v) {
            const Vec3 d = std::get<Vec3>(v);
            if (!(length(d) > 0)) throw InputError("'direction' must not be the zero vector");
            l.direction = normalize(d);
        };
        f.push_back(direction);
        f.push_back(colour("ambient", &Light::ambient));
        f.push_back(colour("diffuse", &Light::diffuse));
        f.push_back(colour("specular", &Light::specular));
        Field<Light> attenuation = field<Light>("attenuation", FieldKind::Vector, 0, kBig);
        attenuation.get = [](const Light& l) {
            return FieldValue(Vec3{l.constant_attenuation, l.linear_attenuation, l.quadratic_attenuation});
        };
        attenuation.set = [](Light& l, const FieldValue& v) {
            const Vec3 k = std::get<Vec3>(v);
            if (k.x == 0 && k.y == 0 && k.z == 0)
                throw InputError("'attenuation' must not be all zero (it divides the light)");
            l.constant_attenuation = k.x;
            l.linear_attenuation = k.y;
            l.quadratic_attenuation = k.z;
        };
        attenuation.applies = [](const Light& l) { return l.type != LightType::Directional; };
        f.push_back(attenuation);
        auto cutoff = number("cutoff", &Light::cutoff_degrees, 0, 90);
        cutoff.applies = has_cone;
        cutoff.set = [](Light& l, const FieldValue& v) {
            const float c = std::get<float>(v);
            if (l.inner_cutoff_degrees >= 0 && !(l.inner_cutoff_degrees < c))
                throw InputError("'cutoff' must be greater than 'inner_cutoff' (" + number_text(l.inner_cutoff_degrees) +
                                 "): the penumbra lies between them");
            l.cutoff_degrees = c;
        };
        f.push_back(cutoff);
        auto exponent = number("exponent", &Light::exponent, 0, 128);
        exponent.applies = has_cone;
        f.push_back(exponent);
        // Negative: no penumbra (OpenGL's hard edge), so the writer leaves the key out.
        auto inner = number("inner_cutoff", &Light::inner_cutoff_degrees, -1, 90);
        inner.applies = has_cone;
        inner.omitted = [](const Light& l) { return l.inner_cutoff_degrees < 0; };
        inner.set = [](Light& l, const FieldValue& v) {
            const float c = std::get<float>(v);
            if (c >= 0 && !(c < l.cutoff_degrees))
                throw InputError("'inner_cutoff' must be smaller than 'cutoff' (" + number_text(l.cutoff_degrees) +
                                 "): the penumbra lies between them");
            l.inner_cutoff_degrees = c < 0 ? -1.0f : c;
        };
        f.push_back(inner);
        f.push_back(boolean("shadows", &Light::casts_shadows));
        return f;
    }();
    return fields;
}

bool material_textured(const Material& m, std::string_view key) {
    const MaterialTextures& t = m.textures;
    if (key == "ambient") return bool(t.ambient);
    if (key == "diffuse") return bool(t.diffuse);
    if (key == "specular") return bool(t.specular);
    if (key == "shininess") return bool(t.shininess);
    if (key == "emission") return bool(t.emission);
    if (key == "opacity") return bool(t.opacity);
    if (key == "roughness") return bool(t.roughness);
    if (key == "metallic") return bool(t.metallic);
    if (key == "reflectivity") return bool(t.reflectivity);
    return false;
}

const std::vector<Field<Material>>& material_fields() {
    static const std::vector<Field<Material>> fields = [] {
        std::vector<Field<Material>> f;
        f.push_back(colour("ambient", &Material::ambient));
        f.push_back(colour("diffuse", &Material::diffuse));
        f.push_back(colour("specular", &Material::specular));
        f.push_back(number("shininess", &Material::shininess, 0, kBig));
        f.push_back(colour("emission", &Material::emission));
        f.push_back(number("opacity", &Material::opacity, 0, 1));
        auto cutoff = number("alpha_cutoff", &Material::alpha_cutoff, -1, 1);
        cutoff.omitted = [](const Material& m) { return m.alpha_cutoff < 0; };
        f.push_back(cutoff);
        f.push_back(choice("bsdf", &Material::bsdf,
                           {"auto", "lambert", "phong", "mirror", "glass", "conductor", "plastic", "oren-nayar",
                            "metallic-roughness"}));
        f.push_back(number("roughness", &Material::roughness, 0, 1));
        f.push_back(number("ior", &Material::ior, 1, 4));
        auto metallic = number("metallic", &Material::metallic, 0, 1);
        metallic.applies = [](const Material& m) { return m.bsdf == ScatteringModel::MetallicRoughness; };
        f.push_back(metallic);
        Field<Material> normal_scale = field<Material>("normal_scale", FieldKind::Number, -kBig, kBig);
        normal_scale.get = [](const Material& m) { return FieldValue(m.textures.normal_scale); };
        normal_scale.set = [](Material& m, const FieldValue& v) { m.textures.normal_scale = std::get<float>(v); };
        normal_scale.applies = [](const Material& m) { return bool(m.textures.normal); };
        f.push_back(normal_scale);
        Field<Material> bump_scale = field<Material>("bump_scale", FieldKind::Number, -kBig, kBig);
        bump_scale.get = [](const Material& m) { return FieldValue(m.textures.bump_scale); };
        bump_scale.set = [](Material& m, const FieldValue& v) { m.textures.bump_scale = std::get<float>(v); };
        bump_scale.applies = [](const Material& m) { return bool(m.textures.bump); };
        f.push_back(bump_scale);
        f.push_back(vector("reflectivity", &Material::reflectivity, FieldKind::Colour, 0, 1));
        f.push_back(boolean("fresnel", &Material::fresnel));
        f.push_back(number("reflection_roughness", &Material::reflection_roughness, 0, 1));
        f.push_back(choice("reflection_mode", &Material::reflection_mode, {"mix", "add", "multiply"}));
        // A parameter given as a texture node is the node's: its constant is not the material's.
        for (Field<Material>& field : f) {
            const std::string_view key = field.key;
            const auto applies = field.applies;
            field.applies = [key, applies](const Material& m) { return applies(m) && !material_textured(m, key); };
        }
        return f;
    }();
    return fields;
}

namespace {

std::string range_text(double lo, double hi) {
    if (lo <= -1e17 && hi >= 1e17) return "finite";
    if (hi >= 1e17) return ">= " + number_text(lo);
    return "in [" + number_text(lo) + ", " + number_text(hi) + "]";
}

float checked_number(const toml::node& n, double lo, double hi, const std::string& label) {
    double v;
    if (auto i = n.as_integer()) v = double(i->get());
    else if (auto d = n.as_floating_point()) v = d->get();
    else throw InputError(label + " must be a number, not " + type_text(n.type()));
    if (!std::isfinite(v) || v < lo || v > hi)
        throw InputError(label + " must be " + range_text(lo, hi) + " (got " + number_text(v) + ")");
    return float(v);
}

}  // namespace

template <typename Owner>
FieldValue field_value(const Field<Owner>& field, const toml::node& n, const std::string& where) {
    const std::string label = in_quotes(field.key) + " in " + where;
    switch (field.kind) {
        case FieldKind::Number: return checked_number(n, field.lo, field.hi, label);
        case FieldKind::Integer: {
            auto i = n.as_integer();
            if (!i) throw InputError(label + " must be an integer, not " + type_text(n.type()));
            const int64_t v = i->get();
            if (v < field.lo || v > field.hi)
                throw InputError(label + " must be " + range_text(field.lo, field.hi) + " (got " + std::to_string(v) + ")");
            if (!field.allowed.empty() &&
                std::find(field.allowed.begin(), field.allowed.end(), int(v)) == field.allowed.end()) {
                std::string list;
                for (size_t k = 0; k < field.allowed.size(); ++k)
                    list += (k ? (k + 1 == field.allowed.size() ? " or " : ", ") : "") + std::to_string(field.allowed[k]);
                throw InputError(label + " must be " + list + " (got " + std::to_string(v) + ")");
            }
            return int(v);
        }
        case FieldKind::Boolean: {
            auto b = n.as_boolean();
            if (!b) throw InputError(label + " must be true or false, not " + type_text(n.type()));
            return b->get();
        }
        case FieldKind::Colour:
        case FieldKind::Vector: {
            auto a = n.as_array();
            if (!a || a->size() != 3) throw InputError(label + " must be an array of 3 numbers");
            Vec3 v;
            for (int k = 0; k < 3; ++k) (&v.x)[k] = checked_number(*a->get(size_t(k)), field.lo, field.hi, label);
            return v;
        }
        case FieldKind::Choice: {
            auto s = n.as_string();
            if (!s) throw InputError(label + " must be a string: " + choices_text(field.choices));
            const std::string value = s->get();
            if (std::find(field.choices.begin(), field.choices.end(), value) == field.choices.end()) {
                std::string message = label + " must be " + choices_text(field.choices) + " (got \"" + value + "\")";
                if (auto near = nearest_key(value, field.choices)) message += "; did you mean \"" + *near + "\"?";
                throw InputError(message);
            }
            return value;
        }
    }
    throw InputError(label + ": unknown kind");
}

template <typename Owner>
void set_field(const std::vector<Field<Owner>>& fields, Owner& owner, std::string_view key, std::string_view value_text,
               const std::string& where) {
    const Field<Owner>* field = find_field(fields, key);
    if (!field) {
        std::vector<std::string_view> keys;
        for (const Field<Owner>& f : fields) keys.push_back(f.key);
        std::string message = "unknown key " + in_quotes(key) + " in " + where;
        if (auto near = nearest_key(key, keys)) message += "; did you mean " + in_quotes(*near) + "?";
        else message += " (valid keys: " + keys_text(keys) + ")";
        throw InputError(message);
    }
    if (!field->applies(owner))
        throw InputError(in_quotes(key) + " does not apply to " + where + " as it is");
    toml::table parsed;
    try {
        parsed = toml::parse("value = " + std::string(value_text));
    } catch (const toml::parse_error& e) {
        throw InputError("the value of " + in_quotes(key) + " in " + where + " is not TOML (" +
                         std::string(e.description()) + "): " + std::string(value_text));
    }
    const FieldValue value = field_value(*field, *parsed.get("value"), where);
    try {
        field->set(owner, value);
    } catch (const InputError& e) {
        throw InputError(where + ": " + e.what());
    }
}

#define SENCA_FIELD_OWNER(Owner)                                                                                   \
    template FieldValue field_value<Owner>(const Field<Owner>&, const toml::node&, const std::string&);            \
    template void set_field<Owner>(const std::vector<Field<Owner>>&, Owner&, std::string_view, std::string_view, \
                                   const std::string&);
SENCA_FIELD_OWNER(OutputSettings)
SENCA_FIELD_OWNER(Camera)
SENCA_FIELD_OWNER(ShadingSettings)
SENCA_FIELD_OWNER(Fog)
SENCA_FIELD_OWNER(ShadowSettings)
SENCA_FIELD_OWNER(Environment)
SENCA_FIELD_OWNER(Light)
SENCA_FIELD_OWNER(Material)
#undef SENCA_FIELD_OWNER

std::string field_text(const FieldValue& value) {
    struct Visitor {
        std::string operator()(float v) const {
            std::string s = number_text(v);
            return s;
        }
        std::string operator()(int v) const { return std::to_string(v); }
        std::string operator()(bool v) const { return v ? "true" : "false"; }
        std::string operator()(const Vec3& v) const {
            return "[" + number_text(v.x) + ", " + number_text(v.y) + ", " + number_text(v.z) + "]";
        }
        std::string operator()(const std::string& v) const { return "\"" + v + "\""; }
    };
    return std::visit(Visitor{}, value);
}

void set_scene_value(Scene& scene, std::string_view path, std::string_view value_text) {
    const std::string path_text(path);
    const size_t dot = path.rfind('.');
    if (dot == std::string_view::npos || dot + 1 == path.size())
        throw InputError("'" + path_text + "': expected SECTION.KEY, e.g. shading.method or light[0].cutoff");
    const std::string_view head = path.substr(0, dot), key = path.substr(dot + 1);
    // light[N] or material[N] / material["name"] / material[name]
    const size_t bracket = head.find('[');
    if (bracket != std::string_view::npos) {
        if (head.back() != ']') throw InputError("'" + path_text + "': unclosed '['");
        const std::string_view section = head.substr(0, bracket);
        std::string index(head.substr(bracket + 1, head.size() - bracket - 2));
        const bool quoted = index.size() >= 2 && (index.front() == '"' || index.front() == '\'') && index.back() == index.front();
        if (quoted) index = index.substr(1, index.size() - 2);
        auto number_of = [&](size_t count, const char* what) -> size_t {
            size_t n = 0;
            auto [end, ec] = std::from_chars(index.data(), index.data() + index.size(), n);
            if (ec != std::errc() || end != index.data() + index.size())
                throw InputError("'" + path_text + "': '" + index + "' is not a " + what + " index");
            if (n >= count)
                throw InputError("'" + path_text + "': there " + (count == 1 ? "is 1 " : "are " + std::to_string(count) + " ") +
                                 what + (count == 1 ? "" : "s") + " (indices from 0)");
            return n;
        };
        if (section == "light") {
            const size_t i = number_of(scene.lights.size(), "light");
            set_field(light_fields(), scene.lights[i], key, value_text, "[[light]] " + std::to_string(i));
            return;
        }
        if (section == "material") {
            size_t i = scene.materials.size();
            for (size_t k = 0; k < scene.materials.size(); ++k)
                if (scene.materials[k].name == index) i = k;
            if (i == scene.materials.size()) {
                if (quoted || index.empty() || !std::isdigit(static_cast<unsigned char>(index[0])))
                    throw InputError("'" + path_text + "': no material is named '" + index + "'");
                i = number_of(scene.materials.size(), "material");
            }
            set_field(material_fields(), scene.materials[i], key, value_text,
                      "[[material]] " + in_quotes(scene.materials[i].name));
            return;
        }
        throw InputError("'" + path_text + "': only light[N] and material[N or NAME] take an index");
    }
    if (head == "output") return set_field(output_fields(), scene.output, key, value_text, "[output]");
    if (head == "camera") {
        Camera camera = scene.camera;
        set_field(camera_fields(), camera, key, value_text, "[camera]");
        if (!(camera.far > camera.near)) throw InputError("'far' in [camera] must be greater than 'near'");
        const Vec3 view = camera.look_at - camera.position;
        if (!(length(view) > 0)) throw InputError("'position' and 'look_at' in [camera] must differ");
        if (!(length(cross(normalize(view), normalize(camera.up))) > 1e-6f))
            throw InputError("'up' in [camera] must not be zero or parallel to the view direction");
        scene.camera = camera;
        return;
    }
    if (head == "shading") return set_field(shading_fields(), scene.shading, key, value_text, "[shading]");
    if (head == "fog") return set_field(fog_fields(), scene.fog, key, value_text, "[fog]");
    if (head == "shadows") return set_field(shadow_fields(), scene.shadows, key, value_text, "[shadows]");
    if (head == "environment") {
        if (!scene.environment) throw InputError("'" + path_text + "': the scene has no [environment]");
        return set_field(environment_fields(), *scene.environment, key, value_text, "[environment]");
    }
    static constexpr std::string_view kSections[] = {"output", "camera", "shading", "fog", "shadows", "environment",
                                                     "light",  "material"};
    std::string message = "'" + path_text + "': unknown section '" + std::string(head) + "'";
    if (auto near = nearest_key(head, kSections)) message += "; did you mean '" + *near + "'?";
    throw InputError(message);
}

}  // namespace senca
