#include "scene/scene_loader.h"

#include <malloc.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "core/image_file.h"
#include "core/memory_budget.h"
#include "scene/animation_reader.h"
#include "scene/cube_map.h"
#include "scene/displacement.h"
#include "scene/assimp_loader.h"
#include "scene/gltf_loader.h"
#include "scene/key_suggestion.h"
#include "scene/obj_loader.h"
#include "scene/primitives.h"
#include "scene/scene_check.h"
#include "scene/tangents.h"
#include "scene/texcoords.h"
#include "scene/vertex_colors.h"
#include "scene/toml_text.h"
#include "scene/vertex_normals.h"
#include "texture/node_parser.h"

namespace senca {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kTopKeys[] = {"output", "camera",   "shading", "fog",         "light",
                                         "material", "object", "environment", "shadows", "animation"};
constexpr std::string_view kOutputKeys[] = {"width", "height", "background", "encoding", "samples", "exposure",
                                            "tone_map"};
constexpr std::string_view kCameraKeys[] = {"projection", "position", "look_at", "up", "fov_y", "height", "near", "far"};
constexpr std::string_view kShadingKeys[] = {"method", "specular",      "local_viewer", "global_ambient", "two_sided",
                                             "interpolation", "flat", "cull",         "clamp"};
constexpr std::string_view kFogKeys[] = {"mode", "start", "end", "density", "color", "distance", "height", "falloff"};
constexpr std::string_view kEnvironmentKeys[] = {"color", "image", "cube", "intensity", "rotation"};
constexpr std::string_view kLightKeys[] = {"type",     "position", "direction",   "ambient", "diffuse",
                                           "specular", "attenuation", "cutoff", "exponent", "inner_cutoff",
                                           "shadows"};
constexpr std::string_view kShadowKeys[] = {"enabled", "resolution", "filter", "bias", "normal_offset"};
constexpr std::string_view kMaterialKeys[] = {"name",     "ambient", "diffuse",   "specular", "shininess",
                                              "emission", "opacity", "alpha_cutoff", "bsdf", "roughness", "ior", "metallic",
                                              "normal",   "normal_scale", "bump", "bump_scale",
                                              // displacement mapping (scene/displacement.h)
                                              "displacement", "displacement_scale", "tessellation_level",
                                              "tessellation_edge_pixels",
                                              // environment reflection (shading/environment_map.h)
                                              "reflectivity", "fresnel", "reflection_roughness", "reflection_mode"};
constexpr std::string_view kObjectKeys[] = {"mesh",     "material", "translate", "rotate",       "scale",
                                            "normals",  "crease",   "subdivisions", "segments", "rings",
                                            "divisions", "major",   "minor",     "sides",        "tessellation",
                                            "texcoords", "uv_scale", "uv_axis", "animation", "vertex_colors"};
constexpr std::string_view kPrimitives[] = {"sphere", "uv-sphere", "plane", "cube", "torus", "teapot"};

// Output size limits: a 16384-pixel side, and 8192^2 = 64 Mi pixels in all.
constexpr int64_t kMaxSide = 16384;
constexpr int64_t kMaxPixels = int64_t(8192) * 8192;
// Upper bounds on tessellation counts, so a typo cannot ask for billions of triangles.
constexpr int64_t kMaxSegments = 1024;

// A numeric range for messages and checks: "in [0, 90]", "> 0", "> 0 and < 180", ">= 0".
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false, hi_open = false;

    bool contains(double v) const {
        return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    }
    std::string text() const {
        bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
        if (has_lo && has_hi && !lo_open && !hi_open) return "in [" + number_text(lo) + ", " + number_text(hi) + "]";
        std::string s;
        if (has_lo) s += (lo_open ? "> " : ">= ") + number_text(lo);
        if (has_hi) s += (has_lo ? " and " : "") + std::string(hi_open ? "< " : "<= ") + number_text(hi);
        return s;
    }
};
const Range kAny{};
const Range kNonNegative{0.0};
const Range kPositive{0.0, std::numeric_limits<double>::infinity(), true};
// Colours, intensities and fog densities (scene/scene_check.h: kMaxColour).
const Range kColour{0.0, 1e6};
// World-space points (scene/scene_check.h: the supported coordinate range).
const Range kCoordinate{-1e18, 1e18};
static_assert(kMaxCoordinate == float(1e18));

// Reads the keys of one TOML table, with its name for messages ("[output]", "[[light]]").
// Every accessor checks the type, finiteness and range, and throws InputError at the
// offending node's line.
class Section {
public:
    Section(const std::string& file, const toml::table& table, std::string where)
        : file_(file), table_(table), where_(std::move(where)) {}

    const toml::table& table() const { return table_; }
    const std::string& where() const { return where_; }
    int line() const { return line_of(table_); }
    bool has(std::string_view key) const { return table_.contains(key); }
    const toml::node* node(std::string_view key) const { return table_.get(key); }
    int line(std::string_view key) const {
        const toml::node* n = node(key);
        return n ? line_of(*n) : line();
    }

    [[noreturn]] void fail(int line, const std::string& message) const { throw InputError(file_, line, message); }
    [[noreturn]] void fail(std::string_view key, const std::string& message) const { fail(line(key), message); }
    std::string label(std::string_view key) const { return in_quotes(key) + " in " + where_; }

    // Unknown keys are errors, the earliest in the file first, with the nearest valid key.
    void allow_only(Keys valid) const { reject_unknown_keys(table_, valid, where_, file_); }

    [[noreturn]] void wrong_type(std::string_view key, const toml::node& n, const std::string& expected) const {
        fail(line_of(n), label(key) + " must be " + expected + ", not " + type_text(n.type()));
    }

    // A number node (integers allowed) as a finite float.
    float to_float(std::string_view key, const toml::node& n, const std::string& expected) const {
        double v;
        if (auto i = n.as_integer()) v = static_cast<double>(i->get());
        else if (auto f = n.as_floating_point()) v = f->get();
        else wrong_type(key, n, expected);
        if (!std::isfinite(v) || !std::isfinite(static_cast<float>(v)))
            fail(line_of(n), label(key) + " must be a finite number (got " + number_text(v) + ")");
        return static_cast<float>(v);
    }

    std::optional<float> number(std::string_view key, const Range& range = kAny) const {
        const toml::node* n = node(key);
        if (!n) return std::nullopt;
        float v = to_float(key, *n, "a number");
        if (!range.contains(v)) fail(line_of(*n), label(key) + " must be " + range.text() + " (got " + number_text(v) + ")");
        return v;
    }
    float number(std::string_view key, float fallback, const Range& range = kAny) const {
        return number(key, range).value_or(fallback);
    }

    std::optional<int64_t> integer(std::string_view key, int64_t lo, int64_t hi) const {
        const toml::node* n = node(key);
        if (!n) return std::nullopt;
        auto i = n->as_integer();
        if (!i) wrong_type(key, *n, "an integer");
        int64_t v = i->get();
        if (v < lo || v > hi)
            fail(line_of(*n), label(key) + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                                  " (got " + std::to_string(v) + ")");
        return v;
    }
    int integer(std::string_view key, int fallback, int64_t lo, int64_t hi) const {
        return static_cast<int>(integer(key, lo, hi).value_or(fallback));
    }

    std::optional<bool> boolean(std::string_view key) const {
        const toml::node* n = node(key);
        if (!n) return std::nullopt;
        auto b = n->as_boolean();
        if (!b) wrong_type(key, *n, "true or false");
        return b->get();
    }
    bool boolean(std::string_view key, bool fallback) const { return boolean(key).value_or(fallback); }

    std::optional<std::string> string(std::string_view key) const {
        const toml::node* n = node(key);
        if (!n) return std::nullopt;
        auto s = n->as_string();
        if (!s) wrong_type(key, *n, "a string");
        return s->get();
    }

    // An array of exactly 3 numbers, each in range.
    std::optional<Vec3> vec3(std::string_view key, const Range& range = kAny) const {
        const toml::node* n = node(key);
        if (!n) return std::nullopt;
        const char* expected = "an array of 3 numbers";
        auto array = n->as_array();
        if (!array) wrong_type(key, *n, expected);
        if (array->size() != 3)
            fail(line_of(*n), label(key) + " must be " + expected + " (got " + std::to_string(array->size()) +
                                  (array->size() == 1 ? " element)" : " elements)"));
        Vec3 v;
        for (int i = 0; i < 3; ++i) {
            const toml::node& e = *array->get(static_cast<size_t>(i));
            if (!e.is_number())
                fail(line_of(e), label(key) + " must be " + expected + "; element " + std::to_string(i + 1) + " is " +
                                     type_text(e.type()));
            v[i] = to_float(key, e, "a number");
            if (!range.contains(v[i]))
                fail(line_of(e), label(key) + " components must be " + range.text() + " (got " + number_text(v[i]) + ")");
        }
        return v;
    }
    Vec3 vec3(std::string_view key, const Vec3& fallback, const Range& range = kAny) const {
        return vec3(key, range).value_or(fallback);
    }
    Color colour(std::string_view key, const Color& fallback) const { return vec3(key, fallback, kColour); }

    // One of a fixed set of strings, mapped to an enum.
    template <typename E, size_t N>
    E choice(std::string_view key, E fallback, const std::string_view (&names)[N], const E (&values)[N]) const {
        const std::optional<std::string> s = string(key);
        return senca::choice(s, fallback, names, values, label(key), file_, line(key));
    }

private:
    const std::string& file_;
    const toml::table& table_;
    std::string where_;
};

std::string read_text(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw InputError(path, 0, "cannot open file (no such file)");
    if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "cannot open file (not a regular file)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open file");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string lowercase_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// A name not yet used by any material in the list: "name", else "name#2", "name#3", ...
std::string unique_material_name(const std::vector<Material>& materials, const std::string& name) {
    auto taken = [&](const std::string& n) {
        return std::any_of(materials.begin(), materials.end(), [&](const Material& m) { return m.name == n; });
    };
    if (!taken(name)) return name;
    for (int i = 2;; ++i)
        if (std::string candidate = name + "#" + std::to_string(i); !taken(candidate)) return candidate;
}

// The image size the caller asks for, in place of the file's.
void apply_size(Scene& scene, const LoadOptions& options) {
    if (options.width) scene.output.width = *options.width;
    if (options.height) scene.output.height = *options.height;
}

class SceneReader {
public:
    SceneReader(std::string path, const toml::table& root, const LoadOptions& options)
        : path_(std::move(path)), root_(root), options_(options) {
        scene_.source = path_;
    }

    Scene read() {
        check_top_level();
        if (auto t = table("output")) read_output(*t);
        apply_size(scene_, options_);
        bool has_camera = false;
        if (auto t = table("camera")) {
            read_camera(*t);
            has_camera = true;
        }
        if (auto t = table("shading")) read_shading(*t);
        if (auto t = table("fog")) read_fog(*t);
        if (auto t = table("environment")) read_environment(*t);
        std::optional<Section> shadows = table("shadows");
        if (shadows) read_shadows(*shadows);
        for (const toml::table* t : tables("light")) read_light(Section(path_, *t, "[[light]]"));
        check_shadow_map_memory(shadows);
        for (const toml::table* t : tables("material")) read_material(Section(path_, *t, "[[material]]"));
        file_materials_ = scene_.materials.size();
        for (const toml::table* t : tables("object")) read_object(Section(path_, *t, "[[object]]"));
        if (scene_.materials.empty()) scene_.materials.push_back(default_material());
        if (!has_camera) frame_camera(scene_);
        // Displacement needs the whole mesh and the camera; a framed camera is framed again
        // around the displaced mesh, which may have grown out of its view.
        if (apply_displacement(scene_, displacement_sources()) && !has_camera) frame_camera(scene_);
        check_height_fog();
        check_world_scene(scene_, options_.passes);
        return std::move(scene_);
    }

private:
    [[noreturn]] void fail(int line, const std::string& message) const { throw InputError(path_, line, message); }

    // Per [[material]] (the first entries of scene_.materials), where apply_displacement's
    // messages point: the tessellation key when given, else 'displacement'.
    std::vector<MaterialSource> displacement_sources() const {
        std::vector<MaterialSource> sources;
        for (const toml::table* t : tables("material")) {
            const Section m(path_, *t, "[[material]]");
            const char* key = m.has("tessellation_level")         ? "tessellation_level"
                              : m.has("tessellation_edge_pixels") ? "tessellation_edge_pixels"
                                                                  : "displacement";
            sources.push_back({path_, m.line(key)});
        }
        return sources;
    }

    void check_top_level() const {
        const toml::key* earliest = nullptr;
        for (auto&& [key, value] : root_) {
            (void)value;
            if (std::find(std::begin(kTopKeys), std::end(kTopKeys), key.str()) == std::end(kTopKeys) &&
                (!earliest || line_of(key) < line_of(*earliest)))
                earliest = &key;
        }
        if (!earliest) return;
        const toml::node& value = *root_.get(earliest->str());
        bool is_table = value.is_table() || value.is_array_of_tables();
        std::string name = std::string(earliest->str());
        std::string message = is_table ? "unknown table " + in_quotes(name) : "unknown key " + in_quotes(name) + " at the top level";
        if (auto suggestion = nearest_key(name, kTopKeys)) {
            message += "; did you mean " + in_quotes(*suggestion) + "?";
        } else if (!is_table) {
            // A key written above its table, like width = 640 before [output].
            struct Owner { std::string_view table; Keys keys; };
            const Owner owners[] = {{"output", kOutputKeys}, {"camera", kCameraKeys}, {"shading", kShadingKeys},
                                    {"fog", kFogKeys}, {"environment", kEnvironmentKeys},
                                    {"shadows", kShadowKeys}};
            for (const Owner& o : owners)
                if (std::find(o.keys.begin(), o.keys.end(), name) != o.keys.end()) {
                    message += "; did you mean to put it under [" + std::string(o.table) + "]?";
                    break;
                }
        } else {
            message += " (valid tables: " + keys_text(kTopKeys) + ")";
        }
        fail(line_of(*earliest), message);
    }

    // A single table such as [output]; absent gives nullopt.
    std::optional<Section> table(std::string_view name) const {
        const toml::node* n = root_.get(name);
        if (!n) return std::nullopt;
        if (!n->is_table())
            fail(line_of(*n), in_quotes(name) + " must be a table ([" + std::string(name) + "]), not " + type_text(n->type()));
        return Section(path_, *n->as_table(), "[" + std::string(name) + "]");
    }

    // An array of tables such as [[light]]; absent gives none.
    std::vector<const toml::table*> tables(std::string_view name) const {
        std::vector<const toml::table*> result;
        const toml::node* n = root_.get(name);
        if (!n) return result;
        const toml::array* array = n->as_array();
        if (!array)
            fail(line_of(*n), in_quotes(name) + " must be an array of tables ([[" + std::string(name) + "]]), not " +
                                  type_text(n->type()));
        for (const toml::node& e : *array) {
            if (!e.is_table())
                fail(line_of(e), "every element of " + in_quotes(name) + " must be a table ([[" + std::string(name) +
                                     "]]), not " + type_text(e.type()));
            result.push_back(e.as_table());
        }
        return result;
    }

    void read_output(const Section& s) {
        s.allow_only(kOutputKeys);
        OutputSettings& o = scene_.output;
        o.width = s.integer("width", o.width, 1, kMaxSide);
        o.height = s.integer("height", o.height, 1, kMaxSide);
        if (int64_t(o.width) * o.height > kMaxPixels)
            s.fail(s.has("height") ? "height" : "width",
                   "the image in [output] is too large: " + std::to_string(o.width) + " x " + std::to_string(o.height) +
                       " is over 67108864 pixels (8192 x 8192)");
        if (auto over = output_memory_problem(o, false)) s.fail(s.has("height") ? "height" : "width", *over);
        o.background = s.colour("background", o.background);
        static constexpr std::string_view encodings[] = {"srgb", "linear"};
        static constexpr Encoding encoding_values[] = {Encoding::Srgb, Encoding::Linear};
        o.encoding = s.choice("encoding", o.encoding, encodings, encoding_values);
        if (auto samples = s.integer("samples", 1, 16)) {
            if (*samples != 1 && *samples != 4 && *samples != 16)
                s.fail("samples", s.label("samples") + " must be 1, 4 or 16 (got " + std::to_string(*samples) + ")");
            o.samples = static_cast<int>(*samples);
        }
        // Exposure in stops and the tone map of 8-bit outputs (core/tone_map.h).
        o.tone_mapping.exposure = s.number("exposure", o.tone_mapping.exposure, Range{-64, 64});
        static constexpr std::string_view tone_maps[] = {"clamp", "reinhard", "reinhard-white", "aces", "filmic"};
        static constexpr ToneMapOperator tone_map_values[] = {ToneMapOperator::Clamp, ToneMapOperator::Reinhard,
                                                              ToneMapOperator::ReinhardWhite, ToneMapOperator::Aces,
                                                              ToneMapOperator::Filmic};
        o.tone_mapping.op = s.choice("tone_map", o.tone_mapping.op, tone_maps, tone_map_values);
    }

    void read_camera(const Section& s) {
        s.allow_only(kCameraKeys);
        Camera& c = scene_.camera;
        static constexpr std::string_view projections[] = {"perspective", "orthographic"};
        static constexpr Projection projection_values[] = {Projection::Perspective, Projection::Orthographic};
        c.projection = s.choice("projection", c.projection, projections, projection_values);
        c.position = s.vec3("position", c.position, kCoordinate);
        c.look_at = s.vec3("look_at", c.look_at, kCoordinate);
        c.up = s.vec3("up", c.up);
        c.fov_y_degrees = s.number("fov_y", c.fov_y_degrees, Range{0, 180, true, true});
        c.ortho_height = s.number("height", c.ortho_height, kPositive);
        c.near = s.number("near", c.near, kPositive);
        c.far = s.number("far", c.far, kPositive);
        if (!(c.far > c.near))
            s.fail(s.has("far") ? "far" : "near", "'far' in [camera] must be greater than 'near' (near " +
                                                      number_text(c.near) + ", far " + number_text(c.far) + ")");
        Vec3 view = c.look_at - c.position;
        if (!(length(view) > 0))
            s.fail(s.has("look_at") ? "look_at" : "position", "'position' and 'look_at' in [camera] must differ");
        if (!(length(cross(normalize(view), normalize(c.up))) > 1e-6f))
            s.fail("up", "'up' in [camera] must not be zero or parallel to the view direction (look_at - position)");
    }

    void read_shading(const Section& s) {
        s.allow_only(kShadingKeys);
        ShadingSettings& sh = scene_.shading;
        static constexpr std::string_view methods[] = {"flat", "gouraud", "phong"};
        static constexpr ShadingMethod method_values[] = {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong};
        sh.method = s.choice("method", sh.method, methods, method_values);
        static constexpr std::string_view speculars[] = {"phong", "blinn"};
        static constexpr SpecularModel specular_values[] = {SpecularModel::Phong, SpecularModel::Blinn};
        sh.specular = s.choice("specular", sh.specular, speculars, specular_values);
        sh.local_viewer = s.boolean("local_viewer", sh.local_viewer);
        sh.global_ambient = s.colour("global_ambient", sh.global_ambient);
        sh.two_sided = s.boolean("two_sided", sh.two_sided);
        static constexpr std::string_view interpolations[] = {"perspective", "screen"};
        static constexpr Interpolation interpolation_values[] = {Interpolation::Perspective, Interpolation::Screen};
        sh.interpolation = s.choice("interpolation", sh.interpolation, interpolations, interpolation_values);
        static constexpr std::string_view flats[] = {"centroid", "provoking-vertex"};
        static constexpr FlatSource flat_values[] = {FlatSource::Centroid, FlatSource::ProvokingVertex};
        sh.flat = s.choice("flat", sh.flat, flats, flat_values);
        static constexpr std::string_view culls[] = {"none", "back", "front"};
        static constexpr Culling cull_values[] = {Culling::None, Culling::Back, Culling::Front};
        sh.cull = s.choice("cull", sh.cull, culls, cull_values);
        sh.clamp = s.boolean("clamp", sh.clamp);
    }

    void read_fog(const Section& s) {
        s.allow_only(kFogKeys);
        Fog& f = scene_.fog;
        static constexpr std::string_view modes[] = {"none", "linear", "exp", "exp2", "height"};
        static constexpr FogMode mode_values[] = {FogMode::None, FogMode::Linear, FogMode::Exp, FogMode::Exp2,
                                                  FogMode::Height};
        f.mode = s.choice("mode", f.mode, modes, mode_values);
        f.start = s.number("start", f.start);
        f.end = s.number("end", f.end);
        f.density = s.number("density", f.density, kColour);
        f.color = s.colour("color", f.color);
        static constexpr std::string_view distances[] = {"planar", "radial"};
        static constexpr FogDistance distance_values[] = {FogDistance::Planar, FogDistance::Radial};
        f.distance = s.choice("distance", f.distance, distances, distance_values);
        const bool height = f.mode == FogMode::Height;
        for (std::string_view key : {std::string_view("height"), std::string_view("falloff")})
            if (s.has(key) && !height)
                s.fail(key, in_quotes(key) + " in [fog] applies to mode = \"height\" only");
        if (height) {
            for (std::string_view key : {std::string_view("start"), std::string_view("end"), std::string_view("distance")})
                if (s.has(key))
                    s.fail(key, in_quotes(key) + " in [fog] does not apply to height fog (it integrates its density "
                                                 "along the whole ray to the eye)");
            f.height = s.number("height", f.height);
            f.falloff = s.number("falloff", f.falloff, kColour);
        }
        // Linear fog divides by end - start.
        if (f.mode == FogMode::Linear && f.end == f.start)
            s.fail(s.has("end") ? "end" : (s.has("start") ? "start" : "mode"),
                   "'end' and 'start' in [fog] must differ for linear fog (both " + number_text(f.start) + ")");
    }

    // Height fog integrates e^(-falloff (y - height)) between the eye and each point: the
    // exponents must stay within double range (e^709) over the heights of the scene.
    void check_height_fog() const {
        const Fog& f = scene_.fog;
        if (f.mode != FogMode::Height || scene_.mesh.positions.empty()) return;
        const Bounds b = mesh_bounds(scene_.mesh);
        const float eye = scene_.camera.position.y;
        const double reach = std::max({std::abs(double(b.lo.y) - eye), std::abs(double(b.hi.y) - eye),
                                       std::abs(double(eye) - f.height)});
        constexpr double kMaxExponent = 700.0;
        if (double(f.falloff) * reach <= kMaxExponent) return;
        const std::optional<Section> fog = table("fog");
        fail(fog ? fog->line("falloff") : 0,
             "'falloff' in [fog] is " + number_text(f.falloff) + ", and the scene spans " + number_text(float(reach)) +
                 " in height from the eye or the fog's height: e^(falloff x height) overflows; 'falloff' must be at most " +
                 number_text(float(kMaxExponent / reach)) + " here");
    }

    // [shadows]: the rasterizer's shadow maps (raster/shadow_maps.h).
    void read_shadows(const Section& s) {
        s.allow_only(kShadowKeys);
        ShadowSettings& sh = scene_.shadows;
        sh.enabled = s.boolean("enabled", sh.enabled);
        sh.resolution = s.integer("resolution", sh.resolution, 16, 8192);
        sh.filter = s.integer("filter", sh.filter, 0, 9);
        sh.bias = s.number("bias", sh.bias, Range{0, 100});
        sh.normal_offset = s.number("normal_offset", sh.normal_offset, Range{0, 100});
    }

    // The texels of every shadow map the lights will need, against the memory budget.
    void check_shadow_map_memory(const std::optional<Section>& shadows) const {
        const ShadowSettings& sh = scene_.shadows;
        if (!sh.enabled) return;
        int64_t texels = 0;
        for (const Light& light : scene_.lights)
            if (light.casts_shadows) texels += shadow_map_layout(light, sh).texels();
        const auto over = over_memory_budget(texels * kBytesPerShadowTexel,
                                             "the shadow maps of " + std::to_string(scene_.lights.size()) +
                                                 " lights at resolution " + std::to_string(sh.resolution),
                                             "lower [shadows] resolution or set shadows = false on some lights");
        if (!over) return;
        const int line = shadows && shadows->has("resolution") ? shadows->line("resolution") : (shadows ? shadows->line() : 1);
        fail(line, *over);
    }

    // [environment]: a constant sky (color), a latitude-longitude image or a cube map, scaled and turned.
    void read_environment(const Section& s) {
        s.allow_only(kEnvironmentKeys);
        Environment e;
        const bool has_color = s.has("color"), has_image = s.has("image"), has_cube = s.has("cube");
        if (has_color && has_image)
            s.fail(std::max(s.line("color"), s.line("image")),
                   "[environment] takes either 'color' or 'image', not both");
        if (has_cube && (has_color || has_image)) {
            const std::string other = has_color ? "color" : "image";
            s.fail(std::max(s.line("cube"), s.line(other)), "[environment] takes either '" + other + "' or 'cube', not both");
        }
        if (!has_color && !has_image && !has_cube)
            s.fail(s.line(), "[environment] needs 'color = [r, g, b]' (a constant sky) or 'image = \"FILE\"' (a map) or "
                             "'cube = [\"px\", \"nx\", \"py\", \"ny\", \"pz\", \"nz\"]' (a cube map)");
        if (has_cube) {
            // Six faces converted to the equirectangular map (scene/cube_map.h).
            e.image = read_cube_map(*s.node("cube"), path_, fs::path(path_).parent_path());
            e.image_path = path_ + " [environment] cube";
        }
        e.color = s.colour("color", e.color);
        e.intensity = s.number("intensity", e.intensity, kColour);
        e.rotation_degrees = s.number("rotation", e.rotation_degrees);
        if (has_image) {
            const std::string name = *s.string("image");
            const std::string ext = lowercase_extension(name);
            constexpr std::string_view kImageTypes[] = {".hdr", ".exr", ".png", ".jpg", ".jpeg"};
            if (std::find(std::begin(kImageTypes), std::end(kImageTypes), ext) == std::end(kImageTypes))
                s.fail("image", "'image' in [environment] must be an .hdr, .exr, .png or .jpg file (got \"" + name + "\")");
            const fs::path resolved = fs::path(path_).parent_path() / name;
            std::error_code ec;
            if (!fs::is_regular_file(resolved, ec))
                s.fail("image", "cannot open environment image '" + name + "' (looked for " + resolved.string() + ")");
            e.image_path = resolved.string();
            try {
                // 8-bit maps are sRGB-encoded, as PNG and JPEG files almost always are.
                e.image = read_image(e.image_path, OutputEncoding::Srgb);
            } catch (const InputError& error) {
                s.fail("image", "cannot read environment image '" + name + "': " + error.message());
            }
            // Radiance is finite and never negative; a float file may hold anything.
            for (size_t i = 0; i < e.image.pixels.size(); ++i) {
                const Color& c = e.image.pixels[i];
                if (!is_finite(c) || c.x < 0 || c.y < 0 || c.z < 0)
                    s.fail("image", "environment image '" + name + "' has a negative or non-finite value at pixel (" +
                                        std::to_string(i % size_t(e.image.width)) + ", " +
                                        std::to_string(i / size_t(e.image.width)) + ")");
            }
        }
        scene_.environment = std::move(e);
    }

    void read_light(const Section& s) {
        s.allow_only(kLightKeys);
        Light light;
        static constexpr std::string_view types[] = {"directional", "point", "spot"};
        static constexpr LightType type_values[] = {LightType::Directional, LightType::Point, LightType::Spot};
        if (!s.has("type")) s.fail(s.line(), "[[light]] needs a 'type': " + choices_text(types));
        light.type = s.choice("type", light.type, types, type_values);
        const bool directional = light.type == LightType::Directional;
        const bool spot = light.type == LightType::Spot;
        const std::string type_name = directional ? "directional" : spot ? "spot" : "point";

        // Keys that have no meaning for this type of light are mistakes, not silently ignored.
        auto does_not_apply = [&](std::string_view key, const std::string& why) {
            if (s.has(key)) s.fail(key, in_quotes(key) + " does not apply to a " + type_name + " light (" + why + ")");
        };
        if (directional) {
            does_not_apply("position", "it is infinitely far away; give its 'direction'");
            does_not_apply("attenuation", "it is infinitely far away, so its light does not fall off");
        } else if (!spot) {
            does_not_apply("direction", "it shines equally in every direction");
        }
        if (!spot) {
            does_not_apply("cutoff", "only spot lights have a cone");
            does_not_apply("exponent", "only spot lights have a cone");
            does_not_apply("inner_cutoff", "only spot lights have a cone");
        }
        auto require = [&](std::string_view key) {
            if (!s.has(key)) s.fail(s.line(), "a " + type_name + " light needs a " + in_quotes(key));
        };

        if (!directional) {
            require("position");
            light.position = *s.vec3("position", kCoordinate);
        }
        if (directional || spot) {
            require("direction");
            Vec3 d = *s.vec3("direction");
            if (!(length(d) > 0)) s.fail("direction", s.label("direction") + " must not be the zero vector");
            light.direction = normalize(d);
        }
        light.ambient = s.colour("ambient", light.ambient);
        light.diffuse = s.colour("diffuse", light.diffuse);
        light.specular = s.colour("specular", light.specular);
        if (auto k = s.vec3("attenuation", kNonNegative)) {
            if (k->x == 0 && k->y == 0 && k->z == 0)
                s.fail("attenuation", s.label("attenuation") + " must not be all zero (it divides the light)");
            light.constant_attenuation = k->x;
            light.linear_attenuation = k->y;
            light.quadratic_attenuation = k->z;
        }
        if (spot) {
            light.cutoff_degrees = s.number("cutoff", 30.0f, Range{0, 90});
            light.exponent = s.number("exponent", 0.0f, Range{0, 128});
            if (s.has("inner_cutoff")) {
                light.inner_cutoff_degrees = s.number("inner_cutoff", 0.0f, Range{0, 90});
                if (!(light.inner_cutoff_degrees < light.cutoff_degrees))
                    s.fail("inner_cutoff", s.label("inner_cutoff") + " must be smaller than 'cutoff' (" +
                                               number_text(light.cutoff_degrees) + "): the penumbra lies between them");
            }
        }
        light.casts_shadows = s.boolean("shadows", light.casts_shadows);
        scene_.lights.push_back(light);
    }

    void read_material(const Section& s) {
        s.allow_only(kMaterialKeys);
        Material m;
        auto name = s.string("name");
        if (!name) s.fail(s.line(), "[[material]] needs a 'name'");
        if (name->empty()) s.fail("name", "'name' in [[material]] must not be empty");
        if (auto it = material_lines_.find(*name); it != material_lines_.end())
            s.fail("name", "duplicate material name '" + *name + "' (first defined on line " + std::to_string(it->second) + ")");
        material_lines_[*name] = s.line("name");
        m.name = *name;
        // A parameter given as a table is a texture node (docs/textures.md); the constant then
        // keeps its default and the node gives the value at each point (shading/surface.h).
        auto textured = [&](std::string_view key) -> TextureNodePtr {
            const toml::node* n = s.node(key);
            if (!n || !n->is_table()) return nullptr;
            const TextureParseContext context{path_, fs::path(path_).parent_path(), &texture_cache_};
            return parse_texture_node(*n, in_quotes(key) + " in [[material]] " + in_quotes(m.name), context);
        };
        MaterialTextures& t = m.textures;
        if (!(t.ambient = textured("ambient"))) m.ambient = s.colour("ambient", m.ambient);
        if (!(t.diffuse = textured("diffuse"))) m.diffuse = s.colour("diffuse", m.diffuse);
        if (!(t.specular = textured("specular"))) m.specular = s.colour("specular", m.specular);
        if (!(t.shininess = textured("shininess"))) m.shininess = s.number("shininess", m.shininess, kNonNegative);
        if (!(t.emission = textured("emission"))) m.emission = s.colour("emission", m.emission);
        // Opacity: a number or a scalar texture node; alpha_cutoff turns the cut-out mask on (a
        // point exists where opacity >= alpha_cutoff, shading/surface.h). A node without a cutoff
        // would change nothing: the surface is opaque.
        if (!(t.opacity = textured("opacity"))) m.opacity = s.number("opacity", m.opacity, Range{0, 1});
        m.alpha_cutoff = s.number("alpha_cutoff", m.alpha_cutoff, Range{0, 1});
        if (t.opacity && !s.has("alpha_cutoff"))
            s.fail("opacity", "'opacity' as a texture node needs an 'alpha_cutoff' (the mask's threshold in [0, 1])");
        static constexpr std::string_view models[] = {"auto",    "lambert",    "phong",
                                                      "mirror",  "glass",      "conductor",
                                                      "plastic", "oren-nayar", "metallic-roughness"};
        static constexpr ScatteringModel model_values[] = {
            ScatteringModel::Auto,    ScatteringModel::Lambert,   ScatteringModel::Phong,
            ScatteringModel::Mirror,  ScatteringModel::Glass,     ScatteringModel::Conductor,
            ScatteringModel::Plastic, ScatteringModel::OrenNayar, ScatteringModel::MetallicRoughness};
        m.bsdf = s.choice("bsdf", m.bsdf, models, model_values);
        if (!(t.roughness = textured("roughness"))) m.roughness = s.number("roughness", m.roughness, Range{0, 1});
        m.ior = s.number("ior", m.ior, Range{1, 4});
        // Shading-normal maps: texture nodes only (a constant would change nothing).
        for (std::string_view key : {std::string_view("normal"), std::string_view("bump")})
            if (s.has(key) && !s.node(key)->is_table())
                s.fail(key, s.label(key) + " must be a texture node (a table such as { texture = \"image\", file = ... })");
        t.normal = textured("normal");
        t.bump = textured("bump");
        t.normal_scale = s.number("normal_scale", t.normal_scale);
        t.bump_scale = s.number("bump_scale", t.bump_scale);
        if (s.has("normal_scale") && !t.normal) s.fail("normal_scale", "'normal_scale' needs a 'normal' map");
        if (s.has("bump_scale") && !t.bump) s.fail("bump_scale", "'bump_scale' needs a 'bump' map");
        if (!(t.metallic = textured("metallic"))) m.metallic = s.number("metallic", m.metallic, Range{0, 1});
        if (s.has("metallic") && m.bsdf != ScatteringModel::MetallicRoughness)
            s.fail("metallic", "'metallic' applies to bsdf = \"metallic-roughness\" only (glTF's model)");
        // Displacement (scene/displacement.h): a texture node, or a number for a constant height;
        // the mesh moves once the whole scene and its camera are known (SceneReader::read).
        if (const toml::node* n = s.node("displacement"))
            t.displacement = n->is_table() ? textured("displacement")
                                           : std::make_shared<ConstantNode>(
                                                 Color(s.to_float("displacement", *n, "a number or a texture node")));
        for (std::string_view key : {std::string_view("displacement_scale"), std::string_view("tessellation_level"),
                                     std::string_view("tessellation_edge_pixels")})
            if (s.has(key) && !t.displacement) s.fail(key, in_quotes(key) + " needs a 'displacement' map");
        if (s.has("tessellation_level") && s.has("tessellation_edge_pixels"))
            s.fail(std::max(s.line("tessellation_level"), s.line("tessellation_edge_pixels")),
                   "[[material]] takes either 'tessellation_level' or 'tessellation_edge_pixels', not both");
        m.displacement_scale = s.number("displacement_scale", m.displacement_scale);
        m.tessellation_level = s.integer("tessellation_level", m.tessellation_level, 0, kMaxTessellationLevel);
        m.tessellation_edge_pixels = s.number("tessellation_edge_pixels", m.tessellation_edge_pixels, kPositive);
        // Environment reflection (lighting.h has the equation): a share of the environment, a
        // colour in [0, 1] or a texture node.
        if (!(t.reflectivity = textured("reflectivity")))
            m.reflectivity = s.vec3("reflectivity", m.reflectivity, Range{0, 1});
        m.fresnel = s.boolean("fresnel", m.fresnel);
        m.reflection_roughness = s.number("reflection_roughness", m.reflection_roughness, Range{0, 1});
        static constexpr std::string_view reflection_modes[] = {"mix", "add", "multiply"};
        static constexpr ReflectionMode reflection_mode_values[] = {ReflectionMode::Mix, ReflectionMode::Add,
                                                                    ReflectionMode::Multiply};
        m.reflection_mode = s.choice("reflection_mode", m.reflection_mode, reflection_modes, reflection_mode_values);
        scene_.materials.push_back(m);
    }

    // The material index a primitive gets when its [[object]] names none.
    uint32_t default_material_id() {
        if (file_materials_ > 0) return 0;
        if (!fallback_material_) {
            Material m = default_material();
            m.name = unique_material_name(scene_.materials, m.name);
            fallback_material_ = static_cast<uint32_t>(scene_.materials.size());
            scene_.materials.push_back(m);
        }
        return *fallback_material_;
    }

    // Which of the object keys belong to each primitive.
    static Keys primitive_keys(std::string_view mesh) {
        static constexpr std::string_view sphere[] = {"subdivisions"};
        static constexpr std::string_view uv_sphere[] = {"segments", "rings"};
        static constexpr std::string_view plane[] = {"divisions"};
        static constexpr std::string_view torus[] = {"major", "minor", "segments", "sides"};
        static constexpr std::string_view teapot[] = {"tessellation"};
        if (mesh == "sphere") return sphere;
        if (mesh == "uv-sphere") return uv_sphere;
        if (mesh == "plane") return plane;
        if (mesh == "torus") return torus;
        if (mesh == "teapot") return teapot;
        return {};
    }

    Mesh make_primitive(const Section& s, const std::string& name) const {
        if (name == "sphere") return make_icosphere(s.integer("subdivisions", 3, 0, 8));
        if (name == "uv-sphere")
            return make_uv_sphere(s.integer("segments", 64, 3, kMaxSegments), s.integer("rings", 32, 2, kMaxSegments));
        if (name == "plane") return make_plane(s.integer("divisions", 1, 1, kMaxSegments));
        if (name == "cube") return make_cube();
        if (name == "torus") {
            float major = s.number("major", 1.0f, kPositive);
            float minor = s.number("minor", 0.35f, kPositive);
            if (!(minor < major))
                s.fail(s.has("minor") ? "minor" : "major", "'minor' in [[object]] must be less than 'major' (minor " +
                                                               number_text(minor) + ", major " + number_text(major) + ")");
            return make_torus(major, minor, s.integer("segments", 64, 3, kMaxSegments), s.integer("sides", 32, 3, kMaxSegments));
        }
        return make_teapot(s.integer("tessellation", 8, 1, 64));
    }

    // T * Rz * Ry * Rx * S from translate, rotate (degrees) and scale.
    Mat4 object_transform(const Section& s) const {
        Vec3 t = s.vec3("translate", Vec3{0, 0, 0}, kCoordinate);
        Vec3 r = s.vec3("rotate", Vec3{0, 0, 0});
        Vec3 k{1, 1, 1};
        if (const toml::node* n = s.node("scale")) {
            if (n->is_array()) k = *s.vec3("scale");
            else if (n->is_number()) k = Vec3(s.to_float("scale", *n, "a number or an array of 3 numbers"));
            else s.wrong_type("scale", *n, "a number or an array of 3 numbers");
            if (k.x == 0 || k.y == 0 || k.z == 0) s.fail("scale", "'scale' in [[object]] must not be zero in any component");
        }
        return Mat4::translate(t) * Mat4::rotate({0, 0, 1}, radians(r.z)) * Mat4::rotate({0, 1, 0}, radians(r.y)) *
               Mat4::rotate({1, 0, 0}, radians(r.x)) * Mat4::scale(k);
    }

    void read_object(const Section& s) {
        s.allow_only(kObjectKeys);
        auto mesh_name = s.string("mesh");
        if (!mesh_name) s.fail(s.line(), "[[object]] needs a 'mesh': a built-in primitive (" + keys_text(kPrimitives) +
                                             ") or the path of an .obj file");
        const Mesh* given = nullptr;
        if (options_.meshes)
            if (auto it = options_.meshes->find(*mesh_name); it != options_.meshes->end()) given = &it->second;
        const bool primitive = !given && std::find(std::begin(kPrimitives), std::end(kPrimitives), *mesh_name) != std::end(kPrimitives);

        // Keys of another primitive (or of any primitive, for a file) are mistakes.
        Keys own = primitive_keys(*mesh_name);
        for (std::string_view key : {"subdivisions", "segments", "rings", "divisions", "major", "minor", "sides", "tessellation"})
            if (s.has(key) && std::find(own.begin(), own.end(), key) == own.end())
                s.fail(key, in_quotes(key) + " does not apply to mesh \"" + *mesh_name + "\"" +
                                (primitive ? (own.empty() ? " (it takes no parameters)" : " (it takes " + keys_text(own) + ")")
                                           : " (only built-in primitives take parameters)"));

        const std::string ext = lowercase_extension(*mesh_name);
        if (s.has("animation") && (given || (ext != ".gltf" && ext != ".glb")))
            s.fail("animation", s.label("animation") + " applies to glTF models (.gltf, .glb): their own node animations");

        std::optional<uint32_t> material;
        if (auto name = s.string("material")) {
            auto it = std::find_if(scene_.materials.begin(), scene_.materials.begin() + static_cast<long>(file_materials_),
                                   [&](const Material& m) { return m.name == *name; });
            if (it == scene_.materials.begin() + static_cast<long>(file_materials_)) {
                std::vector<std::string_view> names;
                for (size_t i = 0; i < file_materials_; ++i) names.push_back(scene_.materials[i].name);
                std::string message = "unknown material '" + *name + "'";
                if (auto suggestion = nearest_key(*name, names)) message += "; did you mean '" + *suggestion + "'?";
                else if (names.empty()) message += " (the scene defines no [[material]])";
                s.fail("material", message);
            }
            material = static_cast<uint32_t>(it - scene_.materials.begin());
        }

        static constexpr std::string_view normal_modes[] = {"auto", "uniform", "area", "angle"};
        enum class Normals { Auto, Uniform, Area, Angle };
        static constexpr Normals normal_values[] = {Normals::Auto, Normals::Uniform, Normals::Area, Normals::Angle};
        Normals normals = s.choice("normals", Normals::Auto, normal_modes, normal_values);
        float crease = s.number("crease", 60.0f, Range{0, 180});
        Mat4 transform = object_transform(s);

        // Texture coordinates: the mesh's own ("file", the default), or a projection.
        static constexpr std::string_view texcoord_modes[] = {"file", "planar", "spherical", "cylindrical"};
        enum class Texcoords { Own, Planar, Spherical, Cylindrical };
        static constexpr Texcoords texcoord_values[] = {Texcoords::Own, Texcoords::Planar, Texcoords::Spherical,
                                                        Texcoords::Cylindrical};
        Texcoords texcoords = s.choice("texcoords", Texcoords::Own, texcoord_modes, texcoord_values);
        static constexpr std::string_view axis_names[] = {"x", "y", "z"};
        static constexpr int axis_values[] = {0, 1, 2};
        int uv_axis = s.choice("uv_axis", 1, axis_names, axis_values);
        if (s.has("uv_axis") && texcoords == Texcoords::Own)
            s.fail("uv_axis", s.label("uv_axis") + " only applies with texcoords = \"planar\", \"spherical\" or \"cylindrical\"");
        std::optional<Vec2> uv_scale = texcoord_scale(s);
        const bool vertex_colors = s.boolean("vertex_colors", true);

        Mesh mesh;
        if (given) {
            mesh = *given;
            mesh.material_ids.assign(mesh.triangle_count(), material ? *material : default_material_id());
        } else if (primitive) {
            mesh = make_primitive(s, *mesh_name);
            uint32_t id = material ? *material : default_material_id();
            mesh.material_ids.assign(mesh.triangle_count(), id);
        } else {
            mesh = load_file_mesh(s, *mesh_name, material);
        }

        // The mesh's vertex colours multiply its materials' diffuse and ambient (scene/vertex_colors.h),
        // or are dropped with vertex_colors = false.
        if (vertex_colors) apply_vertex_colors(mesh, scene_.materials);
        else mesh.colors.clear();

        // Projections work in object space, about the mesh's own bounds, so they move with the object.
        switch (texcoords) {
            case Texcoords::Own:
                if (s.has("texcoords") && !mesh.has_texcoords())
                    s.fail("texcoords", "texcoords = \"file\" but mesh \"" + *mesh_name +
                                            "\" has no texture coordinates (no vt); use \"planar\", \"spherical\" or \"cylindrical\"");
                break;
            case Texcoords::Planar: project_texcoords(mesh, TexcoordProjection::Planar, uv_axis); break;
            case Texcoords::Spherical: project_texcoords(mesh, TexcoordProjection::Spherical, uv_axis); break;
            case Texcoords::Cylindrical: project_texcoords(mesh, TexcoordProjection::Cylindrical, uv_axis); break;
        }
        if (uv_scale) {
            if (!mesh.has_texcoords())
                s.fail("uv_scale", s.label("uv_scale") + " needs texture coordinates, and mesh \"" + *mesh_name +
                                       "\" has none; give it texcoords = \"planar\", \"spherical\" or \"cylindrical\"");
            scale_texcoords(mesh, uv_scale->x, uv_scale->y);
            for (size_t i = 0; i < mesh.texcoords.size(); ++i)
                for (float c : {mesh.texcoords[i].x, mesh.texcoords[i].y})
                    if (auto problem = coordinate_problem(c))
                        s.fail("uv_scale", s.label("uv_scale") + " takes a texture coordinate of vertex " +
                                               std::to_string(i) + " out of range: it " + *problem);
        }

        transform_mesh(mesh, transform);
        for (size_t i = 0; i < mesh.positions.size(); ++i)
            if (auto problem = coordinate_problem(mesh.positions[i]))
                s.fail(s.line(), "the transform of this [[object]] (translate, rotate, scale) takes its vertex " +
                                     std::to_string(i) + " out of range: it " + *problem);
        // A scale near zero (1e-30) overflows the inverse transpose that turns the normals.
        if (mesh.has_normals() && normals == Normals::Auto)
            for (size_t i = 0; i < mesh.normals.size(); ++i)
                if (!is_finite(mesh.normals[i]) || !(length(mesh.normals[i]) > 0.5f))
                    s.fail(s.line(), "the transform of this [[object]] (translate, rotate, scale) leaves the normal of "
                                     "its vertex " + std::to_string(i) + " " + point_text(mesh.normals[i]) +
                                     ", not a direction (a scale too close to zero?)");
        // Normals are computed in world space, so a non-uniform scale reshapes the averages as it does the mesh.
        if (normals != Normals::Auto || !mesh.has_normals()) {
            NormalWeighting w = normals == Normals::Uniform ? NormalWeighting::Uniform
                                : normals == Normals::Area  ? NormalWeighting::Area
                                                            : NormalWeighting::Angle;
            compute_vertex_normals(mesh, w, crease);
        }
        // Tangents last: they are built against the final, world-space normals.
        compute_tangents(mesh);
        append_mesh(scene_.mesh, mesh);
    }

    // uv_scale: one number for both u and v, or [u, v]; finite and not zero (negative mirrors).
    static std::optional<Vec2> texcoord_scale(const Section& s) {
        const toml::node* n = s.node("uv_scale");
        if (!n) return std::nullopt;
        const char* expected = "a number or an array of 2 numbers";
        Vec2 scale;
        if (n->is_number()) {
            scale.x = scale.y = s.to_float("uv_scale", *n, expected);
        } else if (const toml::array* array = n->as_array()) {
            if (array->size() != 2)
                s.fail(line_of(*n), s.label("uv_scale") + " must be " + expected + " (got " + std::to_string(array->size()) +
                                        (array->size() == 1 ? " element)" : " elements)"));
            for (size_t i = 0; i < 2; ++i) {
                const toml::node& e = *array->get(i);
                if (!e.is_number()) s.wrong_type("uv_scale", e, "a number");
                (i == 0 ? scale.x : scale.y) = s.to_float("uv_scale", e, "a number");
            }
        } else {
            s.wrong_type("uv_scale", *n, expected);
        }
        if (scale.x == 0 || scale.y == 0) s.fail("uv_scale", s.label("uv_scale") + " must not be zero in either component");
        return scale;
    }

    Mesh load_file_mesh(const Section& s, const std::string& name, std::optional<uint32_t> material) {
        std::string ext = lowercase_extension(name);
        const bool gltf = ext == ".gltf" || ext == ".glb";
        const bool assimp = !gltf && ext != ".obj" && assimp_reads(ext);
        if (ext != ".obj" && !gltf && !assimp) {
            std::string message = "unknown mesh \"" + name + "\"";
            if (auto suggestion = nearest_key(name, kPrimitives)) message += "; did you mean \"" + *suggestion + "\"?";
            else message += " (a built-in primitive: " + keys_text(kPrimitives) + "; or the path of an .obj, .gltf or .glb file)";
            s.fail("mesh", message);
        }
        fs::path resolved = fs::path(path_).parent_path() / name;
        std::error_code ec;
        if (!fs::is_regular_file(resolved, ec))
            s.fail("mesh", "cannot open mesh file '" + name + "' (looked for " + resolved.string() + ")");
        if (gltf) {
            // A glTF model as an object: its meshes (under their node transforms) and materials;
            // its cameras and lights belong to a whole scene and are left out here.
            const GltfPose pose = object_pose(s);
            GltfModel model;
            try {
                model = load_gltf(resolved.string(), pose);
            } catch (const InputError& e) {
                // The object chose an animation the model does not have: say so at its line.
                if (pose.time && e.file() == resolved.string() && e.message().rfind("no animation", 0) == 0)
                    s.fail("animation", "'" + name + "': " + e.message());
                throw;
            }
            for (const std::string& w : model.warnings) scene_.warnings.push_back(resolved.string() + ": " + w);
            if (model.camera || !model.lights.empty())
                scene_.warnings.push_back(resolved.string() + ": its cameras and lights are ignored in an [[object]]");
            return adopt_materials(std::move(model.mesh), model.materials, material);
        }
        if (assimp) {
            AssimpModel read = load_assimp(resolved.string());
            for (const std::string& w : read.warnings) scene_.warnings.push_back(resolved.string() + ": " + w);
            if (!read.normals_from_file) read.mesh.normals.clear();
            return adopt_materials(std::move(read.mesh), read.materials, material);
        }
        ObjModel model = load_obj(resolved.string());
        for (const std::string& w : model.warnings) scene_.warnings.push_back(resolved.string() + ": " + w);
        Mesh mesh = std::move(model.mesh);
        if (!model.normals_from_file) mesh.normals.clear();
        return adopt_materials(std::move(mesh), model.materials, material);
    }

    // [[object]] animation = NAME | INDEX | false: which of a glTF model's animations plays in the
    // frames of an animated scene (the first by default; false: none, its nodes as written).
    GltfPose object_pose(const Section& s) const {
        GltfPose pose;
        if (const toml::node* n = s.node("animation")) {
            if (const auto* flag = n->as_boolean()) {
                if (!flag->get()) return pose;
            } else if (const auto* text = n->as_string()) {
                if (text->get().empty()) s.fail("animation", s.label("animation") + " must not be empty");
                pose.animation_name = text->get();
            } else if (n->is_integer()) {
                pose.animation_index = s.integer("animation", 0, 0, 1 << 20);
            } else {
                s.wrong_type("animation", *n, "an animation's name, its index or false");
            }
        }
        pose.time = options_.model_time;
        return pose;
    }

    // The [[object]]'s material for every triangle, or else the file's own materials joining the
    // scene's list, renamed where a name is taken.
    Mesh adopt_materials(Mesh mesh, const std::vector<Material>& file_materials, std::optional<uint32_t> material) {
        if (material) {
            mesh.material_ids.assign(mesh.triangle_count(), *material);
        } else {
            uint32_t base = static_cast<uint32_t>(scene_.materials.size());
            for (Material m : file_materials) {
                m.name = unique_material_name(scene_.materials, m.name);
                scene_.materials.push_back(std::move(m));
            }
            for (uint32_t& id : mesh.material_ids) id += base;
        }
        return mesh;
    }

    std::string path_;
    const toml::table& root_;
    Scene scene_;
    size_t file_materials_ = 0;  // the [[material]] tables come first in scene_.materials
    std::optional<uint32_t> fallback_material_;
    std::unordered_map<std::string, int> material_lines_;
    TextureCache texture_cache_;  // image textures read once per file, shared by every node naming them
    LoadOptions options_;
};

}  // namespace

namespace {

Scene load_scene_of_type(const std::string& path, const LoadOptions& options) {
    std::string ext = lowercase_extension(path);
    if (ext == ".toml") return load_scene_file(path, options);
    if (ext == ".obj" || assimp_reads(ext)) return load_mesh_as_scene(path, options);
    if (ext == ".gltf" || ext == ".glb") return load_gltf_as_scene(path, options);
    throw InputError(path, 0, "unsupported input type '" + ext +
                                  "' (expected a .toml scene, a mesh (.obj, .ply, .stl, .dae, .fbx, .3ds, .off and the "
                                  "other formats assimp reads) or a .gltf/.glb model)");
}

}  // namespace

Scene load_scene(const std::string& path, const LoadOptions& options) {
    Scene scene = load_scene_of_type(path, options);
    // glibc keeps the pages of freed heap blocks (blocks under its mmap threshold, which grows
    // to 32 MiB as large blocks are freed), so the loaders' temporaries (a large mesh's parse
    // arrays and vertex tables, its tangents' sums: 119 MB of a 4M-triangle OBJ's 283) would stay
    // resident through the render. Given back here, once.
    malloc_trim(0);
    return scene;
}

toml::table parse_scene_text(std::string_view text, const std::string& path) {
    try {
        return toml::parse(text, std::string_view(path));
    } catch (const toml::parse_error& e) {
        throw InputError(path, static_cast<int>(e.source().begin.line), "TOML syntax error: " + std::string(e.description()));
    }
}

toml::table parse_scene_file(const std::string& path) { return parse_scene_text(read_text(path), path); }

namespace {

int last_model_frame(const GltfAnimation& animation);

ModelAnimation model_animation(const std::string& name, const GltfAnimation& animation) {
    ModelAnimation m;
    m.model = name;
    m.name = animation.name;
    m.duration = animation.duration();
    m.channels = animation.channels.size();
    return m;
}

// The glTF models of a scene file's [[object]] tables whose animations play in its frames.
void add_object_model_animations(const toml::table& root, const std::string& path, Animation& animation) {
    for (const toml::table* object : objects_playing_models(root)) {
        const std::string mesh = *(*object)["mesh"].value<std::string>();
        const toml::node* choice = object->get("animation");
        const fs::path file = fs::path(path).parent_path() / mesh;
        std::error_code ec;
        if (!fs::is_regular_file(file, ec)) continue;  // the scene reader says so when it loads
        const std::vector<GltfAnimation> animations = load_gltf(file.string()).animations;
        for (size_t i = 0; i < animations.size(); ++i) {
            const bool chosen = choice && choice->is_string() ? animations[i].name == choice->as_string()->get()
                                                              : int64_t(i) == (choice && choice->is_integer() ? choice->as_integer()->get() : 0);
            if (chosen) animation.models.push_back(model_animation(mesh, animations[i]));
        }
    }
}

}  // namespace

std::optional<Animation> read_scene_animation(const std::string& path) {
    const std::string ext = lowercase_extension(path);
    if (ext == ".gltf" || ext == ".glb") {
        const std::vector<GltfAnimation> animations = load_gltf(path).animations;
        if (animations.empty()) return std::nullopt;
        Animation animation;
        animation.fps = kModelFramesPerSecond;
        animation.end = last_model_frame(animations.front());
        animation.models.push_back(model_animation(fs::path(path).filename().string(), animations.front()));
        return animation;
    }
    if (ext != ".toml") return std::nullopt;
    const toml::table root = parse_scene_file(path);
    std::optional<Animation> animation = read_animation(root, path);
    if (animation) add_object_model_animations(root, path, *animation);
    return animation;
}

Scene load_scene_file(const std::string& path, const LoadOptions& options) {
    toml::table root = parse_scene_file(path);
    std::optional<Animation> animation = read_animation(root, path);
    if (!animation) {
        if (options.frame) throw InputError(path, 0, "--frame " + std::to_string(*options.frame) + ": the scene has no [animation]");
        return SceneReader(path, root, options).read();
    }
    const int frame = options.frame.value_or(animation->start);
    if (frame < animation->start || frame > animation->end)
        throw InputError(path, 0, "--frame " + std::to_string(frame) + " is outside the scene's animation (frames " +
                                      std::to_string(animation->start) + ".." + std::to_string(animation->end) + ")");
    apply_animation(root, *animation, frame, path);
    LoadOptions posed = options;
    posed.model_time = frame / animation->fps;  // the glTF models' own animations
    try {
        return SceneReader(path, root, posed).read();
    } catch (const InputError& e) {
        // A value the animation made: say which frame made it.
        bool animated = animation->orbit && e.line() == animation->orbit->line;
        for (const AnimationTrack& track : animation->tracks) animated = animated || e.line() == track.line;
        if (!animated || e.file() != path) throw;
        throw InputError(path, e.line(), e.message() + " (at frame " + std::to_string(frame) + ")");
    }
}

Scene load_scene_document(const toml::table& document, const std::string& path, const LoadOptions& options) {
    if (read_animation(document, path))
        throw InputError(path, 0, "an [animation] is for scene files rendered frame by frame (senca render --frame)");
    return SceneReader(path, document, options).read();
}

Scene load_mesh_as_scene(const std::string& path, const LoadOptions& options) {
    if (options.frame)
        throw InputError(path, 0, "--frame " + std::to_string(*options.frame) +
                                      ": the mesh has no animation (senca plays glTF models' animations and scene files' [animation])");
    ObjModel model;
    if (lowercase_extension(path) == ".obj") {
        model = load_obj(path);
    } else {
        AssimpModel read = load_assimp(path);
        model.mesh = std::move(read.mesh);
        model.materials = std::move(read.materials);
        model.normals_from_file = read.normals_from_file;
        model.warnings = std::move(read.warnings);
    }
    Scene scene;
    scene.source = path;
    apply_size(scene, options);
    for (const std::string& w : model.warnings) scene.warnings.push_back(path + ": " + w);
    scene.mesh = std::move(model.mesh);
    scene.materials = std::move(model.materials);
    if (scene.materials.empty()) scene.materials.push_back(default_material());
    apply_vertex_colors(scene.mesh, scene.materials);
    if (!model.normals_from_file) compute_vertex_normals(scene.mesh, NormalWeighting::Angle, 60.0f);
    compute_tangents(scene.mesh);
    scene.shading.global_ambient = {0.05f, 0.05f, 0.05f};
    frame_camera(scene);
    // MTL disp maps: real geometry, tessellated for this camera, then framed again around it.
    if (apply_displacement(scene)) frame_camera(scene);
    add_three_point_lights(scene);
    check_world_scene(scene, options.passes);
    return scene;
}

namespace {

// A bare model's frames: its first animation over 0 .. duration at kModelFramesPerSecond.
int last_model_frame(const GltfAnimation& animation) {
    return int(std::lround(std::min(animation.duration(), 1e6) * kModelFramesPerSecond));
}

// The corners of the model's bounds in poses across its first animation (every key time, or
// 65 times evenly spread when there are more), so that all its frames share one framing.
std::vector<Vec3> animation_framing_points(const std::string& path, const GltfModel& first_pose) {
    std::vector<double> times;
    for (const GltfChannel& c : first_pose.animations.front().channels) times.insert(times.end(), c.times.begin(), c.times.end());
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    if (times.size() > 65) {
        const double end = first_pose.animations.front().duration();
        times.clear();
        for (int i = 0; i <= 64; ++i) times.push_back(end * i / 64.0);
    }
    std::vector<Vec3> corners;
    for (double t : times) {
        GltfPose pose;
        pose.time = t;
        const Bounds b = mesh_bounds(load_gltf(path, pose).mesh);
        for (int i = 0; i < 8; ++i) corners.push_back({i & 1 ? b.hi.x : b.lo.x, i & 2 ? b.hi.y : b.lo.y, i & 4 ? b.hi.z : b.lo.z});
    }
    return corners;
}

}  // namespace

Scene load_gltf_as_scene(const std::string& path, const LoadOptions& options) {
    GltfPose pose;
    if (options.frame) {
        const std::vector<GltfAnimation> animations = load_gltf(path).animations;
        if (animations.empty())
            throw InputError(path, 0, "--frame " + std::to_string(*options.frame) + ": the model has no animations");
        const int last = last_model_frame(animations.front());
        if (*options.frame < 0 || *options.frame > last)
            throw InputError(path, 0, "--frame " + std::to_string(*options.frame) + " is outside the model's animation '" +
                                          animations.front().name + "' (frames 0.." + std::to_string(last) + " at " +
                                          std::to_string(int(kModelFramesPerSecond)) + " fps)");
        pose.time = *options.frame / kModelFramesPerSecond;
    }
    GltfModel model = load_gltf(path, pose);
    Scene scene;
    scene.source = path;
    for (const std::string& w : model.warnings) scene.warnings.push_back(path + ": " + w);
    scene.mesh = std::move(model.mesh);
    scene.materials = std::move(model.materials);
    apply_vertex_colors(scene.mesh, scene.materials);
    scene.shading.global_ambient = {0.05f, 0.05f, 0.05f};
    scene.shading.two_sided = model.double_sided;
    if (model.aspect) scene.output.height = std::max(1, int(std::lround(scene.output.width / *model.aspect)));
    apply_size(scene, options);
    if (model.camera) {
        scene.camera = *model.camera;
    } else {
        if (pose.time) scene.framing_points = animation_framing_points(path, model);
        frame_camera(scene);
    }
    scene.lights = std::move(model.lights);
    if (scene.lights.empty()) add_three_point_lights(scene);
    check_world_scene(scene, options.passes);
    return scene;
}

void add_three_point_lights(Scene& scene) {
    // Three-point lighting placed relative to the camera, so the mesh is lit the same whichever
    // way the framing looks: offsets are where each light sits as seen from the camera.
    const Camera& c = scene.camera;
    Vec3 forward = c.forward();
    Vec3 right = normalize(cross(forward, c.up));
    Vec3 up = cross(right, forward);
    auto light_from = [&](const Vec3& offset, float diffuse, float specular) {
        Light l;
        l.type = LightType::Directional;
        l.direction = normalize(-offset);  // the way the light travels: from where it sits towards the mesh
        l.diffuse = Color(diffuse);
        l.specular = Color(specular);
        scene.lights.push_back(l);
    };
    light_from(right + up - forward, 1.0f, 1.0f);                 // key: upper front right, white
    light_from(-right + up * 0.25f - forward * 0.5f, 0.35f, 0.0f); // fill: from the left, dimmer, no highlight
    light_from(up + forward, 0.5f, 0.5f);                          // back: rim light from behind, above
}

void frame_camera(Scene& scene) {
    const std::vector<Vec3>& points = scene.framing_points.empty() ? scene.mesh.positions : scene.framing_points;
    if (points.empty()) return;
    Bounds bounds;
    for (const Vec3& p : points) bounds.add(p);
    Vec3 centre = bounds.center();
    float radius = 0;
    for (const Vec3& p : points) radius = std::max(radius, length(p - centre));
    if (!(radius > 0) || !std::isfinite(radius)) radius = 1.0f;  // a single point: any scale will do

    Camera& c = scene.camera;
    scene.camera_framed = true;
    const float margin = 1.1f;
    float aspect = float(scene.output.width) / float(scene.output.height);
    // The sphere must fit the narrower of the two fields of view.
    float half_y = radians(c.fov_y_degrees) * 0.5f;
    float half_x = std::atan(std::tan(half_y) * aspect);
    float half = std::min(half_y, half_x);
    float distance = radius * margin / std::sin(half);

    Vec3 direction = normalize(Vec3{0.35f, 0.25f, 1.0f});
    c.look_at = centre;
    c.position = centre + direction * distance;
    c.up = {0, 1, 0};
    c.ortho_height = 2.0f * radius * margin / std::min(1.0f, aspect);
    // distance > radius always, so near stays in front of the eye and behind no part of the sphere.
    c.near = std::max(distance - 1.5f * radius, 0.5f * (distance - radius));
    c.far = distance + 1.5f * radius;
}

}  // namespace senca
