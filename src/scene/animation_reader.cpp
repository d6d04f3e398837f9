#include "scene/animation_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "scene/camera.h"
#include "scene/key_suggestion.h"
#include "scene/toml_text.h"

namespace senca {

namespace {

constexpr std::string_view kAnimationKeys[] = {"frames", "start", "end", "fps", "interpolation", "track", "orbit"};
constexpr std::string_view kTrackKeys[] = {"target", "at", "values", "interpolation"};
constexpr std::string_view kOrbitKeys[] = {"center", "axis", "turns"};
constexpr std::string_view kTables[] = {"camera", "light", "object", "material"};
constexpr std::string_view kInterpolations[] = {"linear", "catmull-rom", "step"};
constexpr KeyInterpolation kInterpolationValues[] = {KeyInterpolation::Linear, KeyInterpolation::CatmullRom,
                                                     KeyInterpolation::Step};

// The animatable keys of each table: those that take 3 numbers, and those that take one.
constexpr std::string_view kCameraVectors[] = {"position", "look_at", "up"};
constexpr std::string_view kCameraNumbers[] = {"fov_y", "height"};
constexpr std::string_view kLightVectors[] = {"position", "direction", "ambient", "diffuse", "specular", "attenuation"};
constexpr std::string_view kLightNumbers[] = {"cutoff", "inner_cutoff", "exponent"};
constexpr std::string_view kObjectVectors[] = {"translate", "rotate", "scale"};
constexpr std::string_view kObjectNumbers[] = {"scale"};  // one number scales every axis
constexpr std::string_view kMaterialVectors[] = {"ambient", "diffuse", "specular", "emission", "reflectivity"};
constexpr std::string_view kMaterialNumbers[] = {"shininess", "opacity",      "alpha_cutoff",       "roughness",
                                                 "ior",       "metallic",     "displacement_scale", "reflection_roughness"};

struct AnimatableKeys {
    Keys vectors, numbers;
};
AnimatableKeys animatable(std::string_view table) {
    if (table == "camera") return {kCameraVectors, kCameraNumbers};
    if (table == "light") return {kLightVectors, kLightNumbers};
    if (table == "object") return {kObjectVectors, kObjectNumbers};
    return {kMaterialVectors, kMaterialNumbers};
}
bool contains(Keys keys, std::string_view key) { return std::find(keys.begin(), keys.end(), key) != keys.end(); }

}  // namespace

std::vector<const toml::table*> objects_playing_models(const toml::table& root) {
    std::vector<const toml::table*> playing;
    const toml::array* objects = root["object"].as_array();
    if (!objects) return playing;
    for (const toml::node& node : *objects) {
        const toml::table* object = node.as_table();
        if (!object) continue;
        const std::optional<std::string> mesh = (*object)["mesh"].value<std::string>();
        if (!mesh) continue;
        const size_t dot = mesh->find_last_of('.');
        std::string ext = dot == std::string::npos ? "" : mesh->substr(dot);
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        const toml::node* choice = object->get("animation");
        if ((ext == ".gltf" || ext == ".glb") && !(choice && choice->is_boolean() && !choice->as_boolean()->get()))
            playing.push_back(object);
    }
    return playing;
}

namespace {

class Reader {
public:
    Reader(const toml::table& root, const std::string& file) : root_(root), file_(file) {}

    [[noreturn]] void fail(int line, const std::string& message) const { throw InputError(file_, line, message); }

    std::optional<Animation> read() const {
        const toml::node* n = root_.get("animation");
        if (!n) return std::nullopt;
        const toml::table* t = n->as_table();
        if (!t) fail(line_of(*n), "'animation' must be a table ([animation]), not " + type_text(n->type()));
        reject_unknown_keys(*t, kAnimationKeys, "[animation]", file_);
        Animation a;
        const toml::node* frames = t->get("frames");
        const toml::node* start = t->get("start");
        const toml::node* end = t->get("end");
        if (frames && (start || end))
            fail(line_of(start ? *start : *end), "[animation] takes 'frames' (a count from frame 0) or 'start' and "
                                                 "'end', not both");
        if (frames) {
            a.start = 0;
            a.end = int(integer(*frames, "'frames' in [animation]", 1, 1000000)) - 1;
        } else if (start || end) {
            if (!start || !end) fail(line_of(start ? *start : *end), "[animation] needs both 'start' and 'end' (the first and last frames)");
            a.start = int(integer(*start, "'start' in [animation]", -1000000, 1000000));
            a.end = int(integer(*end, "'end' in [animation]", -1000000, 1000000));
            if (a.end < a.start)
                fail(line_of(*end), "'end' in [animation] must not be before 'start' (" + std::to_string(a.start) + ")");
        } else {
            fail(line_of(*t), "[animation] needs 'frames' (a count) or 'start' and 'end'");
        }
        if (const toml::node* fps = t->get("fps")) {
            a.fps = number(*fps, "'fps' in [animation]");
            if (!(a.fps > 0) || a.fps > 1e6) fail(line_of(*fps), "'fps' in [animation] must be > 0 (got " + number_text(a.fps) + ")");
        }
        KeyInterpolation fallback = KeyInterpolation::Linear;
        if (const toml::node* i = t->get("interpolation")) fallback = interpolation(*i, "'interpolation' in [animation]");
        if (const toml::node* tracks = t->get("track")) {
            const toml::array* array = tracks->as_array();
            if (!array || !array->is_array_of_tables())
                fail(line_of(*tracks), "'track' in [animation] must be an array of tables ([[animation.track]])");
            for (const toml::node& e : *array) a.tracks.push_back(track(*e.as_table(), fallback));
        }
        if (const toml::node* o = t->get("orbit")) a.orbit = orbit(*o, a);
        if (a.tracks.empty() && !a.orbit && objects_playing_models(root_).empty())
            fail(line_of(*t), "[animation] animates nothing: give it [[animation.track]] tables, an [animation.orbit] or an "
                              "[[object]] with a glTF model's own animation");
        return a;
    }

private:
    int64_t integer(const toml::node& n, const std::string& label, int64_t lo, int64_t hi) const {
        auto i = n.as_integer();
        if (!i) fail(line_of(n), label + " must be an integer, not " + type_text(n.type()));
        if (i->get() < lo || i->get() > hi)
            fail(line_of(n), label + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + " (got " +
                                 std::to_string(i->get()) + ")");
        return i->get();
    }
    double number(const toml::node& n, const std::string& label) const {
        double v;
        if (auto i = n.as_integer()) v = double(i->get());
        else if (auto f = n.as_floating_point()) v = f->get();
        else fail(line_of(n), label + " must be a number, not " + type_text(n.type()));
        if (!std::isfinite(v) || std::abs(v) > 1e18) fail(line_of(n), label + " must be a finite number (got " + number_text(v) + ")");
        return v;
    }
    std::vector<double> numbers(const toml::node& n, const std::string& label) const {
        if (n.is_number()) return {number(n, label)};
        const toml::array* a = n.as_array();
        if (!a) fail(line_of(n), label + " must be a number or an array of numbers, not " + type_text(n.type()));
        std::vector<double> v;
        for (const toml::node& e : *a) v.push_back(number(e, label + " elements"));
        return v;
    }
    Vec3 vec3(const toml::node& n, const std::string& label) const {
        const std::vector<double> v = numbers(n, label);
        if (v.size() != 3 || n.is_number()) fail(line_of(n), label + " must be an array of 3 numbers");
        return {float(v[0]), float(v[1]), float(v[2])};
    }
    KeyInterpolation interpolation(const toml::node& n, const std::string& label) const {
        auto s = n.as_string();
        if (!s) fail(line_of(n), label + " must be a string, not " + type_text(n.type()));
        return kInterpolationValues[choice_index(s->get(), kInterpolations, label, file_, line_of(n))];
    }

    // "camera.position", "light[0].diffuse", "material[red].shininess" into table, index, key.
    void parse_target(AnimationTrack& track, const toml::node& n) const {
        const int line = line_of(n);
        const std::string& text = track.target;
        const size_t dot = text.rfind('.');
        if (dot == std::string::npos || dot == 0 || dot + 1 == text.size())
            fail(line, "'target' in [[animation.track]] must be TABLE.KEY or TABLE[N].KEY, e.g. \"camera.position\" or "
                       "\"light[0].diffuse\" (got \"" + text + "\")");
        std::string head = text.substr(0, dot);
        track.key = text.substr(dot + 1);
        std::string selector;
        if (const size_t open = head.find('['); open != std::string::npos) {
            if (head.back() != ']' || open + 2 > head.size() - 1)
                fail(line, "'target' \"" + text + "\": expected TABLE[N].KEY, e.g. \"light[0].diffuse\"");
            selector = head.substr(open + 1, head.size() - open - 2);
            head = head.substr(0, open);
        }
        if (!contains(kTables, head)) {
            std::string message = "'target' \"" + text + "\": unknown table '" + head + "'";
            if (auto s = nearest_key(head, kTables)) message += "; did you mean '" + *s + "'?";
            else message += " (animated tables: " + keys_text(kTables) + ")";
            fail(line, message);
        }
        track.table = head;
        const AnimatableKeys keys = animatable(head);
        if (!contains(keys.vectors, track.key) && !contains(keys.numbers, track.key)) {
            std::vector<std::string_view> all(keys.vectors.begin(), keys.vectors.end());
            for (std::string_view k : keys.numbers)
                if (!contains(keys.vectors, k)) all.push_back(k);
            std::string message = "'target' \"" + text + "\": '" + track.key + "' of [" + (head == "camera" ? "" : "[") +
                                  head + (head == "camera" ? "]" : "]]") + " is not animated";
            if (auto s = nearest_key(track.key, all)) message += "; did you mean '" + *s + "'?";
            else message += " (animated keys: " + keys_text(all) + ")";
            fail(line, message);
        }
        if (head == "camera") {
            if (!selector.empty()) fail(line, "'target' \"" + text + "\": there is one [camera], without an index");
            const toml::node* camera = root_.get("camera");
            if (!camera || !camera->is_table())
                fail(line, "'target' \"" + text + "\" needs a [camera] table (a camera the file leaves out is framed at load)");
            return;
        }
        if (selector.empty()) fail(line, "'target' \"" + text + "\": which [[" + head + "]]? e.g. \"" + head + "[0]." + track.key + "\"");
        const toml::node* list = root_.get(head);
        const toml::array* tables = list ? list->as_array() : nullptr;
        const int count = tables ? int(tables->size()) : 0;
        if (std::all_of(selector.begin(), selector.end(), [](char c) { return c >= '0' && c <= '9'; })) {
            track.index = selector.size() > 6 ? count : std::stoi(selector);
            if (track.index >= count)
                fail(line, "'target' \"" + text + "\": the file has " + std::to_string(count) + " [[" + head + "]] table" +
                               (count == 1 ? "" : "s") + (count ? " (0.." + std::to_string(count - 1) + ")" : ""));
        } else if (head == "material") {
            std::vector<std::string_view> names;
            for (int i = 0; i < count; ++i)
                if (const toml::table* m = tables->get(size_t(i))->as_table())
                    if (auto name = m->get_as<std::string>("name")) {
                        names.push_back(name->get());
                        if (name->get() == selector) track.index = i;
                    }
            if (track.index < 0) {
                std::string message = "'target' \"" + text + "\": no [[material]] is named '" + selector + "'";
                if (auto s = nearest_key(selector, names)) message += "; did you mean '" + *s + "'?";
                fail(line, message);
            }
        } else {
            fail(line, "'target' \"" + text + "\": [[" + head + "]] tables are chosen by number, e.g. \"" + head + "[0]." +
                           track.key + "\"");
        }
        const toml::table* chosen = tables->get(size_t(track.index))->as_table();
        if (!chosen) fail(line, "'target' \"" + text + "\": every element of '" + head + "' must be a table");
        if (const toml::node* written = chosen->get(track.key); written && written->is_table())
            fail(line, "'target' \"" + text + "\": '" + track.key + "' is a texture node there; only numbers and colours are animated");
    }

    AnimationTrack track(const toml::table& t, KeyInterpolation fallback) const {
        reject_unknown_keys(t, kTrackKeys, "[[animation.track]]", file_);
        AnimationTrack track;
        track.line = line_of(t);
        for (std::string_view key : {"target", "at", "values"})
            if (!t.contains(key)) fail(line_of(t), "[[animation.track]] needs '" + std::string(key) + "'");
        const toml::node& target = *t.get("target");
        if (!target.is_string()) fail(line_of(target), "'target' in [[animation.track]] must be a string, not " + type_text(target.type()));
        track.target = target.as_string()->get();
        parse_target(track, target);
        track.interpolation = fallback;
        if (const toml::node* i = t.get("interpolation")) track.interpolation = interpolation(*i, "'interpolation' in [[animation.track]]");

        const toml::node& at = *t.get("at");
        const toml::array* frames = at.as_array();
        if (!frames || frames->empty())
            fail(line_of(at), "'at' in [[animation.track]] must be an array of frames, e.g. [0, 24, 48]");
        for (const toml::node& f : *frames) {
            track.at.push_back(number(f, "'at' in [[animation.track]]"));
            if (track.at.size() > 1 && !(track.at.back() > track.at[track.at.size() - 2]))
                fail(line_of(f), "'at' in [[animation.track]] must increase from key to key (" +
                                     number_text(track.at[track.at.size() - 2]) + " then " + number_text(track.at.back()) + ")");
        }
        const toml::node& values = *t.get("values");
        track.line = line_of(values);
        const toml::array* list = values.as_array();
        if (!list) fail(line_of(values), "'values' in [[animation.track]] must be an array of values, one per frame of 'at'");
        if (list->size() != track.at.size())
            fail(line_of(values), "'values' in [[animation.track]] has " + std::to_string(list->size()) + " value" +
                                      (list->size() == 1 ? "" : "s") + " for " + std::to_string(track.at.size()) +
                                      " frame" + (track.at.size() == 1 ? "" : "s") + " in 'at'");
        const AnimatableKeys keys = animatable(track.table);
        track.scalar = list->get(0)->is_number();
        const bool vector_key = contains(keys.vectors, track.key), number_key = contains(keys.numbers, track.key);
        for (const toml::node& v : *list) {
            const std::string label = "'values' of \"" + track.target + "\"";
            if (v.is_number() != track.scalar)
                fail(line_of(v), label + " must all be numbers or all be arrays of 3 numbers");
            if (track.scalar && !number_key) fail(line_of(v), label + " must be arrays of 3 numbers");
            if (!track.scalar && !vector_key) fail(line_of(v), label + " must be numbers");
            track.values.push_back(numbers(v, label));
            if (!track.scalar && track.values.back().size() != 3) fail(line_of(v), label + " must be arrays of 3 numbers");
        }
        return track;
    }

    Orbit orbit(const toml::node& n, const Animation& a) const {
        const toml::table* t = n.as_table();
        if (!t) fail(line_of(n), "'orbit' in [animation] must be a table ([animation.orbit])");
        reject_unknown_keys(*t, kOrbitKeys, "[animation.orbit]", file_);
        Orbit o;
        o.line = line_of(*t);
        const toml::node* camera = root_.get("camera");
        const toml::table* c = camera ? camera->as_table() : nullptr;
        if (!c || !c->contains("position"))
            fail(o.line, "[animation.orbit] turns the camera's 'position': the file needs a [camera] with one");
        for (const AnimationTrack& track : a.tracks)
            if (track.table == "camera" && (track.key == "position" || track.key == "look_at"))
                fail(track.line, "\"" + track.target + "\" is animated by [animation.orbit] already");
        o.position = vec3(*c->get("position"), "'position' in [camera]");
        o.center = Camera{}.look_at;
        if (const toml::node* look = c->get("look_at")) o.center = vec3(*look, "'look_at' in [camera]");
        if (const toml::node* center = t->get("center")) o.center = vec3(*center, "'center' in [animation.orbit]");
        if (const toml::node* axis = t->get("axis")) {
            o.axis = vec3(*axis, "'axis' in [animation.orbit]");
            if (!(length(o.axis) > 0)) fail(line_of(*axis), "'axis' in [animation.orbit] must not be the zero vector");
        }
        o.axis = normalize(o.axis);
        if (const toml::node* turns = t->get("turns")) o.turns = number(*turns, "'turns' in [animation.orbit]");
        return o;
    }

    const toml::table& root_;
    const std::string& file_;
};

// A TOML value node parsed at `line` of `file`, so the scene reader's messages about it name
// the line of the track that made it.
template <typename Node>
void assign(toml::table& table, const std::string& key, const std::string& value_text, int line, const std::string& file) {
    std::string text(size_t(std::max(0, line - 1)), '\n');
    text += "v = " + value_text + "\n";
    toml::table parsed = toml::parse(text, std::string_view(file));
    table.insert_or_assign(key, std::move(*parsed.get("v")->as<Node>()));
}

// A double as a TOML float that reads back as the same double.
std::string float_text(double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    std::string s = buffer;
    if (s.find_first_of(".en") == std::string::npos) s += ".0";
    return s;
}

toml::table& table_of(toml::table& root, const AnimationTrack& track) {
    if (track.table == "camera") return *root.get("camera")->as_table();
    return *root.get(track.table)->as_array()->get(size_t(track.index))->as_table();
}

}  // namespace

std::optional<Animation> read_animation(const toml::table& root, const std::string& file) { return Reader(root, file).read(); }

void apply_animation(toml::table& root, const Animation& animation, double frame, const std::string& file) {
    for (const AnimationTrack& track : animation.tracks) {
        const std::vector<double> v = evaluate_track(track, frame);
        toml::table& table = table_of(root, track);
        if (track.scalar)
            assign<double>(table, track.key, float_text(v[0]), track.line, file);
        else
            assign<toml::array>(table, track.key,
                                "[" + float_text(v[0]) + ", " + float_text(v[1]) + ", " + float_text(v[2]) + "]",
                                track.line, file);
    }
    if (const std::optional<Orbit>& o = animation.orbit) {
        // Rodrigues' rotation of the camera's offset from the centre about the unit axis k:
        //   v' = v cos(a) + (k x v) sin(a) + k (k . v)(1 - cos(a)),  a = 2 pi turns (frame - start) / frames,
        // so the last frame stops one step short of the first and a loop of it repeats seamlessly.
        toml::table& camera = *root.get("camera")->as_table();
        const double v[3] = {double(o->position.x) - o->center.x, double(o->position.y) - o->center.y,
                             double(o->position.z) - o->center.z};
        const double k[3] = {o->axis.x, o->axis.y, o->axis.z};
        const double a = 2 * M_PI * o->turns * (frame - animation.start) / animation.frame_count();
        const double c = std::cos(a), s = std::sin(a), kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
        const double kxv[3] = {k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]};
        const double center[3] = {o->center.x, o->center.y, o->center.z};
        std::string position = "[", look_at = "[";
        for (int i = 0; i < 3; ++i) {
            const double turned = v[i] * c + kxv[i] * s + k[i] * kv * (1 - c);
            position += float_text(center[i] + turned) + (i < 2 ? ", " : "]");
            look_at += float_text(center[i]) + (i < 2 ? ", " : "]");
        }
        assign<toml::array>(camera, "position", position, o->line, file);
        assign<toml::array>(camera, "look_at", look_at, o->line, file);
    }
    root.erase("animation");
}

}  // namespace senca
