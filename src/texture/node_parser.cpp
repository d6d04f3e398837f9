#include "texture/node_parser.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "scene/key_suggestion.h"
#include "scene/scene_check.h"
#include "scene/toml_text.h"

namespace senca {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kKinds[] = {"constant", "image",      "checker", "stripes", "grid",  "bricks",
                                       "noise",    "fbm",        "turbulence", "marble", "wood", "granite",
                                       "scale",    "mix",        "ramp"};

constexpr std::string_view kConstantKeys[] = {"texture", "value"};
constexpr std::string_view kImageKeys[] = {"texture", "file",   "wrap",  "wrap_u", "wrap_v",  "filter",
                                           "color_space", "flip_v", "scale", "offset", "rotation"};
constexpr std::string_view kCheckerKeys[] = {"texture", "scale", "offset", "rotation", "a", "b"};
constexpr std::string_view kStripesKeys[] = {"texture", "scale", "offset", "rotation", "a", "b", "width", "direction"};
constexpr std::string_view kGridKeys[] = {"texture", "scale", "offset", "rotation", "a", "b", "width"};
constexpr std::string_view kBricksKeys[] = {"texture", "scale",  "offset", "rotation",  "a",
                                            "b",       "size",   "mortar", "row_offset"};
constexpr std::string_view kNoiseKeys[] = {"texture", "scale", "offset", "a", "b"};
constexpr std::string_view kFbmKeys[] = {"texture", "scale", "offset", "a", "b", "octaves", "lacunarity", "gain"};
constexpr std::string_view kMarbleKeys[] = {"texture", "scale",  "offset", "a",   "b",
                                            "frequency", "amount", "octaves", "lacunarity", "gain"};
constexpr std::string_view kWoodKeys[] = {"texture", "scale",  "offset", "a",   "b",
                                          "rings",   "amount", "octaves", "lacunarity", "gain"};
constexpr std::string_view kGraniteKeys[] = {"texture",   "scale",    "offset",  "a",       "b",         "frequency",
                                             "threshold", "softness", "octaves", "lacunarity", "gain"};
constexpr std::string_view kScaleKeys[] = {"texture", "a", "b"};
constexpr std::string_view kMixKeys[] = {"texture", "a", "b", "factor"};
constexpr std::string_view kRampKeys[] = {"texture", "input", "stops"};
constexpr std::string_view kStopKeys[] = {"at", "color"};

constexpr std::string_view kWraps[] = {"repeat", "clamp", "mirror"};
constexpr WrapMode kWrapValues[] = {WrapMode::Repeat, WrapMode::Clamp, WrapMode::Mirror};
constexpr std::string_view kFilters[] = {"nearest", "bilinear", "trilinear"};
constexpr TextureFilter kFilterValues[] = {TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear};
constexpr std::string_view kColorSpaces[] = {"srgb", "linear"};
constexpr TextureColorSpace kColorSpaceValues[] = {TextureColorSpace::Srgb, TextureColorSpace::Linear};
constexpr std::string_view kDirections[] = {"u", "v"};

TextureNodePtr parse_value(const toml::node& value, const std::string& label, const TextureParseContext& context);

// The caps on node parameters (docs/textures.md, "Limits"): values beyond them make no picture
// a float can hold, and together with the coordinate range (scene/scene_check.h) they keep
// every product of a coordinate, a scale, a frequency and lacunarity^15 finite.
constexpr float kMaxScale = 1e6f;          // |scale| in [1 / kMaxScale, kMaxScale], per component
constexpr float kMaxOffset = kMaxCoordinate;
constexpr float kMaxRotationDegrees = 1e6f;
constexpr float kMaxFrequency = 1e4f;      // marble and granite frequency, wood rings
constexpr float kMaxAmount = 1e4f;         // marble and wood turbulence amount
constexpr float kMaxLacunarity = 16.0f;
constexpr float kMaxValue = kMaxColour;    // constants and ramp colours, in magnitude

// Reads one node table; every failure names the file and the offending value's line.
class NodeReader {
public:
    // `where` names the table in messages; `kind` is its node kind (empty for a ramp stop).
    NodeReader(const toml::table& table, std::string where, const TextureParseContext& context, std::string kind = {})
        : table_(table), where_(std::move(where)), context_(context), kind_(std::move(kind)) {}

    [[noreturn]] void fail(int line, const std::string& message) const {
        throw InputError(context_.file, line, message);
    }
    int line() const { return line_of(table_); }
    const toml::node* node(std::string_view key) const { return table_.get(key); }
    std::string label(std::string_view key) const { return in_quotes(key) + " in " + where_; }

    void allow_only(Keys valid) const { reject_unknown_keys(table_, valid, where_, context_.file); }

    float to_float(std::string_view key, const toml::node& n) const {
        double v;
        if (auto i = n.as_integer()) v = double(i->get());
        else if (auto f = n.as_floating_point()) v = f->get();
        else fail(line_of(n), label(key) + " must be a number, not " + type_text(n.type()));
        if (!std::isfinite(v) || !std::isfinite(float(v)))
            fail(line_of(n), label(key) + " must be a finite number");
        return float(v);
    }

    // A number in [lo, hi] (open at lo when lo_open).
    float number(std::string_view key, float fallback, float lo, float hi, bool lo_open = false) const {
        const toml::node* n = node(key);
        if (!n) return fallback;
        const float v = to_float(key, *n);
        if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
            std::string range = std::isfinite(hi) ? std::string(lo_open ? "in (" : "in [") + number_text(lo) + ", " + number_text(hi) + "]"
                                                  : (lo_open ? "> " : ">= ") + number_text(lo);
            fail(line_of(*n), label(key) + " must be " + range + " (got " + number_text(v) + ")");
        }
        return v;
    }

    int integer(std::string_view key, int fallback, int lo, int hi) const {
        const toml::node* n = node(key);
        if (!n) return fallback;
        auto i = n->as_integer();
        if (!i) fail(line_of(*n), label(key) + " must be an integer, not " + type_text(n->type()));
        if (i->get() < lo || i->get() > hi)
            fail(line_of(*n), label(key) + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                                  " (got " + std::to_string(i->get()) + ")");
        return int(i->get());
    }

    std::optional<std::string> string(std::string_view key) const {
        const toml::node* n = node(key);
        if (!n) return std::nullopt;
        auto s = n->as_string();
        if (!s) fail(line_of(*n), label(key) + " must be a string, not " + type_text(n->type()));
        return s->get();
    }

    bool boolean(std::string_view key, bool fallback) const {
        const toml::node* n = node(key);
        if (!n) return fallback;
        auto b = n->as_boolean();
        if (!b) fail(line_of(*n), label(key) + " must be true or false, not " + type_text(n->type()));
        return b->get();
    }

    template <typename E, size_t N>
    E choice(std::string_view key, E fallback, const std::string_view (&names)[N], const E (&values)[N]) const {
        const std::optional<std::string> s = string(key);
        return senca::choice(s, fallback, names, values, label(key), context_.file, s ? line_of(*node(key)) : line());
    }

    // `count` numbers from a number (all components the same) or an array of exactly `count`.
    // Each component within +-limit; scales (nonzero) at least 1 / limit in magnitude too.
    template <size_t Count>
    std::array<float, Count> components(std::string_view key, std::array<float, Count> fallback, bool nonzero,
                                        float limit) const {
        const toml::node* n = node(key);
        if (!n) return fallback;
        std::array<float, Count> v;
        const std::string expected = "a number or an array of " + std::to_string(Count) + " numbers";
        if (n->is_number()) {
            v.fill(to_float(key, *n));
        } else if (auto array = n->as_array()) {
            if (array->size() != Count)
                fail(line_of(*n), label(key) + " must be " + expected + " (got " + std::to_string(array->size()) +
                                      (array->size() == 1 ? " element)" : " elements)"));
            for (size_t i = 0; i < Count; ++i) {
                const toml::node& e = *array->get(i);
                if (!e.is_number())
                    fail(line_of(e), label(key) + " must be " + expected + "; element " + std::to_string(i + 1) +
                                         " is " + type_text(e.type()));
                v[i] = to_float(key, e);
            }
        } else {
            fail(line_of(*n), label(key) + " must be " + expected + ", not " + type_text(n->type()));
        }
        for (float c : v) {
            if (nonzero && c == 0.0f) fail(line_of(*n), label(key) + " must not be 0 (it would collapse the texture to a point)");
            if (std::abs(c) > limit || (nonzero && std::abs(c) < 1.0f / limit))
                fail(line_of(*n), label(key) + " must be within " + (nonzero ? number_text(1.0f / limit) + " and " : "") +
                                      number_text(limit) + " in magnitude (got " + number_text(c) + ")");
        }
        return v;
    }

    TextureNodePtr input(std::string_view key, Color fallback) const {
        const toml::node* n = node(key);
        if (!n) return std::make_shared<ConstantNode>(fallback);
        return parse_value(*n, input_label(key), context_);
    }
    TextureNodePtr required_input(std::string_view key) const {
        const toml::node* n = node(key);
        if (!n) fail(line(), where_ + " needs " + in_quotes(key));
        return parse_value(*n, input_label(key), context_);
    }

    const TextureParseContext& context() const { return context_; }
    const std::string& where() const { return where_; }

private:
    std::string input_label(std::string_view key) const { return in_quotes(key) + " of '" + kind_ + "'"; }

    const toml::table& table_;
    std::string where_;
    const TextureParseContext& context_;
    std::string kind_;
};

// uv' = T(offset) R(rotation) S(scale) uv, `rotation` in degrees counter-clockwise (node.h).
UvTransform uv_transform(const NodeReader& r) {
    UvTransform t;
    auto s = r.components<2>("scale", {1.0f, 1.0f}, true, kMaxScale);
    auto o = r.components<2>("offset", {0.0f, 0.0f}, false, kMaxOffset);
    t.scale = {s[0], s[1]};
    t.offset = {o[0], o[1]};
    t.rotation_degrees = r.number("rotation", 0.0f, -kMaxRotationDegrees, kMaxRotationDegrees);
    return t;
}

SolidTransform solid_transform(const NodeReader& r) {
    SolidTransform t;
    auto s = r.components<3>("scale", {1.0f, 1.0f, 1.0f}, true, kMaxScale);
    auto o = r.components<3>("offset", {0.0f, 0.0f, 0.0f}, false, kMaxOffset);
    t.scale = {s[0], s[1], s[2]};
    t.offset = {o[0], o[1], o[2]};
    return t;
}

OctaveParameters octave_parameters(const NodeReader& r, OctaveParameters fallback) {
    OctaveParameters o;
    o.octaves = r.integer("octaves", fallback.octaves, 1, 16);
    o.lacunarity = r.number("lacunarity", fallback.lacunarity, 1.0f, kMaxLacunarity, true);
    o.gain = r.number("gain", fallback.gain, 0.0f, 1.0f, true);
    return o;
}

TextureNodePtr parse_image(const NodeReader& r) {
    const toml::node* file = r.node("file");
    if (!file) r.fail(r.line(), r.where() + " needs 'file' (an image path, relative to " + r.context().file + ")");
    const std::string name = *r.string("file");
    ImageSampler sampler;
    const WrapMode wrap = r.choice("wrap", WrapMode::Repeat, kWraps, kWrapValues);
    sampler.wrap_u = r.choice("wrap_u", wrap, kWraps, kWrapValues);
    sampler.wrap_v = r.choice("wrap_v", wrap, kWraps, kWrapValues);
    sampler.filter = r.choice("filter", TextureFilter::Trilinear, kFilters, kFilterValues);
    sampler.flip_v = r.boolean("flip_v", false);
    const TextureColorSpace space = r.choice("color_space", TextureColorSpace::Srgb, kColorSpaces, kColorSpaceValues);
    const UvTransform transform = uv_transform(r);
    fs::path path(name);
    if (path.is_relative()) path = r.context().base_dir / path;
    auto pyramid = r.context().cache->get(path, space, r.context().file, line_of(*file));
    return std::make_shared<ImageNode>(ImageTexture(std::move(pyramid), sampler), transform);
}

TextureNodePtr parse_pattern_2d(const NodeReader& r, PatternKind2D kind) {
    Pattern2DNode::Parameters p;
    p.kind = kind;
    p.transform = uv_transform(r);
    if (kind == PatternKind2D::Stripes) {
        p.width = r.number("width", 0.5f, 0.0f, 1.0f);
        p.along_v = r.choice("direction", false, kDirections, {false, true});
    }
    if (kind == PatternKind2D::Grid) p.width = r.number("width", 0.05f, 0.0f, 1.0f);
    if (kind == PatternKind2D::Bricks) {
        auto size = r.components<2>("size", {1.0f, 0.5f}, true, kMaxScale);
        if (size[0] < 0.0f || size[1] < 0.0f) r.fail(line_of(*r.node("size")), r.label("size") + " must be positive");
        p.bricks.brick_size = {size[0], size[1]};
        p.bricks.mortar = r.number("mortar", 0.05f, 0.0f, std::min(size[0], size[1]));
        p.bricks.row_offset = r.number("row_offset", 0.5f, 0.0f, 1.0f);
    }
    return std::make_shared<Pattern2DNode>(p, r.input("a", Color(0.0f)), r.input("b", Color(1.0f)));
}

TextureNodePtr parse_solid(const NodeReader& r, SolidKind kind) {
    SolidNode::Parameters p;
    p.kind = kind;
    p.transform = solid_transform(r);
    Color a(0.0f), b(1.0f);
    switch (kind) {
        case SolidKind::Noise: break;
        case SolidKind::Fbm:
        case SolidKind::Turbulence: p.octaves = octave_parameters(r, p.octaves); break;
        case SolidKind::Marble:
            p.marble.frequency = r.number("frequency", p.marble.frequency, 0.0f, kMaxFrequency, true);
            p.marble.amount = r.number("amount", p.marble.amount, 0.0f, kMaxAmount);
            p.marble.octaves = octave_parameters(r, p.marble.octaves);
            a = {0.92f, 0.9f, 0.86f};
            b = {0.2f, 0.2f, 0.25f};
            break;
        case SolidKind::Wood:
            p.wood.rings = r.number("rings", p.wood.rings, 0.0f, kMaxFrequency, true);
            p.wood.amount = r.number("amount", p.wood.amount, 0.0f, kMaxAmount);
            p.wood.octaves = octave_parameters(r, p.wood.octaves);
            a = {0.45f, 0.24f, 0.1f};
            b = {0.78f, 0.55f, 0.32f};
            break;
        case SolidKind::Granite:
            p.granite.frequency = r.number("frequency", p.granite.frequency, 0.0f, kMaxFrequency, true);
            p.granite.threshold = r.number("threshold", p.granite.threshold, 0.0f, 1.0f);
            p.granite.softness = r.number("softness", p.granite.softness, 0.0f, 1.0f);
            p.granite.octaves = octave_parameters(r, p.granite.octaves);
            a = {0.55f, 0.52f, 0.5f};
            b = {0.12f, 0.11f, 0.11f};
            break;
    }
    return std::make_shared<SolidNode>(p, r.input("a", a), r.input("b", b));
}

TextureNodePtr parse_ramp(const NodeReader& r) {
    TextureNodePtr input = r.required_input("input");
    const toml::node* n = r.node("stops");
    if (!n) r.fail(r.line(), r.where() + " needs 'stops', e.g. [{ at = 0, color = [0, 0, 0] }, { at = 1, color = [1, 1, 1] }]");
    const toml::array* array = n->as_array();
    if (!array || array->empty())
        r.fail(line_of(*n), r.label("stops") + " must be a non-empty array of { at = NUMBER, color = [R, G, B] }");
    std::vector<RampStop> stops;
    for (const toml::node& e : *array) {
        const toml::table* t = e.as_table();
        if (!t) r.fail(line_of(e), r.label("stops") + ": each stop must be a table { at = NUMBER, color = [R, G, B] }, not " + type_text(e.type()));
        const NodeReader stop(*t, "a stop of " + r.where(), r.context());
        stop.allow_only(kStopKeys);
        if (!t->contains("at")) stop.fail(line_of(e), "a stop of " + r.where() + " needs 'at'");
        if (!t->contains("color")) stop.fail(line_of(e), "a stop of " + r.where() + " needs 'color'");
        const float at = stop.number("at", 0.0f, -std::numeric_limits<float>::max(), std::numeric_limits<float>::max());
        const auto c = stop.components<3>("color", {}, false, kMaxValue);
        if (!stops.empty() && at < stops.back().position)
            stop.fail(line_of(e), "the stops of " + r.where() + " must be in increasing order of 'at' (" +
                                      number_text(at) + " after " + number_text(stops.back().position) + ")");
        stops.push_back({at, {c[0], c[1], c[2]}});
    }
    return std::make_shared<RampNode>(std::move(input), std::move(stops));
}

TextureNodePtr parse_table(const toml::table& table, const std::string& where, const TextureParseContext& context) {
    const NodeReader r(table, where, context);
    const toml::node* kind_node = table.get("texture");
    if (!kind_node)
        r.fail(r.line(), where + " needs 'texture', the kind of node: " + choices_text(kKinds));
    const std::string kind = *r.string("texture");
    // `where` is empty for a node file's root table: the message's "FILE:LINE:" names it.
    const NodeReader k(table, "the '" + kind + "' texture" + (where.empty() ? "" : " " + where), context, kind);
    const auto is = [&](std::string_view name, Keys keys) {
        if (kind != name) return false;
        k.allow_only(keys);
        return true;
    };
    if (is("constant", kConstantKeys)) {
        if (!table.contains("value")) k.fail(k.line(), k.where() + " needs 'value' (a number or [R, G, B])");
        auto v = k.components<3>("value", {}, false, kMaxValue);
        return std::make_shared<ConstantNode>(Color(v[0], v[1], v[2]));
    }
    if (is("image", kImageKeys)) return parse_image(k);
    if (is("checker", kCheckerKeys)) return parse_pattern_2d(k, PatternKind2D::Checker);
    if (is("stripes", kStripesKeys)) return parse_pattern_2d(k, PatternKind2D::Stripes);
    if (is("grid", kGridKeys)) return parse_pattern_2d(k, PatternKind2D::Grid);
    if (is("bricks", kBricksKeys)) return parse_pattern_2d(k, PatternKind2D::Bricks);
    if (is("noise", kNoiseKeys)) return parse_solid(k, SolidKind::Noise);
    if (is("fbm", kFbmKeys)) return parse_solid(k, SolidKind::Fbm);
    if (is("turbulence", kFbmKeys)) return parse_solid(k, SolidKind::Turbulence);
    if (is("marble", kMarbleKeys)) return parse_solid(k, SolidKind::Marble);
    if (is("wood", kWoodKeys)) return parse_solid(k, SolidKind::Wood);
    if (is("granite", kGraniteKeys)) return parse_solid(k, SolidKind::Granite);
    if (is("scale", kScaleKeys)) return std::make_shared<ScaleNode>(k.required_input("a"), k.required_input("b"));
    if (is("mix", kMixKeys))
        return std::make_shared<MixNode>(k.required_input("a"), k.required_input("b"), k.required_input("factor"));
    if (is("ramp", kRampKeys)) return parse_ramp(k);
    std::string message = "unknown texture " + in_quotes(kind) + (where.empty() ? "" : " in " + where);
    if (auto suggestion = nearest_key(kind, kKinds))
        message += "; did you mean " + in_quotes(*suggestion) + "?";
    else
        message += " (valid: " + choices_text(kKinds) + ")";
    r.fail(line_of(*kind_node), message);
}

}  // namespace

std::span<const std::string_view> texture_node_kinds() { return kKinds; }

TextureNodePtr parse_texture_node(const toml::node& value, const std::string& label, const TextureParseContext& context) {
    if (!context.cache) throw std::logic_error("parse_texture_node needs a TextureCache");
    return parse_value(value, label, context);
}

std::shared_ptr<const MipPyramid> TextureCache::get(const fs::path& path, TextureColorSpace space,
                                                    const std::string& scene_file, int line) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw InputError(scene_file, line, "cannot read texture image " + path.string() + " (no such file)");
    const std::string canonical = fs::weakly_canonical(path, ec).string();
    const auto key = std::make_pair(ec ? path.string() : canonical, space);
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = pyramids_.find(key);
    if (it != pyramids_.end()) return it->second;
    std::shared_ptr<const MipPyramid> pyramid;
    try {
        pyramid = load_mip_pyramid(path.string(), space);
    } catch (const InputError& e) {
        throw InputError(scene_file, line, "cannot read texture image: " + std::string(e.what()));
    }
    pyramids_.emplace(key, pyramid);
    return pyramid;
}

size_t TextureCache::size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pyramids_.size();
}

namespace {

TextureNodePtr parse_value(const toml::node& value, const std::string& label, const TextureParseContext& context) {
    if (value.is_number()) {
        const toml::table empty;
        const float v = NodeReader(empty, label, context).to_float("value", value);
        if (std::abs(v) > kMaxValue)
            throw InputError(context.file, line_of(value),
                             label + " must be within " + number_text(kMaxValue) + " in magnitude (got " + number_text(v) + ")");
        return std::make_shared<ConstantNode>(Color(v));
    }
    if (const toml::array* array = value.as_array()) {
        if (array->size() != 3)
            throw InputError(context.file, line_of(value),
                             label + " must be a number, [R, G, B] or a texture table (got an array of " +
                                 std::to_string(array->size()) + ")");
        Color c;
        for (size_t i = 0; i < 3; ++i) {
            const toml::node& e = *array->get(i);
            const double v = e.is_number() ? e.value<double>().value_or(NAN) : NAN;
            if (!std::isfinite(v) || !std::isfinite(float(v)))
                throw InputError(context.file, line_of(e),
                                 label + ": element " + std::to_string(i + 1) + " must be a finite number, not " +
                                     (e.is_number() ? "a non-finite one" : type_text(e.type())));
            if (std::abs(v) > kMaxValue)
                throw InputError(context.file, line_of(e),
                                 label + ": element " + std::to_string(i + 1) + " must be within " + number_text(kMaxValue) +
                                     " in magnitude (got " + number_text(float(v)) + ")");
            c[int(i)] = float(v);
        }
        return std::make_shared<ConstantNode>(c);
    }
    if (const toml::table* table = value.as_table()) return parse_table(*table, label, context);
    throw InputError(context.file, line_of(value),
                     label + " must be a number, [R, G, B] or a texture table, not " + type_text(value.type()));
}

}  // namespace

TextureNodePtr load_texture_node_file(const std::string& path, TextureCache& cache) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "cannot open file (no such file)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open file");
    std::stringstream text;
    text << in.rdbuf();
    toml::table root;
    try {
        root = toml::parse(text.str(), std::string_view(path));
    } catch (const toml::parse_error& e) {
        throw InputError(path, int(e.source().begin.line), "TOML syntax error: " + std::string(e.description()));
    }
    TextureParseContext context{path, fs::path(path).parent_path(), &cache};
    if (!root.contains("texture")) throw InputError(path, 1, "a node file needs 'texture', the kind of node: " + choices_text(kKinds));
    return parse_table(root, "", context);
}

}  // namespace senca
